// The published reference tables: every file loads, its numbers match the papers' text (spot checks
// and the tables' own sums and means), and a malformed file names the file and the key.

#include "glassbench/reports/references.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/reports/report_writers.h"
#include "test_support.h"

namespace glassbench::reports {
namespace {

namespace fs = std::filesystem;

double At(const ReferenceTable& table, const std::string& row, const std::string& column) {
  const std::optional<double> v = table.Number(row, column);
  EXPECT_TRUE(v.has_value()) << table.id << " (" << row << ", " << column << ")";
  return v.value_or(std::nan(""));
}

// Points GLASSBENCH_REFERENCES_DIR at a folder for one test and restores it after.
class ReferencesDirOverride {
 public:
  explicit ReferencesDirOverride(const fs::path& dir) {
    const char* old = std::getenv("GLASSBENCH_REFERENCES_DIR");
    if (old != nullptr) old_ = old;
    had_old_ = old != nullptr;
    setenv("GLASSBENCH_REFERENCES_DIR", dir.c_str(), 1);
  }
  ~ReferencesDirOverride() {
    if (had_old_) {
      setenv("GLASSBENCH_REFERENCES_DIR", old_.c_str(), 1);
    } else {
      unsetenv("GLASSBENCH_REFERENCES_DIR");
    }
  }

 private:
  std::string old_;
  bool had_old_ = false;
};

constexpr const char* kValidFile = R"({
  "id": "papers/999/table1",
  "paper": "A paper",
  "source": "Table 1",
  "columns": ["a", "b"],
  "rows": {"x": [1, 2], "y": [3, null]},
  "units": ["%", "cm"]
})";

TEST(References, EveryPaperTableIsListedAndLoads) {
  const std::vector<std::string> expected = {
      "papers/000/fig8",   "papers/000/fig9",  "papers/000/fig12",  "papers/001/table1",
      "papers/002/fig8",   "papers/002/fig9",  "papers/002/table1", "papers/002/table2",
      "papers/002/table3", "papers/003/fig12", "papers/004/table1"};
  EXPECT_EQ(ListReferenceTables(), expected);
  for (const std::string& id : ListReferenceTables()) {
    const ReferenceTable table = LoadReferenceTable(id);
    EXPECT_EQ(table.id, id);
    EXPECT_FALSE(table.paper.empty()) << id;
    EXPECT_FALSE(table.source.empty()) << id;
    EXPECT_FALSE(table.rows.empty()) << id;
    EXPECT_EQ(table.units.size(), table.columns.size()) << id;
    // Every reference table prints in every format.
    ReportDocument document;
    Section section;
    section.tables.push_back(ReferenceAsTable(table));
    document.sections.push_back(section);
    EXPECT_NO_THROW(RenderMarkdown(document)) << id;
    EXPECT_NO_THROW(RenderHtml(document)) << id;
  }
}

TEST(References, Lysenkov2012Fig8MatchesThePaper) {
  const ReferenceTable t = LoadReferenceTable("papers/000/fig8");
  EXPECT_EQ(At(t, "bank", "success rate"), 0.99);
  EXPECT_EQ(At(t, "bank", "mean translation error, absolute"), 0.3);
  EXPECT_EQ(At(t, "bank", "mean translation error, relative"), 0.2);
  EXPECT_EQ(At(t, "bottle", "mean translation error, absolute"), 1.2);
  EXPECT_EQ(At(t, "bucket", "success rate"), 1.0);
  EXPECT_EQ(At(t, "glass", "success rate"), 0.94);
  EXPECT_EQ(At(t, "wine glass", "mean translation error, absolute"), 1.1);
  EXPECT_EQ(t.units[1], "cm");
  // The "mean" row is the mean of the five objects, to the digits printed.
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    double sum = 0;
    for (const char* object : {"bank", "bottle", "bucket", "glass", "wine glass"}) {
      sum += At(t, object, t.columns[c]);
    }
    EXPECT_NEAR(sum / 5, At(t, "mean", t.columns[c]), 0.005 + 1e-9) << t.columns[c];
  }
}

TEST(References, Lysenkov2012Fig9RowsSumToOne) {
  const ReferenceTable t = LoadReferenceTable("papers/000/fig9");
  EXPECT_EQ(At(t, "bottle", "glass"), 0.42);
  EXPECT_EQ(At(t, "wine glass", "glass"), 1.0);
  EXPECT_EQ(At(t, "bucket", "bucket"), 0.84);
  ASSERT_EQ(t.rows.size(), 5u);
  for (const ReferenceRow& row : t.rows) {
    double sum = 0;
    for (const ReferenceValue& v : row.values) sum += v.number.value_or(0.0);
    EXPECT_NEAR(sum, 1.0, 1e-9) << row.key;
  }
  // "Bank, bucket and glass are correctly recognized in 93% of cases on average."
  EXPECT_NEAR((At(t, "bank", "bank") + At(t, "bucket", "bucket") + At(t, "glass", "glass")) / 3,
              0.93, 0.005);
}

TEST(References, Lysenkov2012Fig12MeansAreTheMeans) {
  const ReferenceTable t = LoadReferenceTable("papers/000/fig12");
  EXPECT_EQ(At(t, "wine glass", "uniform background"), 9);
  EXPECT_EQ(At(t, "wine glass", "non-transparent clutter"), 4);
  EXPECT_EQ(At(t, "perfume ball", "uniform background"), 3);
  for (const char* column : {"uniform background", "non-transparent clutter"}) {
    double sum = 0;
    for (const ReferenceRow& row : t.rows) {
      if (row.key != "mean") sum += At(t, row.key, column);
    }
    EXPECT_DOUBLE_EQ(sum / 8, At(t, "mean", column)) << column;
  }
  const Table table = ReferenceAsTable(t);
  EXPECT_EQ(FormatCell(table.rows[0][1]), "8");     // counts print as integers
  EXPECT_EQ(FormatCell(table.rows[8][1]), "8.25");  // the mean with the paper's two digits
  EXPECT_EQ(FormatCell(table.rows[8][2]), "8.00");
}

TEST(References, OtherPapersMatchTheirText) {
  const ReferenceTable t001 = LoadReferenceTable("papers/001/table1");
  EXPECT_EQ(At(t001, "Our method", "accuracy"), 87.64);
  EXPECT_EQ(At(t001, "Our method", "miss"), 37.93);
  EXPECT_EQ(At(t001, "Method in [11]", "miss"), 87.24);

  const ReferenceTable t1 = LoadReferenceTable("papers/002/table1");
  EXPECT_EQ(t1.columns,
            (std::vector<std::string>{"FCRN + RA", "FCRN + DF", "CG + DF", "CG + RA", "Ours"}));
  EXPECT_EQ(At(t1, "heart", "CG + DF"), 28.5);
  EXPECT_EQ(At(t1, "square", "Ours"), 77.0);
  EXPECT_EQ(At(t1, "all", "Ours"), 85.4);
  EXPECT_EQ(At(t1, "all", "FCRN + RA"), 16.4);
  const ReferenceTable t2 = LoadReferenceTable("papers/002/table2");
  EXPECT_EQ(At(t2, "per instance", "Ours"), 0.069);
  EXPECT_EQ(At(t2, "per image", "CG + RA"), 2.715);
  const ReferenceTable t3 = LoadReferenceTable("papers/002/table3");
  // The text: "the accuracy of Ours drops from 85.4% to 33.8% / 68.8% / 71.5%".
  EXPECT_EQ(At(t3, "all", "w/o UV Code"), 33.8);
  EXPECT_EQ(At(t3, "all", "w/o Normal"), 68.8);
  EXPECT_EQ(At(t3, "all", "w/o Plane"), 71.5);
  EXPECT_EQ(At(t3, "all", "Ours"), At(t1, "all", "Ours"));  // the same model in both tables
  // Fig. 8 (f) and Fig. 9's legends: the AUCs over 0-0.1 m.
  const ReferenceTable f8 = LoadReferenceTable("papers/002/fig8");
  EXPECT_EQ(At(f8, "all", "Ours"), 0.89);
  EXPECT_EQ(At(f8, "all", "CG + RA"), 0.82);
  const ReferenceTable f9 = LoadReferenceTable("papers/002/fig9");
  EXPECT_EQ(At(f9, "all", "w/o UV Code"), 0.76);
  EXPECT_EQ(At(f9, "all", "Ours"), At(f8, "all", "Ours"));

  // papers/003 gives no numbers for Fig. 12 beyond three statements, kept as printed.
  const ReferenceTable t003 = LoadReferenceTable("papers/003/fig12");
  EXPECT_FALSE(t003.note.empty());
  const ReferenceRow* row = t003.FindRow("non-transparent");
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->values[1].text, "> 0.90");
  EXPECT_FALSE(row->values[1].number.has_value());
  EXPECT_FALSE(row->values[0].number.has_value());
  EXPECT_EQ(t003.FindRow("partly transparent")->values[0].text, "about 0.80");

  const ReferenceTable t004 = LoadReferenceTable("papers/004/table1");
  EXPECT_EQ(At(t004, "milk box 1", "missing"), 3);
  EXPECT_EQ(At(t004, "cup noodles", "mean fitness"), 2.9);
  for (const ReferenceRow& r : t004.rows) {  // every instance is correct, wrong or missing
    EXPECT_EQ(
        At(t004, r.key, "correct PE") + At(t004, r.key, "wrong PE") + At(t004, r.key, "missing"),
        At(t004, r.key, "instances"))
        << r.key;
  }
}

TEST(ReferenceAsTable, GivesPublishedCells) {
  const Table table = ReferenceAsTable(LoadReferenceTable("papers/000/fig8"));
  EXPECT_EQ(table.id, "papers-000-fig8");
  EXPECT_EQ(table.columns, (std::vector<std::string>{"object", "success rate",
                                                     "mean translation error, absolute [cm]",
                                                     "mean translation error, relative [cm]"}));
  ASSERT_EQ(table.rows.size(), 6u);
  EXPECT_EQ(table.rows[0][0].text, "bank");
  EXPECT_FALSE(table.rows[0][0].published);
  for (std::size_t c = 1; c < 4; ++c) EXPECT_TRUE(table.rows[0][c].published);
  EXPECT_EQ(FormatCell(table.rows[0][1]), "0.99");
  EXPECT_EQ(FormatCell(table.rows[0][2]), "0.3");
  EXPECT_EQ(FormatCell(table.rows[2][1]), "1.00");  // bucket: the paper prints 1.00
  EXPECT_NE(table.caption.find("Lysenkov"), std::string::npos);
  EXPECT_NE(table.caption.find("Fig. 8"), std::string::npos);

  const Table grid = ReferenceAsTable(LoadReferenceTable("papers/003/fig12"));
  EXPECT_EQ(grid.rows[0][2].text, "> 0.90");
  EXPECT_TRUE(grid.rows[0][2].published);
  EXPECT_FALSE(grid.rows[0][1].published);  // nothing given: an empty cell, not a published one
}

TEST(References, EnvironmentOverridesTheFolder) {
  testing::ScratchDir dir("references_env");
  testing::WriteText(dir / "papers-999-table1.json", kValidFile);
  testing::WriteText(dir / "README.txt", "not a table");
  ReferencesDirOverride override_dir(dir.path());
  EXPECT_EQ(ReferencesDir(), dir.path());
  EXPECT_EQ(ListReferenceTables(), std::vector<std::string>{"papers/999/table1"});
  const ReferenceTable t = LoadReferenceTable("papers/999/table1");
  EXPECT_EQ(At(t, "y", "a"), 3);
  EXPECT_FALSE(t.Number("y", "b").has_value());
  EXPECT_EQ(t.decimals, (std::vector<int>{2, 2}));
  GB_EXPECT_ERROR(LoadReferenceTable("papers/999/table2"), "papers-999-table2.json",
                  "no reference table");
}

TEST(References, MalformedFilesNameTheFileAndKey) {
  testing::ScratchDir dir("references_bad");
  struct Case {
    std::string content;
    std::string key;
    std::string what;
  };
  const std::string valid = kValidFile;
  auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = valid;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  const std::vector<Case> cases = {
      {"{ \"id\": ", "", "not valid JSON: parse error"},
      {"[1, 2]", "", "expected a JSON object"},
      {replace("\"paper\": \"A paper\",", ""), "key \"paper\"", "missing"},
      {replace("\"source\": \"Table 1\"", "\"source\": 7"), "key \"source\"",
       "expected a string (got number)"},
      {replace("\"columns\": [\"a\", \"b\"]", "\"columns\": \"a\""), "key \"columns\"",
       "array of strings"},
      {replace("[3, null]", "[3]"), "key \"rows\" / \"y\"",
       "array of 2 values, one per column (got 1 values)"},
      {replace("[3, null]", "[3, true]"), "key \"rows\" / \"y\"", "value 1: expected a number"},
      {replace("[3, null]", "[3, {\"decimals\": 1}]"), "value 1 / \"value\"", "missing"},
      {replace("[\"%\", \"cm\"]", "[\"%\"]"), "key \"units\"", "one unit per column"},
      {replace("\"units\"", "\"decimals\": [1, -1], \"units\""), "key \"decimals\"", "element 1"},
      {replace("\"units\"", "\"colums\": [], \"units\""), "key \"colums\"", "unknown key"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const fs::path file = dir / ("bad" + std::to_string(i) + ".json");
    testing::WriteText(file, cases[i].content);
    GB_EXPECT_ERROR(LoadReferenceTableFile(file), file.string(), cases[i].key, cases[i].what);
  }

  // The id inside must match the file name it is looked up by.
  testing::WriteText(dir / "papers-999-table7.json", valid);
  ReferencesDirOverride override_dir(dir.path());
  GB_EXPECT_ERROR(LoadReferenceTable("papers/999/table7"), "papers-999-table7.json", "key \"id\"",
                  "papers/999/table1");
}

}  // namespace
}  // namespace glassbench::reports

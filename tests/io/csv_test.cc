#include "glassbench/datasets/csv.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/error.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;
using testing::WriteText;

class CsvTest : public ::testing::Test {
 protected:
  fs::path Write(const std::string& name, const std::string& content) {
    const fs::path path = dir_.path() / name;
    WriteText(path, content);
    return path;
  }
  std::vector<CsvRow> ReadAll(CsvReader& reader) {
    std::vector<CsvRow> rows;
    for (CsvRow row; reader.Next(&row);) rows.push_back(row);
    return rows;
  }
  ScratchDir dir_;
};

TEST_F(CsvTest, ReadsRowsWithLineNumbersTrimmedFieldsAndNoBlankLines) {
  const fs::path path = Write("a.csv", "x,y\r\n1, 2 \r\n\n \t\n\t3 ,\n");
  CsvReader reader(path, {.headers = {"x,y"}});
  EXPECT_EQ(reader.header(), 0u);
  const std::vector<CsvRow> rows = ReadAll(reader);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 2);
  EXPECT_EQ(rows[0].where, path.string() + ":2");
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(rows[1].line, 5);
  EXPECT_EQ(rows[1].fields, (std::vector<std::string>{"3", ""}));
}

TEST_F(CsvTest, TellsWhichHeaderAndAcceptsSpacesInIt) {
  CsvReader reader(Write("b.csv", "a, b ,c\n1,2,3"), {.headers = {"a,b", "a,b,c"}});
  EXPECT_EQ(reader.header(), 1u);
  EXPECT_EQ(ReadAll(reader).size(), 1u);  // the last line needs no line break
}

TEST_F(CsvTest, OptionalHeaderIsLineOneWhenItNamesTheFirstColumn) {
  CsvReader with(Write("c.csv", "scene_id,anything\n1,2\n"),
                 {.headers = {"scene_id,x"}, .header_optional = true});
  EXPECT_EQ(with.header(), 0u);
  EXPECT_EQ(ReadAll(with).size(), 1u);
  CsvReader without(Write("d.csv", "1,2\n3,4\n"),
                    {.headers = {"scene_id,x"}, .header_optional = true});
  EXPECT_EQ(without.header(), CsvReader::kNoHeader);
  const std::vector<CsvRow> rows = ReadAll(without);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].line, 1);
  EXPECT_EQ(rows[0].fields, (std::vector<std::string>{"1", "2"}));
}

TEST_F(CsvTest, MalformedFilesNameFileAndLine) {
  GB_EXPECT_ERROR(CsvReader(Write("e.csv", ""), {.headers = {"x,y"}}), "e.csv", "empty file",
                  "'x,y'");
  GB_EXPECT_ERROR(CsvReader(Write("f.csv", " \n\t\r\n"), {.headers = {"x,y"}}), "f.csv",
                  "empty file");
  GB_EXPECT_ERROR(CsvReader(Write("g.csv", "x,z\n"), {.headers = {"x,y", "x,y,z"}}), "g.csv:1",
                  "expected the header 'x,y' or 'x,y,z' (got 'x,z')");
  GB_EXPECT_ERROR(CsvReader(dir_.path() / "absent.csv", {.headers = {"x"}}), "absent.csv");
  CsvReader reader(Write("h.csv", "x,y\n1,2,3\n"), {.headers = {"x,y"}});
  CsvRow row;
  ASSERT_TRUE(reader.Next(&row));
  GB_EXPECT_ERROR(CheckCsvFieldCount(row, 2), "h.csv:2",
                  "expected 2 comma-separated fields (got 3)");
  GB_EXPECT_ERROR(CheckCsvFieldCount(row, 2, "x,y"), "h.csv:2",
                  "expected 2 comma-separated fields (x,y) (got 3)");
}

TEST_F(CsvTest, ParsesNumbersAndNamesTheField) {
  EXPECT_EQ(ParseCsvInt("-12", "f:3", "id"), -12);
  EXPECT_EQ(ParseCsvDouble("0.25", "f:3", "v"), 0.25);
  EXPECT_EQ(ParseCsvDouble("inf", "f:3", "v", NonFinite::kAccept),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(ParseCsvDouble("nan", "f:3", "v", NonFinite::kAccept)));
  EXPECT_EQ(ParseCsvNumbers(" 1  2\t 3 ", 3, "f:3", "t"), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(ParseCsvNonNegative("0", "f:3", "s"), 0.0);
  GB_EXPECT_ERROR(ParseCsvInt("1.5", "f:3", "id"), "f:3", "field id: '1.5' is not an integer");
  GB_EXPECT_ERROR(ParseCsvInt("", "f:3", "id"), "f:3", "field id: '' is not an integer");
  GB_EXPECT_ERROR(ParseCsvDouble("1mm", "f:3", "v"), "f:3", "field v: '1mm' is not a number");
  GB_EXPECT_ERROR(ParseCsvDouble("inf", "f:3", "v"), "f:3", "field v: 'inf' is not a finite");
  GB_EXPECT_ERROR(ParseCsvNumbers("1 2", 3, "f:3", "t"), "f:3",
                  "field t: expected 3 space-separated numbers (got 2)");
  GB_EXPECT_ERROR(ParseCsvNumbers("1 x 3", 3, "f:3", "t"), "f:3", "field t: 'x' is not a number");
  GB_EXPECT_ERROR(ParseCsvNonNegative("-1", "f:3", "s"), "f:3",
                  "field s: expected a finite number >= 0 (got '-1')");
  GB_EXPECT_ERROR(ParseCsvNonNegative("inf", "f:3", "s"), "f:3", "finite number >= 0");
}

TEST(CsvNumberText, IsTheShortestTextThatReadsBackExactly) {
  EXPECT_EQ(NumberText(0.1), "0.1");
  EXPECT_EQ(NumberText(-2.0), "-2");
  EXPECT_EQ(NumberText(std::numeric_limits<double>::infinity()), "inf");
  const std::vector<double> values = {1.0, 0.5, 1e-300};
  EXPECT_EQ(NumbersText(values), "1 0.5 1e-300");
  std::mt19937_64 rng(7);
  for (int i = 0; i < 1000; ++i) {
    const double v = std::ldexp(static_cast<double>(rng() >> 11), -40) - 4096.0;
    EXPECT_EQ(ParseCsvDouble(NumberText(v), "", "v"), v);
  }
}

TEST_F(CsvTest, StageTimesRoundTripExactly) {
  const std::vector<StageTime> times = {
      {1, 0, "segmentation", 0.1 + 0.2}, {1, 0, "icp", 0.0}, {2, 5, "icp", 1e-7}};
  const fs::path path = dir_.path() / "m_x-test.stages.csv";
  WriteStageTimes(path, times);
  EXPECT_EQ(ReadFileToString(path).substr(0, 29), "scene_id,im_id,stage,seconds\n");
  const std::vector<StageTime> read = ReadStageTimes(path, {{1, 0}, {2, 5}});
  ASSERT_EQ(read.size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_EQ(read[i].scene_id, times[i].scene_id);
    EXPECT_EQ(read[i].im_id, times[i].im_id);
    EXPECT_EQ(read[i].stage, times[i].stage);
    EXPECT_EQ(read[i].seconds, times[i].seconds);  // bit-identical
  }
  // Written by hand with spaces: the one CSV rule trims them.
  const std::vector<StageTime> spaced = ReadStageTimes(
      Write("s_x-test.stages.csv", "scene_id, im_id, stage, seconds\n1, 0, icp , 2\n"));
  ASSERT_EQ(spaced.size(), 1u);
  EXPECT_EQ(spaced[0].stage, "icp");
  EXPECT_EQ(spaced[0].seconds, 2.0);
}

}  // namespace
}  // namespace glassbench::datasets

// The documented caps of docs/datasets.md "Limits" that are counts (scenes per suite, rows per CSV
// file): each is an Error naming the file and line and the limit, raised before the work is done.

#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/csv.h"
#include "glassbench/datasets/error.h"
#include "glassbench/scenarios/suite.h"
#include "test_support.h"

namespace glassbench {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// A suite whose one entry expands to `objects` x `values` scenes.
std::string SweptSuite(int objects, int values) {
  std::string text =
      "suite: big\nvariants: [lysenkov2012]\nscenes:\n  - name: s\n    frames: 1\n"
      "    for_each_object: [";
  for (int i = 0; i < objects; ++i) text += (i ? ", " : "") + std::string(i % 2 ? "glass" : "bank");
  text += "]\n    sweep:\n      key: camera.distance\n      values: [";
  for (int i = 0; i < values; ++i) {
    text += (i ? ", [" : "[") + std::to_string(0.8 + 1e-4 * i) + ", 0.95]";
  }
  text += "]\n";
  return text;
}

TEST(Limits, ASuiteBeyondTheSceneLimitIsRefusedNamingTheSweepLine) {
  static_assert(scenarios::kMaxSuiteScenes == 100'000);
  // The same entry below the limit expands (making 100,000 scenes would take a minute here).
  EXPECT_EQ(scenarios::ParseSuiteYaml(SweptSuite(4, 3), "big.yaml").scenes.size(), 12u);
  const std::string message =
      ErrorOf([] { scenarios::ParseSuiteYaml(SweptSuite(400, 251), "big.yaml"); });
  EXPECT_NE(message.find("big.yaml:9"), std::string::npos) << message;
  EXPECT_NE(message.find("400 scenes x 251 values"), std::string::npos) << message;
  EXPECT_NE(message.find("100000 scenes, the limit for one suite"), std::string::npos) << message;
}

TEST(Limits, ACsvFileBeyondTheRowLimitIsRefusedNamingTheLine) {
  testing::ScratchDir dir("csv-limit");
  std::string text = "h\n";
  for (std::size_t i = 0; i <= datasets::kMaxCsvRows; ++i) text += "1\n";
  testing::WriteText(dir / "big.csv", text);
  datasets::CsvReader reader(dir / "big.csv", {.headers = {"h"}});
  datasets::CsvRow row;
  std::size_t rows = 0;
  const std::string message = ErrorOf([&] {
    while (reader.Next(&row)) ++rows;
  });
  EXPECT_EQ(rows, datasets::kMaxCsvRows);
  EXPECT_NE(message.find("big.csv:" + std::to_string(datasets::kMaxCsvRows + 2)), std::string::npos)
      << message;
  EXPECT_NE(message.find("more than 10000000 data rows"), std::string::npos) << message;
}

}  // namespace
}  // namespace glassbench

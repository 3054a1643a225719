// The CSV files a user hands to `evaluate`: BOP results, the stages and detections side files and
// the labels side file (read against the results it belongs to). The first byte picks the reader;
// for the labels file the rest is an archive of results.csv and labels.csv.
#include "fuzz_support.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/detections.h"
#include "glassbench/reports/evaluation.h"

namespace gd = glassbench::datasets;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes = glassbench::fuzz::AsText(data + 1, size - 1);
  const int reader = data[0] % 4;
  glassbench::fuzz::ExpectCleanOutcome([&] {
    if (reader == 3) {
      const auto root = glassbench::fuzz::WriteArchive(bytes);
      const auto estimates = gd::ReadBopResults(root / "results.csv");
      glassbench::reports::ReadMethodLabels(root / "labels.csv", estimates);
      return;
    }
    const auto path = glassbench::fuzz::WriteScratchFile("input.csv", bytes);
    switch (reader) {
      case 0:
        gd::ReadBopResults(path, gd::ResultsReadOptions{});
        break;
      case 1:
        gd::ReadStageTimes(path);
        break;
      default:
        gd::ReadDetections(path);
        break;
    }
  });
  return 0;
}

// An evaluation folder as `report` reads it (evaluation.json, gt.csv, errors.csv, estimates.csv,
// estimates/, extras/, detection_matches.csv), given as an archive (fuzz_support.h).
#include "fuzz_support.h"
#include "glassbench/reports/evaluation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto root = glassbench::fuzz::WriteArchive(glassbench::fuzz::AsText(data, size));
  glassbench::fuzz::ExpectCleanOutcome([&] { glassbench::reports::ReadEvaluation(root); });
  return 0;
}

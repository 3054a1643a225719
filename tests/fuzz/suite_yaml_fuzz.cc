// Suite files as `run` and `validate` read them: parse, expand (sweeps, placements, variants) and
// resolve to the JSON that the stage hashes are made of.
#include "fuzz_support.h"
#include "glassbench/scenarios/suite.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(glassbench::fuzz::AsText(data, size));
  const auto file = glassbench::fuzz::ScratchDir() / "suite.yaml";
  glassbench::fuzz::ExpectCleanOutcome([&] {
    const auto suite = glassbench::scenarios::ParseSuiteYaml(text, file);
    glassbench::scenarios::SuiteToJson(suite);
  });
  return 0;
}

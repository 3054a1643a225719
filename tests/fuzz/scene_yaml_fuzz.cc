// Scene files as `render` and `validate` read them, resolved to the scene JSON a dataset records.
#include "fuzz_support.h"
#include "glassbench/scenarios/scene_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(glassbench::fuzz::AsText(data, size));
  const std::string file = (glassbench::fuzz::ScratchDir() / "scene.yaml").string();
  glassbench::fuzz::ExpectCleanOutcome([&] {
    const auto scene = glassbench::scenarios::ParseSceneFileYaml(text, file);
    glassbench::scenarios::ResolvedSceneJson(scene.description, &scene.models);
  });
  return 0;
}

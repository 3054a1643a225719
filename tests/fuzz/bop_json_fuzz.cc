// The BOP JSON readers: camera.json, scene_camera.json, models_info.json, test_targets_bop19.json,
// scene_meta.json, scene_gt.json, scene_gt_info.json. The first byte picks the reader.
#include "fuzz_support.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/bop_gt_format.h"

namespace gd = glassbench::datasets;
using glassbench::fuzz::ExpectCleanOutcome;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto path = glassbench::fuzz::WriteScratchFile(
      "input.json", glassbench::fuzz::AsText(data + 1, size - 1));
  ExpectCleanOutcome([&] {
    switch (data[0] % 7) {
      case 0:
        gd::ReadBopCamera(path);
        break;
      case 1:
        gd::ReadSceneCamera(path, 64, 48);
        break;
      case 2:
        gd::ReadModelsInfo(path);
        break;
      case 3:
        gd::ReadTestTargets(path);
        break;
      case 4:
        gd::ReadSceneMeta(path);
        break;
      case 5:
        gd::ReadSceneGt(path);
        break;
      default:
        gd::ReadSceneGtInfo(path);
        break;
    }
  });
  return 0;
}

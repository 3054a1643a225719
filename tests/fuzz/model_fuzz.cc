// Model files as `--model` and scene files' `models` read them: LoadModelFile of a .ply, .gltf or
// .glb (the first byte picks the extension), which parses the file and completes the model
// (diameter, eval points, base point): ReadPly for ASCII and binary PLY, ReadGltf for glTF.
#include "fuzz_support.h"
#include "glassbench/datasets/model_file.h"

namespace gd = glassbench::datasets;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kNames[] = {"model.ply", "model.gltf", "model.glb"};
  const auto path = glassbench::fuzz::WriteScratchFile(
      kNames[data[0] % 3], glassbench::fuzz::AsText(data + 1, size - 1));
  gd::ModelFileOptions options;
  options.eval_point_count = 64;  // the sampling is not what is fuzzed; keep each input fast
  glassbench::fuzz::ExpectCleanOutcome([&] { gd::LoadModelFile(path, options); });
  return 0;
}

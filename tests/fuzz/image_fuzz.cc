// The image readers of a dataset: 16-bit depth PNG, 8-bit masks and class images, 16-bit IR
// pattern images, colour images, OpenEXR (normals, ideal depth) and the run-length mask text of the
// detections side file. The first byte picks the reader.
#include "fuzz_support.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/detections.h"
#include "glassbench/datasets/exr.h"

namespace gd = glassbench::datasets;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes = glassbench::fuzz::AsText(data + 1, size - 1);
  const int reader = data[0] % 6;
  if (reader == 5) {
    glassbench::fuzz::ExpectCleanOutcome(
        [&] { gd::DecodeMaskRuns(bytes, "fuzz.detections.csv:2: mask"); });
    return 0;
  }
  const auto path =
      glassbench::fuzz::WriteScratchFile(reader == 4 ? "image.exr" : "image.png", bytes);
  glassbench::fuzz::ExpectCleanOutcome([&] {
    switch (reader) {
      case 0:
        gd::ReadDepthPng(path, 0.1);
        break;
      case 1:
        gd::ReadGrayImage(path);
        break;
      case 2:
        gd::ReadGray16Image(path);
        break;
      case 3:
        gd::ReadColorImage(path);
        break;
      default:
        gd::ReadExr(path);
        break;
    }
  });
  return 0;
}

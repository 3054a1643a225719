// A BOP dataset as `estimate`, `evaluate` and `inspect` open it, given as an archive
// (fuzz_support.h): camera.json, models/, test_targets_bop19.json and the scenes of test/ with
// their cameras, meta, ground truth and images. Opens it, loads every image's observation and
// ground truth and every model.
#include "fuzz_support.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/ground_truth.h"

namespace gd = glassbench::datasets;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto root = glassbench::fuzz::WriteArchive(glassbench::fuzz::AsText(data, size));
  glassbench::fuzz::ExpectCleanOutcome([&] {
    const gd::AnnotatedDataset annotated = gd::AnnotatedDataset::Open(root, "test");
    const gd::BopDataset& dataset = annotated.dataset();
    for (const auto& [id, scene] : dataset.scenes()) {
      const int scene_id = id;  // clang 14 lambdas cannot capture a structured binding
      for (const int im_id : scene.image_ids) {
        glassbench::fuzz::ExpectCleanOutcome([&] { dataset.LoadObservation(scene_id, im_id); });
        glassbench::fuzz::ExpectCleanOutcome(
            [&] { gd::LoadGroundTruth(annotated, scene_id, im_id); });
      }
    }
    dataset.LoadModels();
  });
  return 0;
}

// The whole Lysenkov et al. pipeline (papers/000) on the real Kinect frame of its authors' sample,
// and its errors.
#include "methods/lysenkov2012/lysenkov2012.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <gtest/gtest.h>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/engine/registry.h"
#include "glassbench/scenarios/commands.h"
#include "test_support.h"
#include "wg_sample.h"

namespace glassbench::engine {
namespace {

using testing::LoadWgModels;
using testing::LoadWgObservation;

// What the authors' implementation finds on this frame (the sample's README): the bottom centres
// of the glass and of the middle cup in the camera frame, metres. Not ground truth, but the
// reference the issue sets: within 1.5 cm.
const Eigen::Vector3d kGlassAt(0.007, -0.064, 0.869);
const Eigen::Vector3d kCupAt(-0.030, 0.007, 0.829);

TEST(Lysenkov2012, FindsBothGlassesOfTheRealKinectFrame) {
  MethodOptions options = Registry::Default().DefaultOptions("lysenkov2012");
  options.Set("report_every_model", true);
  const std::unique_ptr<PoseEstimator> made = Registry::Default().Create("lysenkov2012", options);
  auto& estimator = dynamic_cast<Lysenkov2012Estimator&>(*made);
  const datasets::Observation obs = LoadWgObservation();
  estimator.Train({LoadWgModels(), obs.intrinsics, {}});
  const LysenkovResult fitted = estimator.EstimateWithFits(obs);
  const EstimationResult& result = fitted.result;
  for (const SegmentFit& d : fitted.fits) {
    std::cout << "segment " << d.segment_index << " obj " << d.obj_id << " cost " << d.cost
              << (d.recognised ? " recognised" : "") << " at "
              << d.cam_from_obj.translation.transpose() << "\n";
  }
  ASSERT_EQ(result.status, EstimationStatus::kOk);
  // GLASSBENCH_WRITE_DOC_IMAGES=1 regenerates the overlay docs/engine.md shows.
  if (std::getenv("GLASSBENCH_WRITE_DOC_IMAGES") != nullptr) {
    datasets::WriteImageAtomically(testing::SourceDir() / "docs/images/engine_wg_overlay.png",
                                   scenarios::DrawEstimationOverlay(obs, estimator.Estimate(obs)));
  }

  // The recognised detection nearest each reference position, and its label.
  for (const auto& [obj_id, at] : {std::pair{1, kGlassAt}, std::pair{2, kCupAt}}) {
    const SegmentFit* nearest = nullptr;
    for (const SegmentFit& d : fitted.fits) {
      if (!d.recognised) continue;
      if (!nearest || (d.cam_from_obj.translation - at).norm() <
                          (nearest->cam_from_obj.translation - at).norm()) {
        nearest = &d;
      }
    }
    ASSERT_NE(nearest, nullptr);
    std::cout << "obj " << obj_id << ": recognised as " << nearest->obj_id << " at "
              << nearest->cam_from_obj.translation.transpose() << " (cost " << nearest->cost << ", "
              << (nearest->cam_from_obj.translation - at).norm() * 100 << " cm off)\n";
    EXPECT_EQ(nearest->obj_id, obj_id);
    EXPECT_LT((nearest->cam_from_obj.translation - at).norm(), 0.015);
  }
}

TEST(Lysenkov2012, InvalidOptionsAreErrorsNamingTheField) {
  LysenkovOptions bad;
  bad.max_refined_hypotheses = 0;
  GB_EXPECT_ERROR(Lysenkov2012Estimator("lysenkov2012", bad), "max_refined_hypotheses");
}

TEST(Lysenkov2012, EstimateBeforeTrainOrWithoutTheOracleMaskIsAnError) {
  const datasets::Observation obs = LoadWgObservation();
  const Registry& registry = Registry::Default();
  GB_EXPECT_ERROR(registry.Create("lysenkov2012")->Estimate(obs), "before Train");
  const std::unique_ptr<PoseEstimator> oracle = registry.Create("lysenkov2012/oracle-mask");
  oracle->Train({LoadWgModels(), obs.intrinsics, {}});
  GB_EXPECT_ERROR(oracle->Estimate(obs), "oracle masks");
  // Given, but the image holds none of the models: nothing found, not an error.
  OracleInputs none;
  none.provided = true;
  EXPECT_EQ(oracle->Estimate(obs, none).status, EstimationStatus::kNothingFound);
  datasets::Observation other = obs;
  other.intrinsics.fx = 580.0;
  GB_EXPECT_ERROR(oracle->Estimate(other), "intrinsics differ");
}

}  // namespace
}  // namespace glassbench::engine

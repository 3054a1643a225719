// The ground-truth bias of a scene (sim::GroundTruthBias, the scene key ground_truth_bias): the
// recorded poses carry a seeded, per-placement rigid offset of the stated spread, the images do not
// change, and the dataset names the bias.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_gt_format.h"
#include "glassbench/datasets/error.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::scenarios {
namespace {

TEST(GroundTruthBias, OffsetsHaveTheStatedSpreadAndAreSystematicPerPlacement) {
  sim::SceneDescription d;
  d.seed = 11;
  EXPECT_EQ(sim::GroundTruthBiasOf(d, 0, 0).translation, Eigen::Vector3d::Zero());
  EXPECT_EQ(sim::GroundTruthBiasOf(d, 0, 0).rotation, Eigen::Matrix3d::Identity());
  d.ground_truth_bias.translation_sigma = 0.004;
  d.ground_truth_bias.rotation_sigma_deg = 1.0;
  // One arrangement per scene: the same offset in every frame, another for each instance.
  EXPECT_EQ(sim::GroundTruthBiasOf(d, 0, 3).translation,
            sim::GroundTruthBiasOf(d, 7, 3).translation);
  EXPECT_NE(sim::GroundTruthBiasOf(d, 0, 3).translation,
            sim::GroundTruthBiasOf(d, 0, 4).translation);
  d.placement.per_frame = true;
  EXPECT_NE(sim::GroundTruthBiasOf(d, 0, 3).translation,
            sim::GroundTruthBiasOf(d, 7, 3).translation);
  // Over many placements: zero mean, sigma per axis (4000 draws: the sample sigma within 5 %).
  const int n = 4000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  double angle2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const datasets::Rigid3d offset = sim::GroundTruthBiasOf(d, i, 0);
    sum += offset.translation;
    sum2 += offset.translation.cwiseAbs2();
    angle2 += std::pow(Eigen::AngleAxisd(offset.rotation).angle() * 180.0 / std::numbers::pi, 2);
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(sum[a] / n, 0.0, 4.0 * 0.004 / std::sqrt(n)) << a;
    EXPECT_NEAR(std::sqrt(sum2[a] / n), 0.004, 0.05 * 0.004) << a;
  }
  // The rotation angle of a 3-D normal rotation vector: RMS sqrt(3) sigma.
  EXPECT_NEAR(std::sqrt(angle2 / n), std::sqrt(3.0), 0.05 * std::sqrt(3.0));
}

TEST(GroundTruthBias, RecordedPosesMoveAndImagesStay) {
  testing::ScratchDir dir("gt-bias");
  const std::string scene = R"(name: biased
objects: [glass, bank]
frames: 2
seed: 5
sensor: {preset: kinect_v1, resolution: [80, 60]}
)";
  const std::string bias =
      "ground_truth_bias: {translation_sigma_mm: 4, rotation_sigma_deg: 0.5}\n";
  const sim::SceneDescription exact = ParseSceneYaml(scene, "exact.yaml");
  const sim::SceneDescription biased = ParseSceneYaml(scene + bias, "biased.yaml");
  EXPECT_EQ(biased.ground_truth_bias.translation_sigma, 0.004);
  EXPECT_EQ(biased.ground_truth_bias.rotation_sigma_deg, 0.5);
  RenderSceneOptions options;
  options.samples_per_pixel = 1;
  options.progress = false;
  std::ostringstream progress;
  for (const auto& [name, d] : {std::pair{"exact", exact}, std::pair{"biased", biased}}) {
    const std::filesystem::path root = dir / name;
    datasets::WriteModels(root, SceneModels(d.ModelNames(), nullptr));
    RenderSceneFrames(d, root, options, progress);
  }
  const datasets::SceneGt true_gt = datasets::ReadSceneGt(dir / "exact/test/000001/scene_gt.json");
  const datasets::SceneGt recorded =
      datasets::ReadSceneGt(dir / "biased/test/000001/scene_gt.json");
  for (int im = 0; im < 2; ++im) {
    ASSERT_EQ(recorded.at(im).size(), 2u);
    for (int k = 0; k < 2; ++k) {
      const datasets::Rigid3d expected =
          true_gt.at(im)[k].cam_from_obj * sim::GroundTruthBiasOf(biased, im, k);
      const datasets::Rigid3d& got = recorded.at(im)[k].cam_from_obj;
      // scene_gt.json holds millimetres with BOP's precision.
      EXPECT_LT((got.translation - expected.translation).norm(), 1e-6);
      EXPECT_LT((got.rotation - expected.rotation).norm(), 1e-6);
      EXPECT_GT((got.translation - true_gt.at(im)[k].cam_from_obj.translation).norm(), 1e-4);
    }
  }
  for (const char* file : {"rgb/000000.png", "depth/000001.png", "mask_visib/000001_000001.png"}) {
    EXPECT_EQ(datasets::ReadFileToString(dir / "exact/test/000001" / file),
              datasets::ReadFileToString(dir / "biased/test/000001" / file))
        << file;
  }
  const std::string meta = datasets::ReadFileToString(dir / "biased/test/000001/scene_meta.json");
  EXPECT_NE(meta.find("ground_truth_bias"), std::string::npos);
  EXPECT_EQ(datasets::ReadFileToString(dir / "exact/test/000001/scene_meta.json")
                .find("ground_truth_bias"),
            std::string::npos);
  GB_EXPECT_ERROR(
      ParseSceneYaml(scene + "ground_truth_bias: {translation_sigma_mm: -1}\n", "bad.yaml"),
      "bad.yaml:6: ground_truth_bias.translation_sigma_mm");
  GB_EXPECT_ERROR(ParseSceneYaml(scene + "ground_truth_bias: {sigma: 4}\n", "bad.yaml"),
                  "ground_truth_bias", "sigma");
}

}  // namespace
}  // namespace glassbench::scenarios

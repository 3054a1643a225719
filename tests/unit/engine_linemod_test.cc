// linemod (engine/methods/linemod/) on simulated frames: a printed box trained from a ring grid
// of rendered training views (the train split a suite renders, rendered_views.h) and looked for
// in a view between the grid's views, an empty table, the options and determinism.
#include "methods/linemod/linemod.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/registry.h"
#include "rendered_views.h"
#include "synthetic_depth_scene.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

using datasets::ObjectModel;
using datasets::Rigid3d;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::uint64_t kSeed = 14;

// The printed cereal box alone, upright at the table centre, yaw 0; a train split of two rings of
// 16 views (22.5 degrees apart) at 0.95 m, the suites' Kinect v1.
sim::SceneDescription BoxScene() {
  sim::SceneDescription d;
  d.name = "linemod_box";
  d.objects = {"cereal_box"};
  d.seed = kSeed;
  d.table.texture.kind = sim::TextureKind::kUniform;
  d.table.texture.color = Eigen::Vector3d(0.62, 0.60, 0.56);
  d.placement.region_min = d.placement.region_max = Eigen::Vector2d::Zero();
  d.placement.random_yaw = false;
  d.sensor = sim::MakeSensorPreset("kinect_v1");
  sim::TrainingViewGrid grid;
  grid.elevations_deg = {35.0, 50.0};
  grid.azimuths = 16;
  grid.distance = 0.95;
  d.train = grid;
  return d;
}

sim::RenderOptions FastRender() {
  sim::RenderOptions o;
  o.samples_per_pixel = 1;
  return o;
}

struct Fixture {
  std::vector<ObjectModel> models = {datasets::MakeLibraryObject("cereal_box")};
  std::vector<TrainingView> views;
  datasets::Observation frame;  // the box from a view between the grid's
  Rigid3d cam_from_obj;         // its truth
  datasets::Observation empty;  // the same view of the bare table
};

// The test view: elevation 42 deg, azimuth 96 deg (7 and 6 degrees from the nearest training
// views), 1.0 m from a point 3 cm beside the box's centre, so the box is off the image centre and
// farther than in training.
const Fixture& Scenes() {
  static const Fixture* fixture = [] {
    auto* f = new Fixture;
    const sim::SceneDescription d = BoxScene();
    f->views = testing::RenderTrainingViews(d, f->models, FastRender(), kSeed);
    sim::Scene scene =
        sim::SceneSampler(f->models, sim::TrainingSceneOf(d, "cereal_box")).Sample(0);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : f->models[0].mesh.vertices) centre += v;
    centre /= static_cast<double>(f->models[0].mesh.vertices.size());
    const Eigen::Vector3d target =
        scene.objects[0].world_from_obj * centre + Eigen::Vector3d(0.03, 0.0, -0.02);
    const double el = 42.0 * kDeg, az = 8.0 * kDeg;
    const Eigen::Vector3d eye =
        target + 1.0 * Eigen::Vector3d(std::sin(az) * std::cos(el), -std::cos(az) * std::cos(el),
                                       std::sin(el));
    scene.world_from_cam = sim::LookAt(eye, target);
    const sim::Renderer renderer(f->models, FastRender());
    const sim::RenderedFrame r = renderer.Render(scene, 1, 0, kSeed);
    f->frame = r.observation;
    f->cam_from_obj = r.ground_truth.instances.at(0).cam_from_obj;
    scene.objects.clear();
    f->empty = renderer.Render(scene, 1, 1, kSeed).observation;
    return f;
  }();
  return *fixture;
}

std::unique_ptr<PoseEstimator> Trained(const std::string& variant,
                                       const MethodOptions* options = nullptr) {
  const Fixture& f = Scenes();
  const Registry& registry = Registry::Default();
  std::unique_ptr<PoseEstimator> e =
      options ? registry.Create(variant, *options) : registry.Create(variant);
  e->Train({f.models, f.frame.intrinsics, f.views});
  return e;
}

// The box's rotation error, degrees, to the truth and to the truth turned by a half turn about
// the box's vertical axis, whichever is smaller: the front and back panels carry the same brand
// print (only the confetti and the barcode differ), which linemod's 63 features per modality do
// not tell apart (the test view matches a template from behind at 94 % similarity).
double RotationErrorUpToHalfTurnDeg(const Rigid3d& estimate, const Rigid3d& truth) {
  const Eigen::Matrix3d half = datasets::AxisAngle(Eigen::Vector3d::UnitZ(), std::numbers::pi);
  double best = 180.0;
  for (const Eigen::Matrix3d& turn : {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), half}) {
    const Eigen::Matrix3d r = estimate.rotation * turn * truth.rotation.transpose();
    best = std::min(best, Eigen::AngleAxisd(r).angle() / kDeg);
  }
  return best;
}

TEST(Linemod, FindsATexturedBoxInANewViewAndRefinesItByIcp) {
  const Fixture& f = Scenes();
  ASSERT_EQ(f.views.size(), 32u);
  const auto estimator = Trained("linemod");
  const auto* linemod = dynamic_cast<const LinemodEstimator*>(estimator.get());
  ASSERT_NE(linemod, nullptr);
  EXPECT_EQ(linemod->templates() + linemod->templates_refused(), 32);
  EXPECT_GE(linemod->templates(), 30);  // an opaque printed box gives features in every view
  const LinemodResult r = linemod->EstimateWithCandidates(f.frame);
  ASSERT_EQ(r.result.status, EstimationStatus::kOk);
  ASSERT_EQ(r.result.estimates.size(), 1u);
  const datasets::Estimate& e = r.result.estimates[0];
  EXPECT_EQ(e.obj_id, f.models[0].id);
  // OpenCV's threshold 80 scales from half the maximal response to the maximal one: 90 % at the
  // coarsest level (the reported similarity, the finest level's, may lie a little lower).
  EXPECT_GE(e.score, 0.85);
  EXPECT_LE(e.score, 1.0);
  const ObjectModel& box = f.models[0];
  const double te = (e.cam_from_obj.translation - f.cam_from_obj.translation).norm();
  EXPECT_LT(te, 0.01) << "translation error " << te;
  EXPECT_LT(testing::AddS(box, e.cam_from_obj, f.cam_from_obj), 0.02 * box.diameter);
  EXPECT_LT(RotationErrorUpToHalfTurnDeg(e.cam_from_obj, f.cam_from_obj), 3.0);
  // ICP moved the template's pose closer: the template is 8 degrees and 5 cm away.
  const auto kept = std::find_if(r.candidates.begin(), r.candidates.end(),
                                 [](const LinemodCandidate& c) { return c.kept; });
  ASSERT_NE(kept, r.candidates.end());
  EXPECT_GT(kept->icp_points, 500);
  EXPECT_GT(kept->verification, 0.7);
  EXPECT_LT(testing::AddS(box, kept->cam_from_obj, f.cam_from_obj),
            0.5 * testing::AddS(box, kept->initial_cam_from_obj, f.cam_from_obj));
}

TEST(Linemod, WithoutIcpTheTemplatePoseIsCoarse) {
  const Fixture& f = Scenes();
  const auto estimator = Trained("linemod/no-icp");
  const EstimationResult r = estimator->Estimate(f.frame);
  ASSERT_EQ(r.estimates.size(), 1u);
  const double te = (r.estimates[0].cam_from_obj.translation - f.cam_from_obj.translation).norm();
  // The template's view is 8 degrees off and 5 cm nearer; the depth offset keeps it within 5 cm.
  EXPECT_LT(te, 0.05) << "translation error " << te;
  EXPECT_LT(RotationErrorUpToHalfTurnDeg(r.estimates[0].cam_from_obj, f.cam_from_obj), 20.0);
}

TEST(Linemod, AnEmptyTableGivesNoMatchAboveTheThreshold) {
  const Fixture& f = Scenes();
  const auto estimator = Trained("linemod");
  const auto* linemod = dynamic_cast<const LinemodEstimator*>(estimator.get());
  const LinemodResult r = linemod->EstimateWithCandidates(f.empty);
  EXPECT_EQ(r.matches, 0);
  EXPECT_TRUE(r.result.estimates.empty());
  EXPECT_EQ(r.result.status, EstimationStatus::kNothingFound);
  // The box's view gives matches with the same templates.
  EXPECT_GT(linemod->EstimateWithCandidates(f.frame).matches, 0);
}

TEST(Linemod, IsDeterministic) {
  const Fixture& f = Scenes();
  const auto a = Trained("linemod");
  const auto b = Trained("linemod");
  const EstimationResult ra = a->Estimate(f.frame);
  const EstimationResult rb = b->Estimate(f.frame);
  const EstimationResult ra2 = a->Estimate(f.frame);
  ASSERT_EQ(ra.estimates.size(), rb.estimates.size());
  ASSERT_EQ(ra.estimates.size(), ra2.estimates.size());
  for (std::size_t i = 0; i < ra.estimates.size(); ++i) {
    for (const EstimationResult* other : {&rb, &ra2}) {
      EXPECT_EQ(ra.estimates[i].obj_id, other->estimates[i].obj_id);
      EXPECT_EQ(ra.estimates[i].score, other->estimates[i].score);
      EXPECT_EQ(ra.estimates[i].cam_from_obj.translation,
                other->estimates[i].cam_from_obj.translation);
      EXPECT_EQ(ra.estimates[i].cam_from_obj.rotation, other->estimates[i].cam_from_obj.rotation);
    }
  }
}

TEST(Linemod, OptionErrorsNameTheOption) {
  MethodOptions options = Registry::Default().DefaultOptions("linemod");
  GB_EXPECT_ERROR(options.Set("linemod.threshold", 150.0), "linemod.threshold", "150");
  GB_EXPECT_ERROR(options.Set("linemod.no_such_option", 1.0), "linemod.no_such_option");
  options.Set("linemod.num_candidates", std::int64_t{2});
  options.Set("linemod.max_instances", std::int64_t{3});
  GB_EXPECT_ERROR(Registry::Default().Create("linemod", options), "max_instances", "got 3");
  LinemodOptions o;
  o.max_correspondence_m = 0.001;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_correspondence_m"), std::string::npos) << error;
  EXPECT_TRUE(LinemodOptions{}.IsValid(&error));
  // The rows: the method and its ablation, both needing training views.
  const VariantInfo v = Registry::Default().Variant("linemod/no-icp");
  EXPECT_TRUE(v.needs.training_views);
  EXPECT_FALSE(Registry::Default().DefaultOptions("linemod/no-icp").GetBool("refine"));
}

TEST(Linemod, TrainingNeedsViewsWithMasks) {
  const Fixture& f = Scenes();
  const auto e = Registry::Default().Create("linemod");
  GB_EXPECT_ERROR(e->Train({f.models, f.frame.intrinsics, {}}), "train split");
  std::vector<TrainingView> no_mask = {f.views[0]};
  no_mask[0].mask = cv::Mat();
  GB_EXPECT_ERROR(e->Train({f.models, f.frame.intrinsics, no_mask}), "training view 0", "mask");
  GB_EXPECT_ERROR(e->Estimate(f.frame), "Estimate before Train");
}

}  // namespace
}  // namespace glassbench::engine

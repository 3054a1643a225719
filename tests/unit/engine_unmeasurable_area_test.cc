// papers/003's method (engine/methods/unmeasurable_area/) on analytic fixtures: a fronto-parallel
// box face in front of a wall with the shadow the formula predicts cut out of the depth, whose
// keys (R1, R2, theta) and unmeasured count g are known; the table round trip and its exact
// nearest neighbour; region growing with the method's options on two boxes; the classification
// rule on either side of 2 sigma.
#include "methods/unmeasurable_area/occupancy_grid.h"
#include "methods/unmeasurable_area/unmeasurable_area.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "synthetic_depth_scene.h"

namespace glassbench::engine {
namespace {

constexpr double kBaseline = 0.075;

// A wall at z2 and a square of `side_px` at z1 whose left edge is pixel column u0 (rows
// v0..v0+side), with the projector shadow and band (rounded) left of it set to 0.
struct EdgeScene {
  datasets::CameraIntrinsics camera = testing::KinectLikeCamera();
  cv::Mat depth;
  int u0, v0, side_px, run_px;
  double z1, z2;
  EdgeScene(int u0_, double z1_, double z2_, int side = 60, bool cut_shadow = true)
      : u0(u0_), v0(200), side_px(side), z1(z1_), z2(z2_) {
    depth = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(static_cast<float>(z2)));
    depth(cv::Rect(u0, v0, side_px, side_px)).setTo(static_cast<float>(z1));
    const double w = camera.fx * kBaseline * (1.0 / z1 - 1.0 / z2);
    run_px = cut_shadow ? static_cast<int>(std::lround(w)) + 4 : 0;
    if (run_px > 0) depth(cv::Rect(u0 - run_px, v0, run_px, side_px)).setTo(0.0f);
  }
  datasets::Observation Observation() const {
    datasets::Observation o;
    o.depth = depth;
    o.intrinsics = camera;
    return o;
  }
};

const ClusterMeasurement* TheSquare(const std::vector<ClusterMeasurement>& clusters) {
  for (const ClusterMeasurement& c : clusters)
    if (!c.background) return &c;
  return nullptr;
}

TEST(UnmeasurableArea, KeysOfAnAnalyticEdgeWithinOneMillimetreAndATenthOfADegree) {
  UnmeasurableOptions options;
  for (int u0 : {150, 320, 480}) {
    const EdgeScene s(u0, 1.0, 1.4);
    const SurfaceSegmentationOptions growing = UnmeasurableGrowingOptions(options, s.camera);
    const SurfaceSegmentation seg = SegmentSurfaces(s.depth, s.camera, growing);
    const std::vector<ClusterMeasurement> clusters =
        MeasureClusters(s.depth, s.depth, s.camera, seg, growing, options);
    const ClusterMeasurement* c = TheSquare(clusters);
    ASSERT_NE(c, nullptr) << u0;
    ASSERT_TRUE(c->left.qualifies) << u0;
    EXPECT_EQ(c->left.u_edge, u0);
    const double x = s.z1 * (u0 - s.camera.cx) / s.camera.fx;
    const double r1 = std::hypot(x, s.z1);
    const double theta = std::atan2(x, s.z1) * 180.0 / std::numbers::pi;
    EXPECT_NEAR(c->left.r1_m, r1, 0.001) << u0;
    EXPECT_NEAR(c->left.theta_deg, theta, 0.1) << u0;
    // R2 along the line of sight (z2 - z1) / cos(theta), measured at the background's median
    // pixel 3 px beyond the run: within 1 mm on the axis, and exactly |B| - R1 everywhere.
    const int ub = u0 - s.run_px - 3;
    const double xb = s.z2 * (ub - s.camera.cx) / s.camera.fx;
    EXPECT_NEAR(c->left.r2_m, std::hypot(xb, s.z2) - r1, 1e-6) << u0;
    if (u0 == 320) {
      EXPECT_NEAR(c->left.r2_m, (s.z2 - s.z1) / std::cos(theta * std::numbers::pi / 180.0), 0.001);
    }
    // g: the run, as far as the window's left half (m / 2 px) reaches, in each of its 25 rows.
    EXPECT_EQ(c->left.g_px, (options.window_px + 1) * std::min(s.run_px, options.window_px / 2))
        << u0;
    EXPECT_EQ(c->left.rows_px, options.window_px + 1);
  }
}

TEST(UnmeasurableArea, EdgeWithoutABackgroundBeyondItGivesNoDecision) {
  UnmeasurableOptions options;
  // The wall in front of the square's plane: nothing farther lies beyond the edge.
  EdgeScene s(320, 1.4, 1.0, 60, false);
  const SurfaceSegmentationOptions growing = UnmeasurableGrowingOptions(options, s.camera);
  const SurfaceSegmentation seg = SegmentSurfaces(s.depth, s.camera, growing);
  const std::vector<ClusterMeasurement> clusters =
      MeasureClusters(s.depth, s.depth, s.camera, seg, growing, options);
  const ClusterMeasurement* c = TheSquare(clusters);  // points into `clusters`
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->left.qualifies);
}

TEST(UnmeasurableArea, AnalyticTableClassifiesTheFormulasShadowOpaqueAndAMissingOnePartly) {
  UnmeasurableOptions options;
  options.analytic_table = true;
  options.transparent_candidates = false;
  UnmeasurableAreaEstimator estimator("unmeasurable_area/analytic-table", options);
  estimator.Train({});
  const EdgeScene shadowed(320, 1.0, 1.4);
  const EstimationResult a = estimator.Estimate(shadowed.Observation());
  ASSERT_EQ(a.detections.size(), 1u);
  EXPECT_EQ(a.detections[0].label, "opaque");
  ASSERT_TRUE(a.detections[0].position_in_cam);
  EXPECT_NEAR(a.detections[0].position_in_cam->z(), 1.0, 1e-6);
  // No shadow (the pattern seen through a transparent part): |g - mu| = 25 x 14 px >> 2 sigma.
  EdgeScene bare(320, 1.0, 1.4, 60, false);
  const EstimationResult b = estimator.Estimate(bare.Observation());
  ASSERT_EQ(b.detections.size(), 1u);
  EXPECT_EQ(b.detections[0].label, "partly_transparent");
}

TEST(UnmeasurableArea, LearnedTableRoundTripsAndItsLookupIsTheExactNearestNeighbour) {
  UnmeasurableOptions options;
  std::vector<datasets::Observation> views;
  for (int u0 : {150, 320, 480})
    for (double z2 : {1.2, 1.4, 1.8}) views.push_back(EdgeScene(u0, 1.0, z2).Observation());
  const ShadowTable table = LearnShadowTable(views, options);
  ASSERT_EQ(table.entries().size(), views.size());
  const auto path = std::filesystem::temp_directory_path() / "glassbench_unmeasurable_table.csv";
  table.Save(path);
  const ShadowTable back = ShadowTable::Load(path);
  ASSERT_EQ(back.entries().size(), table.entries().size());
  EXPECT_EQ(back.window_px(), options.window_px);
  for (std::size_t i = 0; i < table.entries().size(); ++i) {
    EXPECT_EQ(back.entries()[i].r1_m, table.entries()[i].r1_m);
    EXPECT_EQ(back.entries()[i].g_left_px, table.entries()[i].g_left_px);
  }
  // Brute force over the scaled keys.
  for (double r1 : {0.9, 1.0, 1.3})
    for (double r2 : {0.1, 0.35, 0.9})
      for (double th : {-20.0, 0.0, 15.0}) {
        std::size_t best = 0;
        double best_d = 1e300;
        for (std::size_t i = 0; i < back.entries().size(); ++i) {
          const ShadowEntry& e = back.entries()[i];
          const double d =
              (ScaledKey(e.r1_m, e.r2_m, e.theta_deg) - ScaledKey(r1, r2, th)).squaredNorm();
          if (d < best_d) best_d = d, best = i;
        }
        EXPECT_EQ(&back.Nearest(r1, r2, th) - back.entries().data(), static_cast<long>(best));
      }
  // A learned table classifies its own set-up as opaque.
  options.table_path = path.string();
  options.transparent_candidates = false;
  UnmeasurableAreaEstimator estimator("unmeasurable_area", options);
  estimator.Train({});
  const EstimationResult r = estimator.Estimate(EdgeScene(320, 1.0, 1.4).Observation());
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_EQ(r.detections[0].label, "opaque");
  std::filesystem::remove(path);
}

TEST(UnmeasurableArea, MalformedTablesAreClearErrors) {
  const auto path = std::filesystem::temp_directory_path() / "glassbench_unmeasurable_bad.csv";
  std::ofstream(path) << "r1_m,r2_m,theta_deg,window_px,g_left_px,g_right_px,sigma_left_px,"
                         "sigma_right_px\n1.0,0.2,x,24,10,,,\n";
  EXPECT_THROW(ShadowTable::Load(path), Error);
  std::ofstream(path) << "wrong,header\n";
  EXPECT_THROW(ShadowTable::Load(path), Error);
  EXPECT_THROW(ShadowTable::Load(path.string() + ".missing"), Error);
  UnmeasurableOptions options;  // the learned table, no path
  UnmeasurableAreaEstimator estimator("unmeasurable_area", options);
  EXPECT_THROW(estimator.Train({}), Error);
  options.window_px = 23;
  EXPECT_THROW(UnmeasurableAreaEstimator("x", options), Error);
  std::filesystem::remove(path);
}

// The cereal box stands at 23 deg, so its base line lies oblique in the image; the k = 2
// central-difference normals blend over 4 px across it and turn by only ~11 deg per 2 px along
// the image rows there. Without SurfaceSegmentationOptions::crease_angle_deg the box's front
// face joins the table along that line (one segment of 185k px, 175k of them table); the
// SurfaceSegmentation test ACreaseObliqueInTheImageLeaksWithoutTheCreaseRule measures that.
TEST(UnmeasurableArea, RegionGrowingWithTheMethodsOptionsSeparatesTwoBoxesOnATable) {
  const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject("cereal_box"),
                                                     datasets::MakeLibraryObject("milk_box_1")};
  const auto scene = testing::RenderDepthScene(
      models, {testing::OnTable(-0.15, 0.05, 0.4), testing::OnTable(0.12, -0.02, -0.6)},
      testing::LookAt({0.0, -0.77, 0.64}, {0.0, 0.0, 0.08}));
  const UnmeasurableOptions options;
  const SurfaceSegmentation seg =
      SegmentSurfaces(scene.observation.depth, scene.observation.intrinsics,
                      UnmeasurableGrowingOptions(options, scene.observation.intrinsics));
  // Every segment lies on one owner (>= 95 %), and each box is covered by segments of its own.
  std::vector<std::map<int, int>> owners(seg.segments.size());
  for (int v = 0; v < seg.labels.rows; ++v)
    for (int u = 0; u < seg.labels.cols; ++u) {
      const int l = seg.labels.at<int>(v, u);
      if (l == 0) continue;
      int owner = -1;
      for (std::size_t k = 0; k < scene.masks.size(); ++k)
        if (scene.masks[k].at<std::uint8_t>(v, u)) owner = static_cast<int>(k);
      ++owners[static_cast<std::size_t>(l - 1)][owner];
    }
  std::map<int, int> covered;
  for (const auto& o : owners) {
    int best = 0, best_owner = -2, total = 0;
    for (const auto& [owner, n] : o) {
      total += n;
      if (n > best) best = n, best_owner = owner;
    }
    EXPECT_GE(best, 0.95 * total);
    covered[best_owner] += best;
  }
  for (int k : {0, 1})
    EXPECT_GE(covered[k], 0.8 * cv::countNonZero(scene.masks[static_cast<std::size_t>(k)]))
        << models[static_cast<std::size_t>(k)].name;
}

}  // namespace
}  // namespace glassbench::engine

namespace glassbench::engine {
namespace {

// A transparent cylinder (radius 4 cm, 20 cm tall) on the table at the origin: every ray that
// meets it has no depth and is a candidate; every other ray reads the table (or nothing).
struct TransparentCylinderView {
  cv::Mat depth, candidates;
  datasets::Rigid3d world_from_cam;
};
TransparentCylinderView RenderCylinderView(const datasets::CameraIntrinsics& k, double azimuth_deg,
                                           double radius, double height) {
  const double a = azimuth_deg * std::numbers::pi / 180.0, e = 25.0 * std::numbers::pi / 180.0;
  const Eigen::Vector3d target(0, 0, 0.1);
  const Eigen::Vector3d eye =
      target + Eigen::Vector3d(std::sin(a) * std::cos(e), -std::cos(a) * std::cos(e), std::sin(e));
  TransparentCylinderView view;
  view.world_from_cam = testing::LookAt(eye, target);
  view.depth = cv::Mat(k.height, k.width, CV_32FC1, cv::Scalar(0.0f));
  view.candidates = cv::Mat(k.height, k.width, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d ray_cam((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d d = view.world_from_cam.rotation * ray_cam;
      // The side: |(o + s d)_xy| = r, 0 <= z <= h; the top cap z = h.
      bool hit = false;
      const double qa = d.x() * d.x() + d.y() * d.y();
      const double qb = 2 * (eye.x() * d.x() + eye.y() * d.y());
      const double qc = eye.x() * eye.x() + eye.y() * eye.y() - radius * radius;
      const double disc = qb * qb - 4 * qa * qc;
      if (disc >= 0 && qa > 0) {
        const double s = (-qb - std::sqrt(disc)) / (2 * qa);
        const double z = eye.z() + s * d.z();
        hit = s > 0 && z >= 0 && z <= height;
      }
      if (!hit && d.z() < 0) {
        const double s = (height - eye.z()) / d.z();
        const Eigen::Vector3d p = eye + s * d;
        hit = s > 0 && p.head<2>().norm() <= radius;
      }
      if (hit) {
        view.candidates.at<unsigned char>(v, u) = 255;
      } else if (d.z() < 0) {
        const double s = -eye.z() / d.z();  // the table z = 0; z_cam = s (ray_cam has z = 1)
        const Eigen::Vector3d p = eye + s * d;
        if (std::abs(p.x()) < 1.5 && std::abs(p.y()) < 1.5)
          view.depth.at<float>(v, u) = static_cast<float>(s);
      }
    }
  }
  return view;
}

double IoUWithCylinder(const OccupancyGrid& grid, double radius, double height) {
  int inter = 0, uni = 0;
  for (int i = 0; i < grid.size(); ++i) {
    const Eigen::Vector3d c = grid.Centre(i);
    const bool solid = c.head<2>().norm() <= radius && c.z() <= height;
    const bool found = grid.Transparent(i);
    inter += solid && found;
    uni += solid || found;
  }
  return uni == 0 ? 0.0 : static_cast<double>(inter) / uni;
}

TEST(OccupancyGrid, NoiseFreeOrbitOfATransparentCylinderConvergesToTheSolid) {
  const datasets::CameraIntrinsics k = testing::KinectLikeCamera();
  const double radius = 0.04, height = 0.20;
  std::vector<TransparentCylinderView> views;
  std::vector<datasets::Rigid3d> poses;
  for (int i = 0; i < 12; ++i) {
    views.push_back(RenderCylinderView(k, 30.0 * i, radius, height));
    poses.push_back(views.back().world_from_cam);
  }
  // The orbit's centre from the axes alone: the look-at point.
  const Eigen::Vector3d centre = AxesCentre(poses);
  EXPECT_NEAR((centre - Eigen::Vector3d(0, 0, 0.1)).norm(), 0.0, 1e-6);
  OccupancyGrid grid(centre.head<2>(), OccupancyGridOptions{});
  std::vector<double> iou;
  for (int i = 0; i < 12; ++i) {
    grid.Integrate(views[i].depth, views[i].candidates, k, views[i].world_from_cam);
    iou.push_back(IoUWithCylinder(grid, radius, height));
  }
  EXPECT_LT(iou[2], iou[11]);  // more views narrow it down (3 views: the first that may count)
  EXPECT_GE(iou[11], 0.8) << "IoU after 12 views";
  // A voxel well outside the solid but seen through it from the first view is carved.
  EXPECT_FALSE(grid.Transparent(grid.IndexOf(Eigen::Vector3d(0.0, 0.12, 0.05))));
  EXPECT_TRUE(grid.Transparent(grid.IndexOf(Eigen::Vector3d(0.0, 0.0, 0.10))));
  // The spec's own free evidence, log(0.35 / 0.65), keeps a shell of voxels near the surface
  // (they are candidates in about 60 % of the views): measured IoU 0.63 here.
  OccupancyGridOptions spec;
  spec.l_free = std::log(0.35 / 0.65);
  OccupancyGrid weak(centre.head<2>(), spec);
  for (int i = 0; i < 12; ++i)
    weak.Integrate(views[i].depth, views[i].candidates, k, views[i].world_from_cam);
  EXPECT_LT(IoUWithCylinder(weak, radius, height), 0.7);
}

}  // namespace
}  // namespace glassbench::engine

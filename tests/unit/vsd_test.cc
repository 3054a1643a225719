#include "glassbench/reports/vsd.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/scenarios/vsd_renderer.h"
#include "test_support.h"

namespace glassbench::reports {
namespace {

using datasets::CameraIntrinsics;
using datasets::Rigid3d;

// Focal lengths so long that every pixel's ray is the optical axis to 1e-18: distance = depth.
CameraIntrinsics AxialK(int width, int height) {
  CameraIntrinsics k;
  k.fx = k.fy = 1e9;
  k.cx = k.cy = 0.0;
  k.width = width;
  k.height = height;
  return k;
}

cv::Mat Row(std::initializer_list<float> values) {
  cv::Mat m(1, static_cast<int>(values.size()), CV_32FC1);
  int i = 0;
  for (float v : values) m.at<float>(0, i++) = v;
  return m;
}

TEST(VsdFromDepth, IdenticalRenderingsGiveZero) {
  const CameraIntrinsics k = AxialK(4, 1);
  const cv::Mat model = Row({1000, 1010, 0, 990});
  for (const cv::Mat& test :
       {Row({1000, 1010, 0, 990}), Row({0, 0, 0, 0}), Row({900, 1200, 5, 0})}) {
    for (double e : VsdFromDepth(model, model, test, k, 100.0)) EXPECT_EQ(e, 0.0);
  }
}

TEST(VsdFromDepth, DisjointSilhouettesGiveOne) {
  const CameraIntrinsics k = AxialK(4, 1);
  const VsdErrors e =
      VsdFromDepth(Row({0, 0, 1000, 1000}), Row({1000, 1000, 0, 0}), Row({0, 0, 0, 0}), k, 100.0);
  for (double v : e) EXPECT_EQ(v, 1.0);
  // Nothing visible at all (both renderings empty): 1 by definition.
  for (double v : VsdFromDepth(Row({0, 0}), Row({0, 0}), Row({1, 1}), AxialK(2, 1), 100.0))
    EXPECT_EQ(v, 1.0);
}

// Five pixels, diameter 100 mm, delta 15 mm, worked by hand:
//   p0 gt 1000, est 1000, test 1000: both visible, |diff| 0
//   p1 gt 1000, est 1022, test 1000: gt visible; est 22 mm behind the scene (> delta), but visible
//      where gt is (eq. 14 of Hodan 2016): in the intersection, |diff| 0.22 d
//   p2 gt 0,    est 1000, test 1000: est alone: in the union only
//   p3 gt 1000, est 0,    test 900: gt 100 mm behind the scene: occluded, in neither mask
//   p4 gt 1000, est 1000, test 0: missing depth counts as visible (bop19 mode): |diff| 0
// union 4, intersection 3; cost(tau) = [0.22 >= tau]; e = (cost + 1) / 4.
TEST(VsdFromDepth, HandComputedCase) {
  const CameraIntrinsics k = AxialK(5, 1);
  const VsdErrors e =
      VsdFromDepth(Row({1000, 1022, 1000, 0, 1000}), Row({1000, 1000, 0, 1000, 1000}),
                   Row({1000, 1000, 1000, 900, 0}), k, 100.0);
  const auto& taus = VsdTaus();
  for (int i = 0; i < kVsdTauCount; ++i) {
    EXPECT_DOUBLE_EQ(e[i], taus[i] <= 0.22 ? 0.5 : 0.25) << "tau " << taus[i];
  }
  // Without the diameter normalisation tau is in mm: 22 mm >= every tau.
  VsdOptions mm;
  mm.normalized_by_diameter = false;
  for (double v : VsdFromDepth(Row({1000, 1022, 1000, 0, 1000}), Row({1000, 1000, 0, 1000, 1000}),
                               Row({1000, 1000, 1000, 900, 0}), k, 100.0, mm))
    EXPECT_DOUBLE_EQ(v, 0.5);
}

TEST(VsdFromDepth, DeltaDecidesVisibility) {
  const CameraIntrinsics k = AxialK(1, 1);
  // The model 15 mm behind the measured surface is visible (<= delta), 16 mm is not.
  EXPECT_EQ(VsdFromDepth(Row({1015}), Row({1015}), Row({1000}), k, 100.0)[0], 0.0);
  EXPECT_EQ(VsdFromDepth(Row({1016}), Row({1016}), Row({1000}), k, 100.0)[0], 1.0);
}

TEST(VsdFromDepth, DistancesAreAlongTheRay) {
  // Off-axis pixel: dist = depth * sqrt(1 + x^2 + y^2); a 10 mm depth step at x = 1 (45 degrees)
  // is a 14.14 mm distance step: 0.1414 d with d = 100 mm, above tau 0.1 and below 0.15.
  CameraIntrinsics k;
  k.fx = k.fy = 1.0;
  k.cx = 0.0;
  k.cy = 0.0;
  k.width = 2;
  k.height = 1;
  const VsdErrors e = VsdFromDepth(Row({0, 1010}), Row({0, 1000}), Row({0, 0}), k, 100.0);
  EXPECT_EQ(e[1], 1.0);  // tau 0.10
  EXPECT_EQ(e[2], 0.0);  // tau 0.15
}

TEST(VsdFromDepth, RejectsImagesOfAnotherSize) {
  GB_EXPECT_ERROR(VsdFromDepth(Row({1}), Row({1, 2}), Row({1}), AxialK(1, 1), 100.0), "2x1");
}

TEST(VsdTaus, AreTheToolkitsArange) {
  const auto& taus = VsdTaus();
  EXPECT_EQ(taus[0], 0.05);
  EXPECT_EQ(taus[1], 0.1);
  EXPECT_EQ(taus[9], 0.05 + 9 * 0.05);
}

TEST(OverlappingSphereProjections, AsTheToolkit) {
  EXPECT_TRUE(OverlappingSphereProjections(50, {0, 0, 1000}, {0, 0, 1000}));
  // Centres 0.1 apart in the normalised image plane, threshold r (1/z1 + 1/z2) = 0.1: not < .
  EXPECT_FALSE(OverlappingSphereProjections(50, {0, 0, 1000}, {100, 0, 1000}));
  EXPECT_TRUE(OverlappingSphereProjections(50, {0, 0, 1000}, {99, 0, 1000}));
  EXPECT_FALSE(OverlappingSphereProjections(50, {0, 0, 0}, {0, 0, 1000}));
}

// A renderer that must not be called.
class NoRenderer final : public ModelDepthRenderer {
 public:
  cv::Mat RenderDepth(int, const Rigid3d&, const CameraIntrinsics&) const override {
    ADD_FAILURE() << "rendered although the sphere projections do not overlap";
    return {};
  }
  bool CanRender(int) const override { return true; }
};

TEST(Vsd, FarPosesAreOneWithoutRendering) {
  CameraIntrinsics k = AxialK(8, 8);
  Rigid3d gt, est;
  gt.translation = {0.0, 0.0, 1.0};
  est.translation = {0.5, 0.0, 1.0};
  const cv::Mat test = cv::Mat::zeros(8, 8, CV_32FC1);
  for (double e : Vsd(NoRenderer(), 1, 0.1, est, gt, test, k)) EXPECT_EQ(e, 1.0);
}

// A closed box 0.1 x 0.1 x 0.05 m centred at the origin.
datasets::ObjectModel BoxModel() {
  datasets::ObjectModel m;
  m.id = 7;
  m.name = "box";
  const Eigen::Vector3d h(0.05, 0.05, 0.025);
  for (int i = 0; i < 8; ++i)
    m.mesh.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                 (i & 4) ? h.z() : -h.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.mesh.faces.emplace_back(q[0], q[1], q[2]);
    m.mesh.faces.emplace_back(q[0], q[2], q[3]);
  }
  m.diameter = datasets::ComputeDiameter(m.mesh.vertices);
  return m;
}

CameraIntrinsics SmallK() {
  CameraIntrinsics k;
  k.fx = k.fy = 200.0;
  k.cx = 31.5;
  k.cy = 23.5;
  k.width = 64;
  k.height = 48;
  return k;
}

TEST(EmbreeDepthRenderer, BoxFaceDepthIsThePlane) {
  const std::vector<datasets::ObjectModel> models = {BoxModel()};
  const auto renderer = scenarios::MakeEmbreeDepthRenderer(models);
  Rigid3d cam_from_obj;
  cam_from_obj.translation = {0.0, 0.0, 0.5};  // the face z = -0.025 faces the camera at 0.475 m
  const cv::Mat depth = renderer->RenderDepth(7, cam_from_obj, SmallK());
  ASSERT_EQ(depth.type(), CV_64FC1);
  int hits = 0;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const double d = depth.at<double>(v, u);
      const double x = (u - 31.5) / 200.0 * 0.475, y = (v - 23.5) / 200.0 * 0.475;
      const bool inside = std::abs(x) < 0.0499 && std::abs(y) < 0.0499;
      const bool outside = std::abs(x) > 0.0501 || std::abs(y) > 0.0501;
      if (inside) {
        EXPECT_NEAR(d, 0.475, 1e-12) << u << "," << v;
        ++hits;
      }
      if (outside) {
        EXPECT_EQ(d, 0.0) << u << "," << v;
      }
    }
  }
  EXPECT_GT(hits, 1000);
  GB_EXPECT_ERROR(renderer->RenderDepth(8, cam_from_obj, SmallK()), "obj_id 8");
  EXPECT_TRUE(renderer->CanRender(7));
  EXPECT_FALSE(renderer->CanRender(8));
}

TEST(EmbreeDepthRenderer, VsdOfTheTruePoseIsZeroAndOfAShiftedOneGrows) {
  const std::vector<datasets::ObjectModel> models = {BoxModel()};
  const auto renderer = scenarios::MakeEmbreeDepthRenderer(models);
  const CameraIntrinsics k = SmallK();
  Rigid3d gt;
  gt.translation = {0.0, 0.0, 0.5};
  // The test image: the box itself, measured.
  const cv::Mat test = DepthMetresToMillimetresF32(renderer->RenderDepth(7, gt, k));
  for (double e : Vsd(*renderer, 7, models[0].diameter, gt, gt, test, k)) EXPECT_EQ(e, 0.0);
  Rigid3d near = gt, far = gt;
  near.translation.x() += 0.01;
  far.translation.x() += 0.06;
  const VsdErrors a = Vsd(*renderer, 7, models[0].diameter, near, gt, test, k);
  const VsdErrors b = Vsd(*renderer, 7, models[0].diameter, far, gt, test, k);
  EXPECT_GT(a[0], 0.0);
  EXPECT_LT(a[0], b[0]);
  EXPECT_LE(b[0], 1.0);
}

// The eval mesh (MakeEvalFaces over the 4096 eval points) renders as the model does: the
// silhouettes agree and the depths differ by about the point spacing at most, for the default
// suite's glasses (thin walls) and a box (every library object passes; 9 s).
TEST(EmbreeDepthRenderer, EvalMeshRendersLikeTheModel) {
  CameraIntrinsics k;
  k.fx = k.fy = 570.0;
  k.cx = 159.5;
  k.cy = 119.5;
  k.width = 320;
  k.height = 240;
  for (const char* name : {"bank", "bottle", "bucket", "glass", "wine_glass", "milk_box_2"}) {
    SCOPED_TRACE(name);
    const datasets::ObjectModel model = datasets::MakeLibraryObject(name);
    datasets::ObjectModel full = model;
    full.eval_points_in_obj.clear();  // renders the mesh itself
    const auto eval_renderer = scenarios::MakeEmbreeDepthRenderer({model});
    const auto full_renderer = scenarios::MakeEmbreeDepthRenderer({full});
    Rigid3d pose(datasets::AxisAngle(Eigen::Vector3d(1.0, 0.3, 0.2).normalized(), 2.2),
                 Eigen::Vector3d(0.01, -0.01, 0.6));
    const cv::Mat a = eval_renderer->RenderDepth(model.id, pose, k);
    const cv::Mat b = full_renderer->RenderDepth(model.id, pose, k);
    int both = 0, either = 0;
    std::vector<double> diffs;
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const double x = a.at<double>(v, u), y = b.at<double>(v, u);
        either += (x > 0 || y > 0) ? 1 : 0;
        if (x > 0 && y > 0) {
          ++both;
          diffs.push_back(std::abs(x - y));
        }
      }
    }
    ASSERT_GT(either, 100);
    EXPECT_GT(static_cast<double>(both) / either, 0.9);
    std::sort(diffs.begin(), diffs.end());
    EXPECT_LT(diffs[diffs.size() / 2], 0.002);         // median, m
    EXPECT_LT(diffs[diffs.size() * 95 / 100], 0.015);  // 95th percentile: within VSD's delta
  }
}

}  // namespace
}  // namespace glassbench::reports

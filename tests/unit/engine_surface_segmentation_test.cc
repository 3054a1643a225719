// The smooth-surface segmentation block (surface_segmentation.h) shared by papers/004 and
// papers/003, on analytic fixtures: ideal depth images of library objects on a table
// (synthetic_depth_scene.h) whose owner of every pixel is known.
#include "glassbench/engine/surface_segmentation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/datasets/object_library.h"
#include "synthetic_depth_scene.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

using datasets::MakeLibraryObject;
using datasets::ObjectModel;
using datasets::Rigid3d;
using testing::OnTable;
using testing::RenderDepthScene;

constexpr double kDeg = std::numbers::pi / 180.0;

// Two boxes and a cylinder-like cup on the table, none touching, seen from 1 m at 40 deg.
struct TwoBoxesAndACup {
  std::vector<ObjectModel> models = {MakeLibraryObject("cereal_box"),
                                     MakeLibraryObject("milk_box_1"),
                                     MakeLibraryObject("cup_noodle")};
  std::vector<Rigid3d> world_from_obj = {OnTable(-0.2, 0.05, 25.0 * kDeg),
                                         OnTable(0.05, -0.02, -35.0 * kDeg),
                                         OnTable(0.22, -0.1, 0.0)};
  Rigid3d world_from_cam =
      testing::LookAt(Eigen::Vector3d(0.0, -0.77, 0.64), Eigen::Vector3d(0.0, 0.0, 0.08));
};

// Per segment, the pixel count of each owner (-1 = the table, k = object k).
std::vector<std::map<int, int>> OwnersOfSegments(const SurfaceSegmentation& s,
                                                 const std::vector<cv::Mat>& masks) {
  std::vector<std::map<int, int>> owners(s.segments.size());
  for (int v = 0; v < s.labels.rows; ++v) {
    for (int u = 0; u < s.labels.cols; ++u) {
      const int label = s.labels.at<int>(v, u);
      if (label == 0) continue;
      int owner = -1;
      for (std::size_t k = 0; k < masks.size(); ++k)
        if (masks[k].at<std::uint8_t>(v, u) != 0) owner = static_cast<int>(k);
      ++owners[static_cast<std::size_t>(label - 1)][owner];
    }
  }
  return owners;
}

// `faces_split`: each box face is its own segment (papers/004's 10 deg over 2 px); otherwise a
// box may be one segment (papers/003 grows object clusters, 20 deg between neighbours).
void ExpectTheAnalyticSegments(const SurfaceSegmentationOptions& options, bool faces_split) {
  const TwoBoxesAndACup s;
  const auto scene = RenderDepthScene(s.models, s.world_from_obj, s.world_from_cam);
  const SurfaceSegmentation seg =
      SegmentSurfaces(scene.observation.depth, scene.observation.intrinsics, options);
  ASSERT_FALSE(seg.segments.empty());
  const auto owners = OwnersOfSegments(seg, scene.masks);
  // Every segment lies on one surface: at least 95 % of its pixels on one owner (a box's thin
  // side face, 5 px wide, takes a few table pixels along its contact line).
  std::map<int, std::vector<int>> segments_of;  // owner -> segment areas
  for (std::size_t i = 0; i < owners.size(); ++i) {
    int best_owner = 0, best = 0, total = 0;
    for (const auto& [owner, n] : owners[i]) {
      total += n;
      if (n > best) best = n, best_owner = owner;
    }
    EXPECT_EQ(total, seg.segments[i].area_px);
    EXPECT_GE(best, 0.95 * total) << "segment " << i << " straddles two surfaces";
    EXPECT_GE(total, options.min_segment_px);
    segments_of[best_owner].push_back(total);
  }
  // No object leaks into another surface's segment (a small object swallowed by the table would
  // pass the 95 % above): at most 5 % of an object's pixels lie in segments of other owners.
  for (std::size_t k = 0; k < scene.masks.size(); ++k) {
    int leaked = 0;
    for (std::size_t i = 0; i < owners.size(); ++i) {
      int best_owner = 0, best = 0;
      for (const auto& [owner, n] : owners[i])
        if (n > best) best = n, best_owner = owner;
      const auto it = owners[i].find(static_cast<int>(k));
      if (best_owner != static_cast<int>(k) && it != owners[i].end()) leaked += it->second;
    }
    EXPECT_LE(leaked, 0.05 * cv::countNonZero(scene.masks[k])) << s.models[k].name;
  }
  // The table is one segment (it holds at least 95 % of the table's pixels).
  int table_px = 0;
  for (int v = 0; v < seg.labels.rows; ++v)
    for (int u = 0; u < seg.labels.cols; ++u) {
      bool object = false;
      for (const cv::Mat& m : scene.masks) object |= m.at<std::uint8_t>(v, u) != 0;
      table_px += (!object && scene.observation.depth.at<float>(v, u) > 0.0f) ? 1 : 0;
    }
  ASSERT_EQ(segments_of[-1].size(), 1u);
  EXPECT_GE(segments_of[-1][0], 0.95 * table_px);
  // Each box shows two or three faces, each its own segment when the normals split them: they
  // turn 90 deg at the edges.
  for (int box : {0, 1}) {
    EXPECT_GE(segments_of[box].size(), faces_split ? 2u : 1u) << s.models[box].name;
    EXPECT_LE(segments_of[box].size(), 3u) << s.models[box].name;
  }
  // The cup's curved outside is one smooth surface, its inside (seen over the rim) another: at
  // most two segments, together most of the cup (its rim and outline are boundaries).
  const int cup_px = cv::countNonZero(scene.masks[2]);
  ASSERT_GE(segments_of[2].size(), 1u);
  EXPECT_LE(segments_of[2].size(), 2u);
  int cup_segmented = 0;
  for (int area : segments_of[2]) cup_segmented += area;
  EXPECT_GE(cup_segmented, 0.75 * cup_px);
}

TEST(SurfaceSegmentation, SplitsTwoBoxesAndACupIntoTheirSmoothSurfacesTeng2014) {
  ExpectTheAnalyticSegments(SurfaceSegmentationOptions::Teng2014(), true);
}

TEST(SurfaceSegmentation, SplitsTwoBoxesAndACupIntoTheirSmoothSurfacesUnmeasurable) {
  ExpectTheAnalyticSegments(SurfaceSegmentationOptions::Unmeasurable(580.0, 0.075), false);
}

// A box at 23 deg on the table: its base line runs oblique in the image (about 1 row in 4
// columns), where the k = 2 normals blend across it and turn slowly along the rows. With the
// Unmeasurable preset the crease pixels grow nothing and the box keeps its own segments; without
// the crease rule the table and the box's front face become one segment.
TEST(SurfaceSegmentation, ACreaseObliqueInTheImageLeaksWithoutTheCreaseRule) {
  const std::vector<ObjectModel> models = {MakeLibraryObject("cereal_box")};
  const auto scene =
      RenderDepthScene(models, {OnTable(-0.15, 0.05, 0.4)}, TwoBoxesAndACup().world_from_cam);
  const int box_px = cv::countNonZero(scene.masks[0]);
  // The largest share of the box's pixels that any one table-dominated segment holds.
  auto box_in_table_segments = [&](const SurfaceSegmentationOptions& options) {
    const SurfaceSegmentation seg =
        SegmentSurfaces(scene.observation.depth, scene.observation.intrinsics, options);
    int leaked = 0;
    for (const auto& owners : OwnersOfSegments(seg, scene.masks)) {
      const int table = owners.count(-1) ? owners.at(-1) : 0;
      const int box = owners.count(0) ? owners.at(0) : 0;
      if (table > box) leaked += box;
    }
    return leaked;
  };
  SurfaceSegmentationOptions options = SurfaceSegmentationOptions::Unmeasurable(580.0, 0.075);
  ASSERT_LT(options.crease_angle_deg, 180.0);
  EXPECT_LE(box_in_table_segments(options), 0.05 * box_px);
  options.crease_angle_deg = 180.0;
  EXPECT_GE(box_in_table_segments(options), 0.5 * box_px);
}

TEST(SurfaceSegmentation, NormalsOfATiltedPlaneAreExactAndFaceTheCamera) {
  const datasets::CameraIntrinsics camera = testing::KinectLikeCamera();
  const double slope = std::tan(30.0 * kDeg);  // z = 1 + y tan(30)
  cv::Mat depth(camera.height, camera.width, CV_32FC1);
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
      depth.at<float>(v, u) = static_cast<float>(1.0 / (1.0 - (v - camera.cy) / camera.fy * slope));
  const cv::Vec3f expected = cv::normalize(cv::Vec3f(0.0f, static_cast<float>(slope), -1.0f));
  for (const auto& options : {SurfaceSegmentationOptions::Teng2014(),
                              SurfaceSegmentationOptions::Unmeasurable(580.0, 0.075)}) {
    const SurfaceSegmentation seg = SegmentSurfaces(depth, camera, options);
    ASSERT_EQ(seg.segments.size(), 1u);
    EXPECT_GE(seg.segments[0].area_px, 0.98 * camera.width * camera.height);
    for (int v = 20; v < depth.rows - 20; v += 37)
      for (int u = 20; u < depth.cols - 20; u += 41)
        EXPECT_GT(seg.normals.at<cv::Vec3f>(v, u).dot(expected), std::cos(0.5 * kDeg))
            << u << "," << v;
  }
}

TEST(SurfaceSegmentation, DropsSmallRegionsAndHonoursTheValidMask) {
  const datasets::CameraIntrinsics camera = testing::KinectLikeCamera();
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(2.0f));
  depth(cv::Rect(100, 100, 10, 10)).setTo(1.0f);  // 100 px step: under min_segment_px
  depth(cv::Rect(300, 200, 40, 40)).setTo(1.0f);  // 1600 px: kept
  SurfaceSegmentationOptions options = SurfaceSegmentationOptions::Teng2014();
  options.bilateral_diameter_px = 0;
  options.max_normal_angle_deg = 180.0;  // depth alone: the square's rim stays with it
  const SurfaceSegmentation seg = SegmentSurfaces(depth, camera, options);
  ASSERT_EQ(seg.segments.size(), 2u);  // the background and the 40 x 40 square
  EXPECT_EQ(seg.labels.at<int>(105, 105), 0);
  const cv::Mat square = seg.Mask(1);
  EXPECT_EQ(cv::countNonZero(square), 1600);
  EXPECT_EQ(seg.segments[1].box, cv::Rect(300, 200, 40, 40));
  EXPECT_NEAR(seg.segments[1].centroid_px.x, 319.5, 1e-9);
  // A valid mask that removes the square's left half leaves 800 px of it.
  cv::Mat valid(depth.size(), CV_8UC1, cv::Scalar(255));
  valid(cv::Rect(300, 200, 20, 40)).setTo(0);
  const SurfaceSegmentation masked = SegmentSurfaces(depth, camera, options, valid);
  ASSERT_EQ(masked.segments.size(), 2u);
  EXPECT_EQ(masked.segments[1].area_px, 800);
  EXPECT_EQ(masked.labels.at<int>(210, 305), 0);
}

TEST(SurfaceSegmentation, RejectsBadInputsAndOptions) {
  const datasets::CameraIntrinsics camera = testing::KinectLikeCamera();
  const cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(1.0f));
  SurfaceSegmentationOptions options;
  GB_EXPECT_ERROR(SegmentSurfaces(cv::Mat(), camera, options), "depth must not be empty");
  GB_EXPECT_ERROR(SegmentSurfaces(cv::Mat(camera.height, camera.width, CV_16UC1), camera, options),
                  "CV_32FC1");
  GB_EXPECT_ERROR(SegmentSurfaces(depth(cv::Rect(0, 0, 320, 240)).clone(), camera, options),
                  "but the camera is 640x480");
  options.normal_window_px = 9;
  GB_EXPECT_ERROR(SegmentSurfaces(depth, camera, options), "normal_window_px must be 1, 3, 5 or 7");
  options = {};
  options.connectivity = 6;
  GB_EXPECT_ERROR(SegmentSurfaces(depth, camera, options), "connectivity must be 4 or 8");
  options = {};
  options.crease_angle_deg = -1.0;
  GB_EXPECT_ERROR(SegmentSurfaces(depth, camera, options), "crease_angle_deg must be in [0, 180]");
  GB_EXPECT_ERROR(SegmentSurfaces(depth, camera, {}).Mask(5), "out of range");
}

}  // namespace
}  // namespace glassbench::engine

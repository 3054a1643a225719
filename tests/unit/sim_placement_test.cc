// Placement (sampler.h): footprints on the table and in front of the wall, hull footprints and
// contact, random object counts and subsets (ObjectEntry), object-free scenes; and their scene-file
// keys (scene_yaml.h). The geometric checks use OpenCV's hull, point-polygon distance and convex
// intersection, not the sampler's own polygon code.

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

const std::vector<std::string> kBoxes = {"cereal_box", "cup_noodle", "milk_box_1", "milk_box_2"};

std::vector<datasets::ObjectModel> Library(const std::vector<std::string>& names) {
  std::vector<datasets::ObjectModel> models;
  for (const std::string& n : names) models.push_back(datasets::MakeLibraryObject(n));
  return models;
}

// The footprint of a placed object in millimetres (float precision is then 1e-5 mm at 0.3 m).
std::vector<cv::Point2f> HullMm(const datasets::ObjectModel& m, const Rigid3d& world_from_obj) {
  std::vector<cv::Point2f> points;
  for (const Eigen::Vector3d& v : m.mesh.vertices) {
    const Eigen::Vector3d w = world_from_obj * v;
    points.emplace_back(static_cast<float>(w.x() * 1e3), static_cast<float>(w.y() * 1e3));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(points, hull);
  return hull;
}

// Distance of two convex polygons that do not overlap, mm: the nearest pair has a vertex of one.
double DistanceMm(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double d = 1e30;
  for (const cv::Point2f& p : a) d = std::min(d, std::abs(cv::pointPolygonTest(b, p, true)));
  for (const cv::Point2f& p : b) d = std::min(d, std::abs(cv::pointPolygonTest(a, p, true)));
  return d;
}

// Signed distance of `p` from the line through a and b, mm (positive to the left).
double SideMm(const cv::Point2f& a, const cv::Point2f& b, const cv::Point2f& p) {
  const cv::Point2d ab = cv::Point2d(b) - cv::Point2d(a), ap = cv::Point2d(p) - cv::Point2d(a);
  return (ab.x * ap.y - ab.y * ap.x) / std::hypot(ab.x, ab.y);
}

// Two convex polygons overlap by more than `tolerance_mm`: a vertex of one lies that deep inside
// the other, or two edges cross each other by that much (two thin crossed boxes). Touching ones
// do not. (OpenCV's intersectConvexConvex returns a whole polygon for some touching pairs.)
bool OverlapMm(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b,
               double tolerance_mm = 1e-3) {
  for (const cv::Point2f& p : a) {
    if (cv::pointPolygonTest(b, p, true) > tolerance_mm) return true;
  }
  for (const cv::Point2f& p : b) {
    if (cv::pointPolygonTest(a, p, true) > tolerance_mm) return true;
  }
  for (std::size_t i = 0; i < a.size(); ++i) {
    const cv::Point2f& a0 = a[i];
    const cv::Point2f& a1 = a[(i + 1) % a.size()];
    for (std::size_t j = 0; j < b.size(); ++j) {
      const cv::Point2f& b0 = b[j];
      const cv::Point2f& b1 = b[(j + 1) % b.size()];
      const double s0 = SideMm(a0, a1, b0), s1 = SideMm(a0, a1, b1);
      const double t0 = SideMm(b0, b1, a0), t1 = SideMm(b0, b1, a1);
      if (std::min(s0, s1) < -tolerance_mm && std::max(s0, s1) > tolerance_mm &&
          std::min(t0, t1) < -tolerance_mm && std::max(t0, t1) > tolerance_mm)
        return true;
    }
  }
  return false;
}

TEST(PlacementTestSupport, OverlapSeesCrossedBoxesAndNotTouchingOnes) {
  const std::vector<cv::Point2f> wide = {{-50, -1}, {50, -1}, {50, 1}, {-50, 1}};
  const std::vector<cv::Point2f> tall = {{-1, -50}, {1, -50}, {1, 50}, {-1, 50}};
  const std::vector<cv::Point2f> above = {{-50, 1}, {50, 1}, {50, 3}, {-50, 3}};
  const std::vector<cv::Point2f> inside = {{-10, -0.5}, {10, -0.5}, {10, 0.5}, {-10, 0.5}};
  EXPECT_TRUE(OverlapMm(wide, tall));  // no vertex inside the other
  EXPECT_TRUE(OverlapMm(wide, inside));
  EXPECT_FALSE(OverlapMm(wide, above));
  EXPECT_NEAR(DistanceMm(wide, above), 0.0, 1e-6);
}

SceneDescription Boxes(std::uint64_t seed) {
  SceneDescription d;
  d.objects = {"cereal_box", "cup_noodle", "milk_box_1", "milk_box_2"};
  d.seed = seed;
  d.placement.pose = PlacementPose::kMixed;
  d.placement.per_frame = true;
  return d;
}

TEST(Placement, FootprintsLieOnTheTableAndInFrontOfTheWall) {
  const std::vector<datasets::ObjectModel> models = Library({"cereal_box", "wine_glass", "glass"});
  for (FootprintShape shape : {FootprintShape::kCircle, FootprintShape::kHull}) {
    SceneDescription d;
    d.objects = {"cereal_box", "wine_glass", "glass"};
    d.table.size = Eigen::Vector2d(0.6, 0.5);
    d.wall.enabled = true;
    d.wall.distance = 0.15;  // on the table: the wall cuts off its far strip
    // Centres anywhere on the table: only the bounds test keeps the objects on it.
    d.placement.region_min = Eigen::Vector2d(-0.3, -0.25);
    d.placement.region_max = Eigen::Vector2d(0.3, 0.25);
    d.placement.pose = PlacementPose::kMixed;
    d.placement.footprint = shape;
    d.placement.per_frame = true;
    double nearest_edge_mm = 1e9, nearest_wall_mm = 1e9;
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
      d.seed = seed;
      const SceneSampler sampler(models, d);
      for (int frame = 0; frame < 5; ++frame) {
        for (const PlacedObject& p : sampler.PlaceObjects(frame)) {
          for (const cv::Point2f& v : HullMm(sampler.ModelOf(p.obj_id), p.world_from_obj)) {
            EXPECT_LE(std::abs(v.x), 300.0f + 1e-3f) << "seed " << seed;
            EXPECT_LE(std::abs(v.y), 250.0f + 1e-3f) << "seed " << seed;
            EXPECT_LE(v.y, 1e3f * (0.15f - 0.005f) + 1e-3f) << "seed " << seed;
            nearest_edge_mm = std::min(
                {nearest_edge_mm, 300.0 - std::abs(v.x), 250.0 + static_cast<double>(v.y)});
            nearest_wall_mm = std::min(nearest_wall_mm, 145.0 - static_cast<double>(v.y));
          }
        }
      }
    }
    // The bounds are reached, so the test would see an object hanging over them.
    EXPECT_LT(nearest_edge_mm, 5.0) << ToString(shape);
    EXPECT_LT(nearest_wall_mm, 5.0) << ToString(shape);
  }
}

TEST(Placement, WhatCannotFitIsAnErrorNamingTheKey) {
  const std::vector<datasets::ObjectModel> models = Library({"cereal_box", "glass"});
  SceneDescription d;
  d.objects = {"cereal_box"};
  d.table.size = Eigen::Vector2d(0.05, 0.05);  // smaller than the box's 70 x 190 mm base
  d.placement.region_min = Eigen::Vector2d(-0.02, -0.02);
  d.placement.region_max = Eigen::Vector2d(0.02, 0.02);
  d.placement.max_attempts = 50;
  GB_EXPECT_ERROR(SceneSampler(models, d).PlaceObjects(0), "placement", "cereal_box",
                  "50 over the table's edge (table.size");
  d.table.size = Eigen::Vector2d(1.0, 1.0);
  d.wall.enabled = true;
  d.wall.distance = 0.0;  // through every centre
  GB_EXPECT_ERROR(SceneSampler(models, d).PlaceObjects(0), "placement",
                  "50 at the wall (background.distance)");
  d.wall.enabled = false;
  d.objects = {"glass", "glass"};
  d.placement.region_min = d.placement.region_max = Eigen::Vector2d::Zero();
  d.placement.footprint = FootprintShape::kHull;
  GB_EXPECT_ERROR(SceneSampler(models, d).PlaceObjects(0), "placement", "object 1 (glass)",
                  "50 too near an object placed before it (placement.min_gap");
}

TEST(Placement, HullFootprintsKeepTheGapAndStandCloserThanCircles) {
  const std::vector<datasets::ObjectModel> models = Library(kBoxes);
  double closest_mm = 1e9;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SceneDescription d = Boxes(seed);
    d.placement.footprint = FootprintShape::kHull;
    d.placement.region_min = Eigen::Vector2d(-0.12, -0.12);
    d.placement.region_max = Eigen::Vector2d(0.12, 0.12);
    const SceneSampler sampler(models, d);
    const std::vector<PlacedObject> placed = sampler.PlaceObjects(0);
    ASSERT_EQ(placed.size(), 4u);
    for (std::size_t i = 0; i < placed.size(); ++i) {
      for (std::size_t j = i + 1; j < placed.size(); ++j) {
        const auto a = HullMm(sampler.ModelOf(placed[i].obj_id), placed[i].world_from_obj);
        const auto b = HullMm(sampler.ModelOf(placed[j].obj_id), placed[j].world_from_obj);
        EXPECT_FALSE(OverlapMm(a, b));
        const double gap = DistanceMm(a, b);
        EXPECT_GE(gap, 5.0 - 1e-3) << "seed " << seed;
        // Closer than the bounding circles allow: what hulls are for.
        const Footprint fa =
            FootprintOf(sampler.ModelOf(placed[i].obj_id), placed[i].world_from_obj);
        const Footprint fb =
            FootprintOf(sampler.ModelOf(placed[j].obj_id), placed[j].world_from_obj);
        closest_mm =
            std::min(closest_mm, 1e3 * ((fa.centre - fb.centre).norm() - fa.radius - fb.radius));
      }
    }
  }
  EXPECT_LT(closest_mm, 0.0);  // some pair's circles overlap, their hulls do not
}

TEST(Placement, ContactObjectsTouchTheirNearestNeighbourWithoutOverlap) {
  const std::vector<datasets::ObjectModel> models = Library(kBoxes);
  for (const double gap : {0.0, 0.003}) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      SceneDescription d = Boxes(seed);
      d.placement.footprint = FootprintShape::kHull;
      d.placement.contact = true;
      d.placement.min_gap = gap;
      const SceneSampler sampler(models, d);
      for (int frame = 0; frame < 2; ++frame) {
        const std::vector<PlacedObject> placed = sampler.PlaceObjects(frame);
        ASSERT_EQ(placed.size(), 4u);
        std::vector<std::vector<cv::Point2f>> hulls;
        for (const PlacedObject& p : placed)
          hulls.push_back(HullMm(sampler.ModelOf(p.obj_id), p.world_from_obj));
        for (std::size_t i = 0; i < hulls.size(); ++i) {
          double nearest = 1e9;
          for (std::size_t j = 0; j < hulls.size(); ++j) {
            if (j == i) continue;
            EXPECT_FALSE(OverlapMm(hulls[i], hulls[j])) << "seed " << seed;
            const double distance = DistanceMm(hulls[i], hulls[j]);
            EXPECT_GE(distance, 1e3 * gap - 1e-3) << "seed " << seed;
            nearest = std::min(nearest, distance);
          }
          // Exact contact (or exactly the gap) within 0.1 mm.
          EXPECT_NEAR(nearest, 1e3 * gap, 0.1) << "seed " << seed << " object " << i;
        }
      }
    }
  }
}

TEST(Placement, ContactOptionsAreChecked) {
  const std::vector<datasets::ObjectModel> models = Library({"glass", "cereal_box"});
  SceneDescription d;
  d.objects = {"glass", "cereal_box"};
  d.placement.contact = true;
  GB_EXPECT_ERROR(SceneSampler(models, d), "placement.contact", "footprint: hull");
  d.placement.footprint = FootprintShape::kHull;
  d.placement.min_gap = 0.0;
  GB_EXPECT_ERROR(SceneSampler(models, d), "placement.min_gap", "glass");
  d.placement.min_gap = kContactGap;
  EXPECT_EQ(SceneSampler(models, d).PlaceObjects(0).size(), 2u);
  d.objects = {"cereal_box", "cereal_box"};
  d.placement.min_gap = 0.0;  // opaque objects may touch
  EXPECT_EQ(SceneSampler(models, d).PlaceObjects(0).size(), 2u);
}

TEST(ObjectEntry, CopiesAreUniformOverTheirRange) {
  const std::vector<datasets::ObjectModel> models = Library({"cup", "glass"});
  std::map<int, int> histogram;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    SceneDescription d;
    ObjectEntry cups("cup");
    cups.copies = {1, 4};
    d.objects = {"glass", cups};
    d.seed = seed;
    d.placement.region_min = Eigen::Vector2d(-0.3, -0.3);
    d.placement.region_max = Eigen::Vector2d(0.3, 0.3);
    const SceneSampler sampler(models, d);
    const std::vector<std::string> names = sampler.DrawObjects(0);
    ASSERT_GE(names.size(), 2u);
    EXPECT_EQ(names.front(), "glass");
    const int cups_drawn = static_cast<int>(std::count(names.begin(), names.end(), "cup"));
    EXPECT_EQ(cups_drawn + 1, static_cast<int>(names.size()));
    ++histogram[cups_drawn];
    // The placed instances are the drawn ones.
    const std::vector<PlacedObject> placed = sampler.PlaceObjects(0);
    ASSERT_EQ(placed.size(), names.size());
    for (std::size_t k = 0; k < placed.size(); ++k)
      EXPECT_EQ(sampler.ModelOf(placed[k].obj_id).name, names[k]);
  }
  ASSERT_EQ(histogram.size(), 4u);
  for (const auto& [copies, n] : histogram) {
    EXPECT_GE(copies, 1);
    EXPECT_LE(copies, 4);
    EXPECT_NEAR(n, 100, 40) << copies << " copies";  // 100 +- 4.6 standard deviations
  }
}

TEST(ObjectEntry, ChooseDrawsDistinctNamesOfTheList) {
  const std::vector<datasets::ObjectModel> models = Library(kBoxes);
  std::map<std::vector<std::string>, int> subsets;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    SceneDescription d;
    ObjectEntry choose;
    choose.names = kBoxes;
    choose.count = {2, 3};
    d.objects = {choose};
    d.seed = seed;
    const std::vector<std::string> names = SceneSampler(models, d).DrawObjects(0);
    ASSERT_TRUE(names.size() == 2 || names.size() == 3) << names.size();
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
    for (const std::string& n : names)
      EXPECT_NE(std::find(kBoxes.begin(), kBoxes.end(), n), kBoxes.end()) << n;
    ++subsets[names];
  }
  // Every one of the 6 pairs and 4 triples, each about equally often (33 and 50 expected).
  ASSERT_EQ(subsets.size(), 10u);
  for (const auto& [names, n] : subsets) EXPECT_NEAR(n, names.size() == 2 ? 33 : 50, 25);
}

TEST(ObjectEntry, DrawsOncePerSceneUnlessPerFrame) {
  const std::vector<datasets::ObjectModel> models = Library(kBoxes);
  SceneDescription d;
  ObjectEntry choose;
  choose.names = kBoxes;
  choose.count = {1, 4};
  choose.copies = {1, 2};
  d.objects = {choose};
  d.seed = 21;
  d.placement.region_min = Eigen::Vector2d(-0.3, -0.3);
  d.placement.region_max = Eigen::Vector2d(0.3, 0.3);
  d.placement.footprint = FootprintShape::kHull;
  d.frames = 20;
  const SceneSampler still(models, d);
  const std::vector<PlacedObject> first = still.PlaceObjects(0);
  for (int frame = 1; frame < 20; ++frame) {
    const std::vector<PlacedObject> placed = still.PlaceObjects(frame);
    ASSERT_EQ(placed.size(), first.size());
    for (std::size_t k = 0; k < placed.size(); ++k) {
      EXPECT_EQ(placed[k].obj_id, first[k].obj_id);
      EXPECT_EQ(placed[k].world_from_obj.ToMatrix(), first[k].world_from_obj.ToMatrix());
    }
  }
  d.placement.per_frame = true;
  const SceneSampler moving(models, d);
  std::set<std::vector<std::string>> drawn;
  for (int frame = 0; frame < 20; ++frame) drawn.insert(moving.DrawObjects(frame));
  EXPECT_GT(drawn.size(), 5u);
  // Frame 17 is the same whether or not frames 0-16 were sampled, and on a fresh sampler.
  const SceneSampler fresh(models, d);
  const Scene a = fresh.Sample(17), b = moving.Sample(17);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t k = 0; k < a.objects.size(); ++k) {
    EXPECT_EQ(a.objects[k].obj_id, b.objects[k].obj_id);
    EXPECT_EQ(a.objects[k].world_from_obj.ToMatrix(), b.objects[k].world_from_obj.ToMatrix());
  }
  EXPECT_EQ(a.world_from_cam.ToMatrix(), b.world_from_cam.ToMatrix());
  // The models that may appear: each name once.
  EXPECT_EQ(d.ModelNames(), kBoxes);
  EXPECT_EQ(d.InstanceCount(), (CountRange{1, 8}));
}

TEST(ObjectEntry, EntriesAreChecked) {
  const std::vector<datasets::ObjectModel> models = Library(kBoxes);
  SceneDescription d;
  ObjectEntry e;
  e.names = {"cereal_box", "cup_noodle"};
  e.count = {1, 3};
  d.objects = {e};
  GB_EXPECT_ERROR(SceneSampler(models, d), "objects[0].count", "<= 2");
  e.count = {1, 1};
  e.names = {"cereal_box", "cereal_box"};
  d.objects = {e};
  GB_EXPECT_ERROR(SceneSampler(models, d), "objects[0].choose[1]", "twice");
  e.names = {"cereal_box", "teapot"};
  d.objects = {"cup_noodle", e};
  GB_EXPECT_ERROR(SceneSampler(models, d), "objects[1].choose[1]", "teapot");
  e.names = {"cereal_box"};
  e.copies = {3, 2};
  d.objects = {e};
  GB_EXPECT_ERROR(SceneSampler(models, d), "objects[0].copies");
}

TEST(Placement, AnObjectFreeSceneHasOnlyTableAndWall) {
  SceneDescription d;
  d.wall.enabled = true;
  d.camera.look_at_jitter = 0.0;
  const std::vector<datasets::ObjectModel> none;
  const SceneSampler sampler(none, d);
  const Scene scene = sampler.Sample(3);
  EXPECT_TRUE(scene.objects.empty());
  EXPECT_TRUE(d.ModelNames().empty());
  EXPECT_EQ(d.InstanceCount(), (CountRange{0, 0}));
  // The camera looks at the table centre.
  const Eigen::Vector3d origin_in_cam = scene.world_from_cam.Inverse() * Eigen::Vector3d::Zero();
  EXPECT_NEAR(origin_in_cam.x(), 0.0, 1e-9);
  EXPECT_NEAR(origin_in_cam.y(), 0.0, 1e-9);
  // An entry whose count may be 0 gives object-free frames too.
  const std::vector<datasets::ObjectModel> models = Library({"cup"});
  ObjectEntry maybe("cup");
  maybe.copies = {0, 1};
  d.objects = {maybe};
  d.placement.per_frame = true;
  const SceneSampler some(models, d);
  std::set<std::size_t> sizes;
  for (int frame = 0; frame < 20; ++frame) sizes.insert(some.PlaceObjects(frame).size());
  EXPECT_EQ(sizes, (std::set<std::size_t>{0, 1}));
}

TEST(FootprintHull, IsTheConvexHullOfTheProjectedVertices) {
  const datasets::ObjectModel box = datasets::MakeLibraryObject("cereal_box");
  const Rigid3d pose(datasets::AxisAngle(Eigen::Vector3d(0.3, -0.2, 1.0).normalized(), 0.7),
                     Eigen::Vector3d(0.05, -0.02, 0.1));
  const std::vector<Eigen::Vector2d> hull = FootprintHull(box, pose);
  ASSERT_GE(hull.size(), 4u);
  // Counter-clockwise and convex: every turn is to the left.
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()],
                          c = hull[(i + 2) % hull.size()];
    EXPECT_GT((b - a).x() * (c - b).y() - (b - a).y() * (c - b).x(), 0.0);
  }
  // The same area as OpenCV's hull, and every vertex inside.
  double area = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    area += 0.5 * (a.x() * b.y() - a.y() * b.x());
  }
  const std::vector<cv::Point2f> reference = HullMm(box, pose);
  EXPECT_NEAR(area * 1e6, cv::contourArea(reference), 0.1);
  std::vector<cv::Point2f> mine;
  for (const Eigen::Vector2d& v : hull)
    mine.emplace_back(static_cast<float>(v.x() * 1e3), static_cast<float>(v.y() * 1e3));
  for (const Eigen::Vector3d& v : box.mesh.vertices) {
    const Eigen::Vector3d w = pose * v;
    EXPECT_GE(
        cv::pointPolygonTest(
            mine, cv::Point2f(static_cast<float>(w.x() * 1e3), static_cast<float>(w.y() * 1e3)),
            true),
        -1e-3);
  }
}

// ---- scene files

TEST(SceneYamlObjects, ParsesNamesCopiesAndChoices) {
  const std::string yaml = R"(objects:
  - glass
  - {name: cup, copies: [1, 4]}
  - {choose: [cereal_box, cup_noodle, milk_box_1, milk_box_2], count: [3, 4]}
  - {choose: [cup_noodle, milk_box_1], copies: 2}
placement: {footprint: hull, min_gap: 0.001, contact: true}
)";
  const SceneDescription d = scenarios::ParseSceneYaml(yaml, "s.yaml");
  ASSERT_EQ(d.objects.size(), 4u);
  EXPECT_TRUE(d.objects[0].IsSingle());
  EXPECT_EQ(d.objects[1].names, (std::vector<std::string>{"cup"}));
  EXPECT_EQ(d.objects[1].copies, (CountRange{1, 4}));
  EXPECT_EQ(d.objects[2].names, kBoxes);
  EXPECT_EQ(d.objects[2].count, (CountRange{3, 4}));
  EXPECT_EQ(d.objects[3].count, (CountRange{1, 1}));
  EXPECT_EQ(d.objects[3].copies, (CountRange{2, 2}));
  EXPECT_EQ(d.placement.footprint, FootprintShape::kHull);
  EXPECT_TRUE(d.placement.contact);
  EXPECT_EQ(d.ModelNames(), (std::vector<std::string>{"glass", "cup", "cereal_box", "cup_noodle",
                                                      "milk_box_1", "milk_box_2"}));
  // The resolved description records every key (the suite hashes it, resume compares it).
  const std::vector<datasets::ObjectModel> models = Library(d.ModelNames());
  const std::string json = scenarios::SceneDescriptionToJson(d, SceneSampler(models, d).Sample(0));
  EXPECT_NE(
      json.find(R"("objects":["glass",{"name":"cup","copies":[1,4]},{"choose":["cereal_box")"),
      std::string::npos)
      << json;
  EXPECT_NE(json.find(R"("count":[3,4],"copies":[1,1]})"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("footprint":"hull","min_gap":0.001,"contact":true)"), std::string::npos)
      << json;
  // No objects: a background image.
  EXPECT_TRUE(scenarios::ParseSceneYaml("objects: []\n", "s.yaml").objects.empty());
}

TEST(SceneYamlObjects, MalformedEntriesNameFileLineAndKey) {
  const auto parse = [](const std::string& objects, const std::string& rest = "") {
    return scenarios::ParseSceneYaml("frames: 1\nobjects:\n  - glass\n  - " + objects + "\n" + rest,
                                     "s.yaml");
  };
  GB_EXPECT_ERROR(parse("{name: cup, copies: [3, 1]}"), "s.yaml:4", "objects[1].copies",
                  "min must not exceed max");
  GB_EXPECT_ERROR(parse("{name: cup, copies: [1.5, 2]}"), "s.yaml:4", "objects[1].copies",
                  "whole numbers");
  GB_EXPECT_ERROR(parse("{name: cup, copies: many}"), "s.yaml:4", "objects[1].copies", "integer");
  GB_EXPECT_ERROR(parse("{name: cup, count: 2}"), "s.yaml:4", "objects[1].count", "unknown key");
  GB_EXPECT_ERROR(parse("{name: cup, choose: [glass]}"), "s.yaml:4", "objects[1]", "either");
  GB_EXPECT_ERROR(parse("{copies: 2}"), "s.yaml:4", "objects[1]", "either");
  GB_EXPECT_ERROR(parse("{choose: [cup, glass], count: 3}"), "s.yaml:4", "objects[1].count",
                  "[0, 2]");
  GB_EXPECT_ERROR(parse("{choose: [cup, cup]}"), "s.yaml:4", "objects[1].choose[1]", "twice");
  GB_EXPECT_ERROR(parse("{choose: [cup, teapot]}"), "s.yaml:4", "objects[1].choose[1]", "teapot");
  GB_EXPECT_ERROR(parse("{choose: []}"), "s.yaml:4", "objects[1].choose", "non-empty");
  GB_EXPECT_ERROR(parse("{name: teapot}"), "s.yaml:4", "objects[1].name", "teapot");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: glass\n", "s.yaml"), "s.yaml:1", "objects",
                  "list");
  GB_EXPECT_ERROR(parse("cup", "placement: {contact: true}\n"), "s.yaml:5", "placement.contact",
                  "footprint: hull");
  GB_EXPECT_ERROR(parse("cup", "placement: {footprint: square}\n"), "s.yaml:5",
                  "placement.footprint", "square");
}

}  // namespace
}  // namespace glassbench::sim

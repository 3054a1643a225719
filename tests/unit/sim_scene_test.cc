// The Embree layer (ray_scene.h) against brute force and analytic answers, scene presets, textures.

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/simulator/ground_truth.h"
#include "glassbench/simulator/random.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/scene.h"
#include "glassbench/simulator/texture.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

// A closed sphere mesh: an octahedron subdivided `levels` times, vertices projected on the sphere.
datasets::ObjectModel SphereModel(int id, double radius, int levels) {
  datasets::ObjectModel m;
  m.id = id;
  m.name = "sphere" + std::to_string(id);
  m.mesh = datasets::MakeGeodesicSphere(radius, levels);
  m.diameter = 2.0 * radius;
  m.base_point_in_obj = Eigen::Vector3d(0, 0, -radius);
  return m;
}

struct BruteHit {
  bool hit = false;
  double t = std::numeric_limits<double>::infinity();
  int primitive = -1;
  double margin = 1.0;      // smallest barycentric coordinate of the hit (near 0: on an edge)
  double runner_up = 1e30;  // t of the next-closest triangle
};

BruteHit BruteForce(const datasets::ObjectModel& m, const Rigid3d& world_from_obj,
                    const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  BruteHit best;
  for (std::size_t i = 0; i < m.mesh.faces.size(); ++i) {
    const Eigen::Vector3i& f = m.mesh.faces[i];
    const Eigen::Vector3d a = world_from_obj * m.mesh.vertices[f[0]];
    const Eigen::Vector3d b = world_from_obj * m.mesh.vertices[f[1]];
    const Eigen::Vector3d c = world_from_obj * m.mesh.vertices[f[2]];
    const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d s = o - a, q = s.cross(e1);
    const double u = s.dot(p) / det, v = d.dot(q) / det, t = e2.dot(q) / det;
    if (u < 0 || v < 0 || u + v > 1 || t <= 1e-6) continue;
    if (t < best.t) {
      best.runner_up = best.t;
      best.hit = true;
      best.t = t;
      best.primitive = static_cast<int>(i);
      best.margin = std::min({u, v, 1.0 - u - v});
    } else {
      best.runner_up = std::min(best.runner_up, t);
    }
  }
  return best;
}

Scene EmptyScene() {
  Scene scene;
  scene.table.size = Eigen::Vector2d(1e-3, 1e-3);  // out of the way
  scene.sensor.camera = CameraIntrinsics{150.0, 150.0, 79.5, 59.5, 160, 120};
  return scene;
}

TEST(RayScene, MatchesBruteForceRayTriangle) {
  // A lumpy closed mesh: a sphere with hashed radial offsets, rotated and moved.
  datasets::ObjectModel m = SphereModel(1, 0.05, 2);
  for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i) {
    m.mesh.vertices[i] *= 1.0 + 0.3 * RandomStream(7, "lump").Uniform(i);
  }
  const std::vector<datasets::ObjectModel> models = {m};
  RayScene rays(models);
  Scene scene = EmptyScene();
  const Rigid3d world_from_obj(datasets::AxisAngle(Eigen::Vector3d(1, 2, 3).normalized(), 0.7),
                               Eigen::Vector3d(0.1, -0.2, 1.0));
  scene.objects = {PlacedObject{1, world_from_obj}};
  rays.SetScene(scene);
  const RandomStream rng(11, "rays");
  int hits = 0, misses = 0, compared = 0;
  for (int k = 0; k < 4000; ++k) {
    const std::uint64_t b = 6 * static_cast<std::uint64_t>(k);
    const Eigen::Vector3d dir_from = Eigen::Vector3d(
        rng.Uniform(b, -1, 1), rng.Uniform(b + 1, -1, 1), rng.Uniform(b + 2, -1, 1));
    if (dir_from.norm() < 0.1) continue;
    const Eigen::Vector3d origin = world_from_obj.translation + 0.5 * dir_from.normalized();
    const Eigen::Vector3d aim =
        world_from_obj.translation + Eigen::Vector3d(rng.Uniform(b + 3, -0.08, 0.08),
                                                     rng.Uniform(b + 4, -0.08, 0.08),
                                                     rng.Uniform(b + 5, -0.08, 0.08));
    const Eigen::Vector3d d = (aim - origin).normalized();
    const BruteHit brute = BruteForce(m, world_from_obj, origin, d);
    if (brute.hit && brute.margin < 1e-6) continue;  // on an edge: either triangle is right
    ++compared;
    const SurfaceHit hit = rays.Intersect(origin, d);
    ASSERT_EQ(hit.hit(), brute.hit) << "ray " << k;
    EXPECT_EQ(rays.Occluded(origin, d, 1e-6, 1e30), brute.hit) << "ray " << k;
    if (!brute.hit) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_EQ(hit.kind, HitKind::kObject);
    EXPECT_EQ(hit.instance, 0);
    EXPECT_NEAR(hit.t, brute.t, 1e-5) << "ray " << k;
    if (brute.runner_up - brute.t > 1e-9) {
      EXPECT_EQ(hit.primitive, brute.primitive) << "ray " << k;
    }
    EXPECT_NEAR((hit.point - (origin + brute.t * d)).norm(), 0.0, 1e-5);
    EXPECT_NEAR(hit.normal.norm(), 1.0, 1e-9);
    EXPECT_EQ(hit.front_face, d.dot(hit.normal) < 0.0);
    ASSERT_NE(hit.material, nullptr);
  }
  EXPECT_GT(compared, 3500);
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 200);
}

TEST(RayScene, Intersect16MatchesIntersect) {
  const std::vector<datasets::ObjectModel> models = {SphereModel(1, 0.05, 3)};
  RayScene rays(models);
  Scene scene = EmptyScene();
  scene.table.size = Eigen::Vector2d(2, 2);
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.05))}};
  rays.SetScene(scene);
  const RandomStream rng(3, "packets");
  for (int p = 0; p < 50; ++p) {
    Eigen::Vector3d o[16], d[16];
    bool valid[16];
    SurfaceHit hits[16];
    for (int i = 0; i < 16; ++i) {
      const std::uint64_t b = 16 * static_cast<std::uint64_t>(p) + static_cast<std::uint64_t>(i);
      o[i] = Eigen::Vector3d(0.0, -0.6, 0.3);
      d[i] = (Eigen::Vector3d(rng.Uniform(3 * b, -0.1, 0.1), 0.0,
                              rng.Uniform(3 * b + 1, -0.05, 0.15)) -
              o[i])
                 .normalized();
      valid[i] = rng.Uniform(3 * b + 2) < 0.9;
    }
    rays.Intersect16(o, d, valid, hits);
    for (int i = 0; i < 16; ++i) {
      if (!valid[i]) {
        EXPECT_FALSE(hits[i].hit());
        continue;
      }
      const SurfaceHit one = rays.Intersect(o[i], d[i]);
      EXPECT_EQ(hits[i].kind, one.kind);
      EXPECT_EQ(hits[i].primitive, one.primitive);
      EXPECT_NEAR(hits[i].t, one.t, 1e-9);
    }
  }
}

TEST(RayScene, TableAtKnownDistanceGivesExactIdealDepth) {
  RayScene rays({});
  Scene scene = EmptyScene();
  scene.table.size = Eigen::Vector2d(20, 20);
  // Looking straight down from 1.25 m: z forward = -z world, x right = +x, y down = -y.
  scene.world_from_cam.rotation << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  scene.world_from_cam.translation = Eigen::Vector3d(0.1, 0.2, 1.25);
  rays.SetScene(scene);
  const datasets::GroundTruth gt = ComputeGroundTruth(rays, 1, 0);
  for (int y = 0; y < gt.depth_ideal.rows; ++y) {
    for (int x = 0; x < gt.depth_ideal.cols; ++x) {
      ASSERT_EQ(gt.depth_ideal.at<float>(y, x), 1.25f) << x << "," << y;
      const cv::Vec3f n = gt.normals.at<cv::Vec3f>(y, x);
      EXPECT_NEAR(n[2], -1.0f, 1e-6f);  // the table faces the camera
      EXPECT_EQ(gt.material_class.at<std::uint8_t>(y, x), kMaterialBackground);
    }
  }
  // A tilted view: Z (not the ray length) of the table point, checked against the analytic plane.
  scene.world_from_cam =
      Rigid3d(datasets::AxisAngle(Eigen::Vector3d::UnitX(), 0.3) * scene.world_from_cam.rotation,
              Eigen::Vector3d(0.0, 0.0, 0.8));
  rays.SetScene(scene);
  const datasets::GroundTruth tilted = ComputeGroundTruth(rays, 1, 0);
  const CameraIntrinsics& k = scene.sensor.camera;
  for (int y = 0; y < k.height; y += 7) {
    for (int x = 0; x < k.width; x += 5) {
      const Eigen::Vector3d ray_cam((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0);
      const Eigen::Vector3d ray_world = scene.world_from_cam.rotation * ray_cam;
      const double z = -scene.world_from_cam.translation.z() / ray_world.z();  // ray_cam.z() = 1
      EXPECT_NEAR(tilted.depth_ideal.at<float>(y, x), z, 1e-6 * z);
    }
  }
}

TEST(RayScene, SphereSilhouetteHasAnalyticRadius) {
  const double r = 0.05, distance = 0.5;
  const std::vector<datasets::ObjectModel> models = {SphereModel(1, r, 5)};
  RayScene rays(models);
  Scene scene = EmptyScene();
  scene.sensor.camera = CameraIntrinsics{400.0, 400.0, 99.5, 99.5, 200, 200};
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.3))}};
  scene.world_from_cam.rotation << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // looking along +y
  scene.world_from_cam.translation = Eigen::Vector3d(0, -distance, 0.3);
  rays.SetScene(scene);
  const datasets::GroundTruth gt = ComputeGroundTruth(rays, 1, 0);
  ASSERT_EQ(gt.instances.size(), 1u);
  // The tangent cone: tan(alpha) = r / sqrt(D^2 - r^2); the image disc radius is f tan(alpha).
  const double radius_px = 400.0 * r / std::sqrt(distance * distance - r * r);
  const double area = std::numbers::pi * radius_px * radius_px;
  EXPECT_NEAR(gt.instances[0].px_count_all, area, 0.01 * area);
  EXPECT_EQ(gt.instances[0].px_count_all, gt.instances[0].px_count_visib);
  EXPECT_DOUBLE_EQ(gt.instances[0].visib_fract, 1.0);
  EXPECT_NEAR(gt.instances[0].bbox_obj.w, 2.0 * radius_px, 2.0);
  // Depth at the centre: the sphere's near point.
  EXPECT_NEAR(gt.depth_ideal.at<float>(100, 100), distance - r, 2e-4);
  // Normals at the centre point back at the camera.
  EXPECT_NEAR(gt.normals.at<cv::Vec3f>(100, 100)[2], -1.0f, 1e-3f);
}

TEST(RayScene, UnknownObjectIdIsAnError) {
  const std::vector<datasets::ObjectModel> models = {SphereModel(1, 0.05, 1)};
  RayScene rays(models);
  Scene scene = EmptyScene();
  scene.objects = {PlacedObject{7, Rigid3d()}};
  GB_EXPECT_ERROR(rays.SetScene(scene), "obj_id 7");
}

TEST(SensorPreset, KinectAndRealsenseFromSensorsMd) {
  const SensorRig kinect = MakeSensorPreset("kinect_v1");
  EXPECT_EQ(kinect.camera.width, 640);
  EXPECT_EQ(kinect.camera.height, 480);
  EXPECT_DOUBLE_EQ(kinect.camera.fx, 580.0);
  EXPECT_DOUBLE_EQ(kinect.depth.baseline, 0.075);
  EXPECT_DOUBLE_EQ(kinect.depth.subpixel, 0.125);
  const SensorRig d435 = MakeSensorPreset("realsense_d435");
  EXPECT_EQ(d435.camera.width, 848);
  EXPECT_DOUBLE_EQ(d435.camera.fx, 425.0);
  EXPECT_DOUBLE_EQ(d435.depth.baseline, 0.050);
  EXPECT_DOUBLE_EQ(d435.depth.subpixel, 1.0 / 32.0);
  EXPECT_EQ(d435.depth.kind, DepthSensorKind::kActiveStereo);
  GB_EXPECT_ERROR(MakeSensorPreset("kinect_v3"), "kinect_v3", "realsense_d435");
}

TEST(Texture, ProceduralTexturesAreSeededAndBounded) {
  SurfaceTexture wood;
  wood.kind = TextureKind::kWood;
  wood.seed = 5;
  SurfaceTexture other = wood;
  other.seed = 6;
  double differ = 0.0, sum = 0.0;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector2d p(0.013 * i, 0.007 * i);
    const Eigen::Vector3d a = TextureAlbedo(wood, p);
    EXPECT_EQ(a, TextureAlbedo(wood, p));
    EXPECT_TRUE((a.array() >= 0.0).all() && (a.array() <= 1.0).all());
    differ += (a - TextureAlbedo(other, p)).norm();
    sum += a.mean();
  }
  EXPECT_GT(differ, 1.0);                                                // the seed matters
  EXPECT_NEAR(sum / 400.0, wood.color.mean(), 0.3 * wood.color.mean());  // about the mean colour
  EXPECT_EQ(ParseTextureKind("painting"), TextureKind::kPainting);
  GB_EXPECT_ERROR(ParseTextureKind("marble"), "marble", "uniform");
}

// The desk texture: on the wood top, each 0.5 m cell holds a sheet of A4 (probability 0.5), a
// keyboard (0.15) or nothing, whole inside the cell; so over many cells the paper covers 0.5 x
// 0.0624 / 0.25 of the top and the keyboards 0.15 x 0.0616 / 0.25, every albedo one of the stated
// ones, the ink a share of the paper, the keys and the plastic the keyboards'; a pure function of
// the position.
TEST(Texture, DeskHoldsPapersAndKeyboardsAtTheirShares) {
  SurfaceTexture desk;
  desk.kind = TextureKind::kDesk;
  desk.color = Eigen::Vector3d(0.3, 0.25, 0.2);
  desk.seed = 3;
  const TextureSampler sampler(desk);
  int top = 0, paper = 0, ink = 0, keyboard = 0, n = 0;
  for (double x = -5.0; x < 5.0; x += 0.004) {
    for (double y = -5.0; y < 5.0; y += 0.0101) {
      const Eigen::Vector3d a = sampler.Albedo({x, y});
      ++n;
      if (a == Eigen::Vector3d::Constant(0.8)) {
        ++paper;
      } else if (a == Eigen::Vector3d::Constant(0.06)) {
        ++ink;
      } else if (a == Eigen::Vector3d::Constant(0.04) || a == Eigen::Vector3d::Constant(0.08) ||
                 a == Eigen::Vector3d::Constant(0.5)) {
        ++keyboard;
      } else {
        // The wood top: the colour times the grain's factor (0.6-1.3).
        const double factor = a.x() / desk.color.x();
        EXPECT_NEAR(a.y(), factor * desk.color.y(), 1e-9) << x << " " << y;
        EXPECT_GT(factor, 0.6);
        EXPECT_LT(factor, 1.3);
        ++top;
      }
    }
  }
  const double sheets = static_cast<double>(paper + ink) / n;
  EXPECT_NEAR(sheets, 0.5 * 0.21 * 0.297 / 0.25, 0.03);
  EXPECT_NEAR(static_cast<double>(keyboard) / n, 0.15 * 0.44 * 0.14 / 0.25, 0.015);
  const double inked = static_cast<double>(ink) / (paper + ink);
  EXPECT_GT(inked, 0.1);
  EXPECT_LT(inked, 0.4);
  EXPECT_GT(top, n / 2);
  EXPECT_EQ(TextureAlbedo(desk, {0.1, 0.2}), sampler.Albedo({0.1, 0.2}));
  SurfaceTexture other = desk;
  other.seed = 4;
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector2d p(0.0097 * i, 0.0053 * i);
    if (TextureAlbedo(other, p) != sampler.Albedo(p)) ++differ;
  }
  EXPECT_GT(differ, 50);
  EXPECT_EQ(ParseTextureKind("desk"), TextureKind::kDesk);
}

}  // namespace
}  // namespace glassbench::sim

// The captured (KinectFusion-like) models of simulator/captured_model.h against analytic shapes:
// the fused surface lies within a fraction of a voxel of the true one, the scale error scales it,
// the base modes open, close or extend the bottom, and the result is independent of the threads.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/simulator/captured_model.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {
namespace {

using datasets::ObjectModel;
using datasets::TriangleMesh;

constexpr double kRadius = 0.04;  // metres, sphere and cylinder
constexpr double kHeight = 0.10;  // metres, cylinder

// A closed cylinder of radius kRadius about +z from z = 0 to kHeight, outward faces.
TriangleMesh CylinderMesh(int segments) {
  TriangleMesh mesh;
  for (int ring = 0; ring < 2; ++ring) {
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / segments;
      mesh.vertices.emplace_back(kRadius * std::cos(a), kRadius * std::sin(a), ring * kHeight);
    }
  }
  const int bottom = static_cast<int>(mesh.vertices.size());
  mesh.vertices.emplace_back(0, 0, 0);
  mesh.vertices.emplace_back(0, 0, kHeight);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    mesh.faces.emplace_back(i, j, segments + j);
    mesh.faces.emplace_back(i, segments + j, segments + i);
    mesh.faces.emplace_back(bottom, j, i);
    mesh.faces.emplace_back(bottom + 1, segments + i, segments + j);
  }
  datasets::ComputeVertexNormals(mesh);
  return mesh;
}

ObjectModel MakeModel(TriangleMesh mesh, const Eigen::Vector3d& base) {
  ObjectModel model;
  model.id = 1;
  model.name = "shape";
  model.mesh = std::move(mesh);
  model.base_point_in_obj = base;
  datasets::FinalizeModel(model, 512, 1);
  return model;
}

// The Kinect preset (its depth noise on) with the image cropped round the optical axis: the object
// fills the middle at 0.9 m, the pixels and their noise are the full camera's.
SensorRig CroppedKinect() {
  SensorRig rig = MakeSensorPreset("kinect_v1");
  rig.camera.width = 200;
  rig.camera.height = 200;
  rig.camera.cx = 99.5;
  rig.camera.cy = 99.5;
  return rig;
}

CaptureOptions Closed() {
  CaptureOptions options;
  options.base = CaptureBase::kClosed;
  options.views = 12;
  options.voxel_size = 0.002;
  options.seed = 7;
  return options;
}

// Mean and 95th percentile of the distances.
std::pair<double, double> MeanAndP95(std::vector<double> d) {
  double sum = 0.0;
  for (double x : d) sum += x;
  std::sort(d.begin(), d.end());
  return {sum / static_cast<double>(d.size()), d[static_cast<std::size_t>(0.95 * (d.size() - 1))]};
}

double CylinderDistance(const Eigen::Vector3d& p, double radius, double height) {
  const double radial = std::hypot(p.x(), p.y()) - radius;
  const double axial = std::max(-p.z(), p.z() - height);
  if (radial <= 0.0 && axial <= 0.0) return std::min(-radial, -axial);  // inside
  return std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
}

TEST(CaptureModel, SphereSurfaceLiesWithinAFractionOfAVoxel) {
  const ObjectModel exact =
      MakeModel(datasets::MakeGeodesicSphere(kRadius, 5), Eigen::Vector3d(0, 0, -kRadius));
  CaptureReport report;
  const CaptureOptions options = Closed();
  const ObjectModel captured = CaptureModel(exact, CroppedKinect(), options, &report);
  EXPECT_EQ(report.views, 24);
  ASSERT_GT(captured.mesh.vertices.size(), 1000u);
  std::vector<double> distance;
  for (const Eigen::Vector3d& v : captured.mesh.vertices)
    distance.push_back(std::abs(v.norm() - kRadius));
  const auto [mean, p95] = MeanAndP95(distance);
  RecordProperty("mean_mm", mean * 1e3);
  RecordProperty("p95_mm", p95 * 1e3);
  EXPECT_LT(mean, 0.35 * options.voxel_size) << "mean " << mean * 1e3 << " mm";
  EXPECT_LT(p95, 1.0 * options.voxel_size) << "p95 " << p95 * 1e3 << " mm";
  // Seen from both rings the whole sphere is observed: a closed, outward surface.
  const datasets::MeshTopologyReport topology = datasets::AnalyzeTopology(captured.mesh);
  EXPECT_TRUE(topology.watertight) << topology.boundary_edges << " boundary edges";
  const double volume = 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  EXPECT_NEAR(topology.volume, volume, 0.05 * volume);
  EXPECT_NEAR(captured.diameter, 2.0 * kRadius, 2.0 * options.voxel_size);
}

TEST(CaptureModel, CylinderSurfaceLiesWithinAFractionOfAVoxel) {
  const ObjectModel exact = MakeModel(CylinderMesh(96), Eigen::Vector3d::Zero());
  const CaptureOptions options = Closed();
  const ObjectModel captured = CaptureModel(exact, CroppedKinect(), options);
  std::vector<double> distance;
  for (const Eigen::Vector3d& v : captured.mesh.vertices)
    distance.push_back(std::abs(CylinderDistance(v, kRadius, kHeight)));
  const auto [mean, p95] = MeanAndP95(distance);
  // The rims are rounded by the voxel grid (a TSDF cannot hold a sharp edge): the 95th percentile
  // is looser than the sphere's.
  EXPECT_LT(mean, 0.35 * options.voxel_size) << "mean " << mean * 1e3 << " mm";
  EXPECT_LT(p95, 1.25 * options.voxel_size) << "p95 " << p95 * 1e3 << " mm";
}

TEST(CaptureModel, ScaleErrorScalesAboutTheBasePoint) {
  const ObjectModel exact =
      MakeModel(datasets::MakeGeodesicSphere(kRadius, 5), Eigen::Vector3d(0, 0, -kRadius));
  CaptureOptions options = Closed();
  options.scale_error = 0.05;
  const ObjectModel captured = CaptureModel(exact, CroppedKinect(), options);
  // The sphere of radius 1.05 r about the base point + 1.05 r along z.
  const Eigen::Vector3d centre(0, 0, -kRadius + 1.05 * kRadius);
  double sum = 0.0, lowest = 1.0;
  for (const Eigen::Vector3d& v : captured.mesh.vertices) {
    sum += (v - centre).norm();
    lowest = std::min(lowest, v.z());
  }
  EXPECT_NEAR(sum / captured.mesh.vertices.size(), 1.05 * kRadius, 0.2 * options.voxel_size);
  EXPECT_NEAR(lowest, -kRadius, options.voxel_size);  // it still stands on its base point
  EXPECT_NEAR(captured.base_point_in_obj.z(), -kRadius, 1e-12);
}

TEST(CaptureModel, OpenBaseLeavesTheBottomMissingAndStandAddsTheTable) {
  const ObjectModel exact = MakeModel(CylinderMesh(96), Eigen::Vector3d::Zero());
  CaptureOptions options = Closed();
  options.base = CaptureBase::kOpen;
  const ObjectModel open = CaptureModel(exact, CroppedKinect(), options);
  EXPECT_GT(datasets::AnalyzeTopology(open.mesh).boundary_edges, 0);
  // No point of the open scan covers the middle of the bottom disc.
  int on_bottom = 0;
  for (const Eigen::Vector3d& v : open.mesh.vertices)
    on_bottom += std::hypot(v.x(), v.y()) < 0.5 * kRadius && std::abs(v.z()) < 0.003;
  EXPECT_EQ(on_bottom, 0);

  options.base = CaptureBase::kStand;
  options.stand_margin = 0.015;
  const ObjectModel stand = CaptureModel(exact, CroppedKinect(), options);
  // The table top around the foot is part of the model: points at z = 0 beyond the radius.
  int table = 0;
  for (const Eigen::Vector3d& v : stand.mesh.vertices)
    table += std::hypot(v.x(), v.y()) > kRadius + 0.005 && std::abs(v.z()) < 0.002;
  EXPECT_GT(table, 100);
  EXPECT_GT(stand.diameter, exact.diameter + 0.01);
}

TEST(CaptureModel, IsIndependentOfThreadCount) {
  const ObjectModel exact =
      MakeModel(datasets::MakeGeodesicSphere(kRadius, 4), Eigen::Vector3d(0, 0, -kRadius));
  CaptureOptions options = Closed();
  options.views = 6;
  options.threads = 1;
  const ObjectModel one = CaptureModel(exact, CroppedKinect(), options);
  options.threads = 2;
  const ObjectModel two = CaptureModel(exact, CroppedKinect(), options);
  ASSERT_EQ(one.mesh.vertices.size(), two.mesh.vertices.size());
  for (std::size_t i = 0; i < one.mesh.vertices.size(); ++i)
    ASSERT_EQ(one.mesh.vertices[i], two.mesh.vertices[i]) << i;
  EXPECT_EQ(one.mesh.faces, two.mesh.faces);
}

// Each point's distance to its nearest other point (brute force: a few hundred points).
std::vector<double> NearestNeighbourDistances(const std::vector<Eigen::Vector3d>& points) {
  std::vector<double> d;
  for (std::size_t i = 0; i < points.size(); ++i) {
    double best = 1e300;
    for (std::size_t j = 0; j < points.size(); ++j)
      if (j != i) best = std::min(best, (points[i] - points[j]).norm());
    d.push_back(best);
  }
  std::sort(d.begin(), d.end());
  return d;
}

// CaptureOptions::points: the scan resampled into an evenly spaced cloud with outward normals (the
// form of papers/000's models). On a sphere: the points lie on the scan's surface, their normals
// are radial, and their nearest-neighbour distances cluster at the spacing of a hexagonal cover of
// the area (d = sqrt(2 A / (sqrt(3) N))), as a Poisson-disk sample's do, where a uniform random
// sample of as many points spreads them from near 0 upward.
TEST(CaptureModel, PointsResampleTheScanEvenlyWithOutwardNormals) {
  const ObjectModel exact =
      MakeModel(datasets::MakeGeodesicSphere(kRadius, 5), Eigen::Vector3d(0, 0, -kRadius));
  CaptureOptions options = Closed();
  options.points = 500;
  CaptureReport report;
  const ObjectModel cloud = CaptureModel(exact, CroppedKinect(), options, &report);
  ASSERT_EQ(cloud.mesh.vertices.size(), 500u);
  EXPECT_TRUE(cloud.mesh.faces.empty());
  ASSERT_EQ(cloud.mesh.normals.size(), 500u);
  EXPECT_EQ(report.points, 500);
  EXPECT_GT(report.triangles, 1000);
  // Outward everywhere; radial within about 12 degrees at the median point (the scan's surface
  // carries the sensor's noise, so single normals tilt by up to a few tens of degrees).
  std::vector<double> radial;
  for (std::size_t i = 0; i < cloud.mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& p = cloud.mesh.vertices[i];
    EXPECT_LT(std::abs(p.norm() - kRadius), options.voxel_size) << i;
    EXPECT_NEAR(cloud.mesh.normals[i].norm(), 1.0, 1e-9) << i;
    radial.push_back(cloud.mesh.normals[i].dot(p.normalized()));
  }
  std::sort(radial.begin(), radial.end());
  EXPECT_GT(radial.front(), 0.5);
  EXPECT_GT(radial[radial.size() / 2], 0.95);
  const double area = 4.0 * std::numbers::pi * kRadius * kRadius;
  const double hexagonal = std::sqrt(2.0 * area / (std::sqrt(3.0) * 500.0));
  const std::vector<double> even = NearestNeighbourDistances(cloud.mesh.vertices);
  const double median = even[even.size() / 2];
  EXPECT_NEAR(median, hexagonal, 0.2 * hexagonal);
  EXPECT_GT(even[even.size() / 10], 0.8 * median);
  EXPECT_LT(even[9 * even.size() / 10], 1.2 * median);
  const std::vector<double> random =
      NearestNeighbourDistances(datasets::SampleSurface(exact.mesh, 500, 3));
  EXPECT_LT(random[random.size() / 10], 0.5 * random[random.size() / 2]);
  options.points = -1;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("points"), std::string::npos) << why;
}

TEST(CaptureModel, RejectsInvalidOptions) {
  const ObjectModel exact =
      MakeModel(datasets::MakeGeodesicSphere(kRadius, 2), Eigen::Vector3d(0, 0, -kRadius));
  CaptureOptions options;
  options.voxel_size = 0.0;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("voxel_size"), std::string::npos) << why;
  EXPECT_THROW(CaptureModel(exact, CroppedKinect(), options), Error);
  options = CaptureOptions{};
  options.views = 2;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("views"), std::string::npos) << why;
  EXPECT_THROW(ParseCaptureBase("bottomless"), Error);
  EXPECT_EQ(ParseCaptureBase(ToString(CaptureBase::kStand)), CaptureBase::kStand);
}

}  // namespace
}  // namespace glassbench::sim

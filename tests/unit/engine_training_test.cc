// The training stage of papers/000 section IV: the edge model (silhouette model, surface-edge
// model, symmetry test) and the silhouette templates over the R_x / R_y grid.
#include "methods/lysenkov2012/training.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/model_file.h"
#include "glassbench/datasets/object_library.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

constexpr double kDeg = M_PI / 180.0;

datasets::CameraIntrinsics Kinect() { return {525.0, 525.0, 319.5, 239.5, 640, 480}; }

datasets::ObjectModel WgModel(int index) {
  const std::filesystem::path path = testing::RealDataDir() /
                                     "wg_transparent_objects_kinect_sample" /
                                     ("trainObject_" + std::to_string(index) + ".ply");
  datasets::ModelFileOptions options;
  options.id = index;
  options.name = index == 1 ? "wg_glass" : "wg_middle_cup";
  return datasets::LoadModelFile(path, options);
}

double Height(const EdgeModel& model, const Eigen::Vector3d& p) {
  return model.up_axis_in_obj.dot(p - model.base_point_in_obj);
}

TEST(TrainingOptions, DefaultsAreValid) {
  std::string error;
  EXPECT_TRUE(TrainingOptions{}.IsValid(&error)) << error;
}

TEST(TrainingOptions, IsValidNamesTheBadField) {
  const auto expect_invalid = [](TrainingOptions options, const std::string& field) {
    std::string error;
    EXPECT_FALSE(options.IsValid(&error)) << field;
    EXPECT_NE(error.find(field), std::string::npos) << error;
    EXPECT_NE(error.find("got"), std::string::npos) << error;
  };
  TrainingOptions o;
  o.num_tilts = 0;
  expect_invalid(o, "num_tilts");
  o = {};
  o.num_yaws = -2;
  expect_invalid(o, "num_yaws");
  o = {};
  o.max_tilt_deg = 120;
  expect_invalid(o, "max_tilt_deg");
  o = {};
  o.min_tilt_deg = 50;
  o.max_tilt_deg = 40;
  expect_invalid(o, "max_tilt_deg");
  o = {};
  o.template_distance = -0.5;
  expect_invalid(o, "template_distance");
  o = {};
  o.crease_angle_deg = 0;
  expect_invalid(o, "crease_angle_deg");
  o = {};
  o.rim_point_fraction = 1.5;
  expect_invalid(o, "rim_point_fraction");
  o = {};
  o.splat_radius_factor = std::nan("");
  expect_invalid(o, "splat_radius_factor");
  o = {};
  o.symmetry.distance_factor = 0;
  expect_invalid(o, "symmetry.distance_factor");
  o = {};
  o.silhouette.margin_px = -1;
  expect_invalid(o, "silhouette.margin_px");
}

TEST(TrainObject, InvalidOptionsThrowNamingTheField) {
  TrainingOptions options;
  options.num_tilts = 0;
  GB_EXPECT_ERROR(TrainObject(datasets::MakeLibraryObject("glass"), Kinect(), options),
                  "TrainObject", "num_tilts", "got 0");
  GB_EXPECT_ERROR(TrainObject(datasets::MakeLibraryObject("glass"), datasets::CameraIntrinsics{}),
                  "TrainObject", "camera");
}

// The paper's convention: at identity the up axis is the image's up (-y); R_x(tilt) turns it
// towards the camera (the camera looks down from elevation tilt); R_y turns the object about its up
// axis.
TEST(TemplateRotation, FollowsThePaperConvention) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d c = CanonicalCamFromObj(up);
  EXPECT_TRUE(datasets::IsRotation(c, 1e-12));
  EXPECT_LT((c * up - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((c * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  for (double tilt_deg : {0.0, 30.0, 90.0}) {
    const double tilt = tilt_deg * kDeg;
    const Eigen::Matrix3d r = TemplateRotation(tilt, 1.0, up);
    EXPECT_TRUE(datasets::IsRotation(r, 1e-12));
    const Eigen::Vector3d up_in_cam(0, -std::cos(tilt), -std::sin(tilt));
    EXPECT_LT((r * up - up_in_cam).norm(), 1e-12) << tilt_deg;
  }
  // Any up axis is mapped to the image's up.
  const Eigen::Vector3d tilted_up = Eigen::Vector3d(0.3, -0.2, 0.9).normalized();
  EXPECT_LT((CanonicalCamFromObj(tilted_up) * tilted_up - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
  EXPECT_LT((CanonicalCamFromObj(-up) * -up - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);
}

TEST(TrainingIsSymmetricAboutUp, SurfacesOfRevolutionAreSymmetric) {
  for (const char* name : {"glass", "bottle", "wine_glass", "middle_cup", "bank", "bucket"}) {
    const EdgeModel model = BuildEdgeModel(datasets::MakeLibraryObject(name));
    EXPECT_TRUE(model.symmetric_about_up) << name;
  }
}

TEST(TrainingIsSymmetricAboutUp, CapturedGlassesAreSymmetric) {
  for (int index : {1, 2}) {
    const EdgeModel model = BuildEdgeModel(WgModel(index));
    EXPECT_TRUE(model.symmetric_about_up) << "trainObject_" << index;
  }
}

TEST(TrainingIsSymmetricAboutUp, BoxesAndNonRoundSectionsAreNot) {
  for (const char* name :
       {"cereal_box", "milk_box_1", "milk_box_2", "heart", "square", "flower", "perfume_box"}) {
    const EdgeModel model = BuildEdgeModel(datasets::MakeLibraryObject(name));
    EXPECT_FALSE(model.symmetric_about_up) << name;
  }
}

TEST(TrainingIsSymmetricAboutUp, RatioIsSmallForACylinderAndLargeOffAxis) {
  // Points on a cylinder of radius 4 cm: symmetric about its axis, not about a parallel axis 2 cm
  // off.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 30; ++j) {
      const double a = 2 * M_PI * (i + 0.5 * (j % 2)) / 60;
      points.emplace_back(0.04 * std::cos(a), 0.04 * std::sin(a), 0.1 * j / 29);
    }
  }
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(IsSymmetricAboutUp(points, up, Eigen::Vector3d::Zero()));
  EXPECT_LT(SymmetryRatioAboutUp(points, up, Eigen::Vector3d::Zero()), 1.5);
  EXPECT_FALSE(IsSymmetricAboutUp(points, up, Eigen::Vector3d(0.02, 0, 0)));
}

TEST(TrainingBuildEdgeModel, MeshPutsVerticesFirstThenSamples) {
  const datasets::ObjectModel object = datasets::MakeLibraryObject("glass");
  TrainingOptions options;
  options.silhouette_sample_count = 500;
  const EdgeModel model = BuildEdgeModel(object, options);
  EXPECT_EQ(model.obj_id, object.id);
  EXPECT_EQ(model.name, "glass");
  ASSERT_EQ(model.points_in_obj.size(), object.mesh.vertices.size() + 500);
  EXPECT_EQ(model.faces, object.mesh.faces);
  for (std::size_t i = 0; i < object.mesh.vertices.size(); ++i)
    ASSERT_EQ(model.points_in_obj[i], object.mesh.vertices[i]);
  EXPECT_EQ(model.splat_radius, 0.0);
  EXPECT_NEAR(model.diameter, object.diameter, 1e-12);
  EXPECT_EQ(model.up_axis_in_obj, object.up_axis_in_obj);
  EXPECT_EQ(model.base_point_in_obj, object.base_point_in_obj);
}

// The creases of a box are its 12 edges: every surface-edge point has at least two coordinates on
// the box's bounds, and the points cover every edge at the requested spacing.
TEST(TrainingBuildEdgeModel, BoxCreasesAreItsEdges) {
  const datasets::ObjectModel object = datasets::MakeLibraryObject("cereal_box");
  const EdgeModel model = BuildEdgeModel(object);
  const datasets::Aabb box = datasets::ComputeBounds(object.mesh.vertices);
  ASSERT_FALSE(model.surface_edge_points_in_obj.empty());
  for (const Eigen::Vector3d& p : model.surface_edge_points_in_obj) {
    int on_bounds = 0;
    for (int k = 0; k < 3; ++k) {
      on_bounds += std::abs(p[k] - box.min[k]) < 1e-9 || std::abs(p[k] - box.max[k]) < 1e-9;
    }
    EXPECT_GE(on_bounds, 2) << p.transpose();
  }
  const Eigen::Vector3d size = box.size();
  const double perimeter = 4 * (size.x() + size.y() + size.z());
  EXPECT_NEAR(static_cast<double>(model.surface_edge_points_in_obj.size()), perimeter / 0.002,
              20.0);
}

// The glass's creases: the rim (where outer wall, lip and inner wall meet) and the base edges.
TEST(TrainingBuildEdgeModel, GlassCreasesIncludeTheRimAndTheBase) {
  const datasets::ObjectModel object = datasets::MakeLibraryObject("glass");
  const EdgeModel model = BuildEdgeModel(object);
  ASSERT_FALSE(model.surface_edge_points_in_obj.empty());
  const double top = datasets::ComputeBounds(object.mesh.vertices).max.z();
  int near_top = 0, near_bottom = 0;
  for (const Eigen::Vector3d& p : model.surface_edge_points_in_obj) {
    near_top += p.z() > top - 0.004;
    near_bottom += p.z() < 0.004;
  }
  // A rim circle of ~7 cm diameter at 2 mm spacing has ~110 points.
  EXPECT_GT(near_top, 100);
  EXPECT_GT(near_bottom, 50);
}

TEST(TrainingBuildEdgeModel, PointCloudGetsSplatsAndTheTopRim) {
  for (int index : {1, 2}) {
    SCOPED_TRACE("trainObject_" + std::to_string(index));
    const datasets::ObjectModel object = WgModel(index);
    const EdgeModel model = BuildEdgeModel(object);
    EXPECT_TRUE(model.faces.empty());
    EXPECT_EQ(model.points_in_obj.size(), object.mesh.vertices.size());
    // About 1,080 points over a glass: a few millimetres apart.
    EXPECT_GT(model.splat_radius, 0.001);
    EXPECT_LT(model.splat_radius, 0.01);
    ASSERT_FALSE(model.surface_edge_points_in_obj.empty());
    double height = 0.0;
    for (const Eigen::Vector3d& p : model.points_in_obj)
      height = std::max(height, Height(model, p));
    EXPECT_GT(height, 0.05);
    const std::size_t expected = model.points_in_obj.size() / 10;
    EXPECT_NEAR(static_cast<double>(model.surface_edge_points_in_obj.size()), expected, 2.0);
    // The rim band: within 15 % of the height below the top, and around the axis (a ring, not a
    // cluster on one side).
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : model.surface_edge_points_in_obj) {
      EXPECT_GT(Height(model, p), 0.85 * height);
      mean += p;
    }
    mean /= static_cast<double>(model.surface_edge_points_in_obj.size());
    const Eigen::Vector3d off_axis =
        (mean - model.base_point_in_obj) -
        model.up_axis_in_obj.dot(mean - model.base_point_in_obj) * model.up_axis_in_obj;
    EXPECT_LT(off_axis.norm(), 0.01);
  }
}

TEST(TrainObject, SymmetricGlassGetsTenTemplates) {
  const TrainedObject trained = TrainObject(datasets::MakeLibraryObject("glass"), Kinect());
  EXPECT_TRUE(trained.model.symmetric_about_up);
  ASSERT_EQ(trained.templates.size(), 10u);
  EXPECT_EQ(trained.num_tilts, 10);
  EXPECT_EQ(trained.num_yaws, 1);
  EXPECT_EQ(trained.camera, Kinect());
  for (int i = 0; i < 10; ++i) {
    const SilhouetteTemplate& t = trained.templates[i];
    EXPECT_EQ(t.tilt_index, i);
    EXPECT_EQ(t.yaw_index, 0);
    EXPECT_NEAR(t.tilt, 10.0 * i * kDeg, 1e-12);
    EXPECT_EQ(t.yaw, 0.0);
    EXPECT_EQ(t.distance, 0.8);
  }
}

TEST(TrainObject, NonSymmetricModelGetsAHundredTemplates) {
  for (const char* name : {"heart", "cereal_box"}) {
    const TrainedObject trained = TrainObject(datasets::MakeLibraryObject(name), Kinect());
    EXPECT_FALSE(trained.model.symmetric_about_up) << name;
    ASSERT_EQ(trained.templates.size(), 100u) << name;
    EXPECT_EQ(trained.num_tilts, 10);
    EXPECT_EQ(trained.num_yaws, 10);
    for (int i = 0; i < 100; ++i) {
      EXPECT_EQ(trained.templates[i].tilt_index, i / 10);
      EXPECT_EQ(trained.templates[i].yaw_index, i % 10);
      EXPECT_NEAR(trained.templates[i].yaw, 36.0 * (i % 10) * kDeg, 1e-12);
    }
  }
}

TEST(TrainObject, DeclaredSymmetryCanReplaceTheTest) {
  TrainingOptions options;
  options.use_declared_symmetry = true;
  EXPECT_EQ(TrainObject(datasets::MakeLibraryObject("glass"), Kinect(), options).templates.size(),
            10u);
  EXPECT_EQ(TrainObject(datasets::MakeLibraryObject("square"), Kinect(), options).templates.size(),
            100u);
}

// Template geometry against the pinhole model: the template puts the bounding-box centre on the
// optical axis at z̄, so the silhouette is centred near the principal point; seen from the side
// (tilt 0) the 100 mm glass spans f h / (z̄ - d/2) = 68.8 px vertically (its near rim edge, 37 mm in
// front of the centre, sets the extent); from above (tilt 90) its 73.9 mm rim is a disc
// f d / (z̄ - h/2) = 51.7 px wide. The extents count pixels, both ends included (+1).
TEST(TrainObject, TemplatesMatchThePinholeGeometry) {
  const datasets::ObjectModel object = datasets::MakeLibraryObject("glass");
  const TrainedObject trained = TrainObject(object, Kinect());
  for (const SilhouetteTemplate& t : trained.templates) {
    ASSERT_FALSE(t.contour.empty());
    EXPECT_GT(t.scale, 10.0);
    EXPECT_LT((t.centroid - Eigen::Vector2d(319.5, 239.5)).norm(), 6.0) << t.tilt_index;
    const datasets::Rigid3d cam_from_obj = t.CamFromObj();
    EXPECT_LT((cam_from_obj * t.center_in_obj - Eigen::Vector3d(0, 0, 0.8)).norm(), 1e-12);
  }
  const auto extent = [](const SilhouetteTemplate& t) {
    Eigen::Vector2d lo = t.contour[0], hi = t.contour[0];
    for (const Eigen::Vector2d& p : t.contour) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return Eigen::Vector2d(hi - lo + Eigen::Vector2d::Ones());  // pixel count, both ends included
  };
  const Eigen::Vector2d side = extent(trained.templates.front());
  EXPECT_NEAR(side.y(), 525.0 * 0.1 / (0.8 - 0.0739 / 2) + 1, 1.5);
  const Eigen::Vector2d top = extent(trained.templates.back());
  EXPECT_NEAR(top.x(), 525.0 * 0.0739 / (0.8 - 0.05) + 1, 1.5);
  EXPECT_NEAR(top.y(), top.x(), 2.0);
  // Eq. 1-2 on the contour.
  const SilhouetteTemplate& t = trained.templates[3];
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : t.contour) centroid += p;
  centroid /= static_cast<double>(t.contour.size());
  double scatter = 0.0;
  for (const Eigen::Vector2d& p : t.contour) scatter += (p - centroid).squaredNorm();
  EXPECT_LT((centroid - t.centroid).norm(), 1e-9);
  EXPECT_NEAR(std::sqrt(scatter / t.contour.size()), t.scale, 1e-9);
}

// A captured cloud's splats join into one blob in every template: every point projects inside the
// silhouette (a blob left out would leave its points outside).
TEST(TrainObject, PointCloudTemplatesAreOneBlob) {
  for (int index : {1, 2}) {
    const TrainedObject trained = TrainObject(WgModel(index), Kinect());
    ASSERT_EQ(trained.templates.size(), 10u) << index;
    for (const SilhouetteTemplate& t : trained.templates) {
      const datasets::Rigid3d cam_from_obj = t.CamFromObj();
      const Silhouette s = RenderSilhouette(trained.model, cam_from_obj, Kinect());
      ASSERT_FALSE(s.empty());
      int outside = 0;
      for (const Eigen::Vector3d& p : trained.model.points_in_obj) {
        const Eigen::Vector2d uv = Kinect().Project(cam_from_obj * p);
        const cv::Point q(static_cast<int>(std::lround(uv.x())) - s.roi.x,
                          static_cast<int>(std::lround(uv.y())) - s.roi.y);
        outside += s.mask.at<std::uint8_t>(q) == 0;
      }
      EXPECT_EQ(outside, 0) << "trainObject_" << index << " tilt " << t.tilt_index;
      EXPECT_EQ(t.contour.size(), s.contour.size());
    }
  }
}

TEST(TrainObject, IsDeterministic) {
  for (const datasets::ObjectModel& object : {datasets::MakeLibraryObject("heart"), WgModel(1)}) {
    const TrainedObject a = TrainObject(object, Kinect());
    const TrainedObject b = TrainObject(object, Kinect());
    EXPECT_EQ(a.model.points_in_obj, b.model.points_in_obj);
    EXPECT_EQ(a.model.surface_edge_points_in_obj, b.model.surface_edge_points_in_obj);
    EXPECT_EQ(a.model.splat_radius, b.model.splat_radius);
    EXPECT_EQ(a.model.symmetric_about_up, b.model.symmetric_about_up);
    ASSERT_EQ(a.templates.size(), b.templates.size());
    for (std::size_t i = 0; i < a.templates.size(); ++i) {
      EXPECT_EQ(a.templates[i].contour, b.templates[i].contour);
      EXPECT_EQ(a.templates[i].cam_from_obj_rotation, b.templates[i].cam_from_obj_rotation);
      EXPECT_EQ(a.templates[i].scale, b.templates[i].scale);
    }
  }
}

}  // namespace
}  // namespace glassbench::engine

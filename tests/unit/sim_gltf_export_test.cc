// A scene exported as glTF (sim::SceneToGltf + datasets::WriteGltfScene) reads back through the
// project's own reader (datasets::ReadGltfScene, ReadGltf) as the scene it was: meshes at their
// poses, the camera's intrinsics and pose, the lights, the materials' optical parameters, the
// baked textures and the environment. Tolerances: poses and light parameters travel as JSON
// doubles (1e-9), vertices as glTF floats (1e-6 m), texels as 8-bit sRGB (1 level).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/gltf.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/gltf_export.h"
#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/sampler.h"
#include "glassbench/simulator/texture.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

using datasets::GltfScene;
using datasets::ObjectModel;
using datasets::Rigid3d;

std::vector<ObjectModel> Models() {
  return {datasets::MakeLibraryObject("wine_glass"), datasets::MakeLibraryObject("bottle")};
}

Scene ExampleScene(const std::vector<ObjectModel>& models) {
  SceneDescription d;
  d.objects = {"wine_glass", "bottle"};
  d.seed = 21;
  d.table.texture.kind = TextureKind::kWood;
  d.table.texture.color = Eigen::Vector3d(0.55, 0.38, 0.20);
  d.wall.enabled = true;
  d.wall.distance = 0.4;
  d.wall.texture.kind = TextureKind::kPainting;
  d.sensor = MakeSensorPreset("kinect_v1");
  Scene scene = SceneSampler(models, d).Sample(0);
  // The office preset has one area light and one point light; give the point light a colour so
  // that the channels travel separately.
  EXPECT_EQ(scene.area_lights.size(), 1u);
  EXPECT_EQ(scene.point_lights.size(), 1u);
  scene.point_lights[0].intensity = Eigen::Vector3d(1.2, 1.0, 0.8);
  return scene;
}

// x (in the file's y-up frame) back in the z-up world.
Rigid3d ToWorld(const Rigid3d& x) { return datasets::GltfFromZUp().Inverse() * x; }
Eigen::Vector3d ToWorld(const Eigen::Vector3d& p) { return datasets::GltfFromZUp().Inverse() * p; }

double MaxAbs(const Eigen::Matrix3d& a) { return a.cwiseAbs().maxCoeff(); }

const datasets::GltfSceneMesh& MeshNamed(const GltfScene& scene, const std::string& name) {
  const auto it = std::find_if(scene.meshes.begin(), scene.meshes.end(),
                               [&](const datasets::GltfSceneMesh& m) { return m.name == name; });
  if (it == scene.meshes.end()) throw Error("test", "no mesh named " + name);
  return *it;
}

TEST(SceneToGltf, RoundTripsThroughTheProjectsReader) {
  const std::vector<ObjectModel> models = Models();
  const Scene scene = ExampleScene(models);
  testing::ScratchDir dir("gltf_scene");
  GltfExportOptions options;
  options.texels_per_m = 200.0;  // small textures: the test stays fast
  options.exposure = 1.5;
  datasets::WriteGltfScene(dir / "scene.gltf", SceneToGltf(scene, models, options));
  const GltfScene back = datasets::ReadGltfScene(dir / "scene.gltf");

  // Table, wall, the two objects, the area light.
  ASSERT_EQ(back.meshes.size(), 5u);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectModel& model = models[i];
    ASSERT_EQ(model.id, scene.objects[i].obj_id);
    const datasets::GltfSceneMesh& mesh =
        MeshNamed(back, "object_" + std::to_string(i) + "_" + model.name);
    const Rigid3d world_from_obj = ToWorld(mesh.world_from_obj);
    EXPECT_LT(MaxAbs(world_from_obj.rotation - scene.objects[i].world_from_obj.rotation), 1e-9);
    EXPECT_LT((world_from_obj.translation - scene.objects[i].world_from_obj.translation).norm(),
              1e-9);
    ASSERT_EQ(mesh.model.mesh.vertices.size(), model.mesh.vertices.size());
    ASSERT_EQ(mesh.model.mesh.faces.size(), model.mesh.faces.size());
    double worst = 0.0;
    for (std::size_t v = 0; v < model.mesh.vertices.size(); ++v) {
      worst = std::max(worst, (mesh.model.mesh.vertices[v] - model.mesh.vertices[v]).norm());
    }
    EXPECT_LT(worst, 1e-6) << model.name;
    EXPECT_EQ(mesh.model.mesh.faces, model.mesh.faces);
    // Materials: kind, IOR and Beer absorption (through attenuationDistance / attenuationColor).
    ASSERT_EQ(mesh.model.materials.size(), model.materials.size());
    for (std::size_t m = 0; m < model.materials.size(); ++m) {
      const datasets::Material& a = model.materials[m];
      const datasets::Material& b = mesh.model.materials[m];
      EXPECT_EQ(a.kind, b.kind) << a.name;
      EXPECT_NEAR(a.ior_visible, b.ior_visible, 1e-12) << a.name;
      EXPECT_NEAR(a.ior_ir, b.ior_ir, 1e-12) << a.name;
      EXPECT_LT((a.absorption_per_m - b.absorption_per_m).norm(),
                1e-9 * (1.0 + a.absorption_per_m.norm()))
          << a.name;
      EXPECT_LT((a.albedo - b.albedo).norm(), 1e-12) << a.name;
    }
    EXPECT_EQ(mesh.emission, Eigen::Vector3d::Zero());
  }
  // At least one material of the library's glassware is glass: the transmission extension
  // carried it.
  EXPECT_TRUE(std::any_of(back.meshes.begin(), back.meshes.end(), [](const auto& mesh) {
    return std::any_of(mesh.model.materials.begin(), mesh.model.materials.end(),
                       [](const datasets::Material& m) { return m.IsTransparent(); });
  }));

  // The camera: exact intrinsics, its pose, and a vertical field of view that agrees with fy.
  ASSERT_TRUE(back.camera.has_value());
  EXPECT_EQ(back.camera->intrinsics, scene.sensor.camera);
  const Rigid3d world_from_cam = ToWorld(back.camera->world_from_cam);
  EXPECT_LT(MaxAbs(world_from_cam.rotation - scene.world_from_cam.rotation), 1e-9);
  EXPECT_LT((world_from_cam.translation - scene.world_from_cam.translation).norm(), 1e-9);
  const CameraIntrinsics& k = scene.sensor.camera;
  EXPECT_NEAR(back.camera->yfov, 2.0 * std::atan(0.5 * k.height / k.fy), 1e-12);
  EXPECT_NEAR(back.camera->aspect_ratio, static_cast<double>(k.width) / k.height, 1e-12);

  // Lights: the point light's position and radiant intensity (via candela), the area light's
  // corners and radiance.
  ASSERT_EQ(back.point_lights.size(), 1u);
  EXPECT_LT((ToWorld(back.point_lights[0].position) - scene.point_lights[0].position).norm(), 1e-9);
  EXPECT_LT((back.point_lights[0].intensity - scene.point_lights[0].intensity).norm(), 1e-12);
  const datasets::GltfSceneMesh& area = MeshNamed(back, "area_light_0");
  EXPECT_LT((area.emission - scene.area_lights[0].radiance).norm(), 1e-12);
  const AreaLight& light = scene.area_lights[0];
  ASSERT_EQ(area.model.mesh.vertices.size(), 4u);
  const Eigen::Vector3d corners[4] = {light.corner, light.corner + light.edge_u,
                                      light.corner + light.edge_u + light.edge_v,
                                      light.corner + light.edge_v};
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d p = ToWorld(area.world_from_obj * area.model.mesh.vertices[c]);
    EXPECT_LT((p - corners[c]).norm(), 1e-6) << c;
  }

  // The table: its corners, and its texture baked so that uv (u, v) holds the albedo at
  // x = -hx + u 2 hx, y = hy - v 2 hy (within the 8-bit sRGB rounding).
  const datasets::GltfSceneMesh& table = MeshNamed(back, "table");
  const double hx = 0.5 * scene.table.size.x(), hy = 0.5 * scene.table.size.y();
  ASSERT_EQ(table.model.materials.size(), 1u);
  const cv::Mat& texture = table.model.materials[0].texture;
  ASSERT_EQ(texture.type(), CV_8UC3);
  ASSERT_EQ(texture.cols, static_cast<int>(std::lround(2.0 * hx * options.texels_per_m)));
  ASSERT_EQ(texture.rows, static_cast<int>(std::lround(2.0 * hy * options.texels_per_m)));
  for (const auto& [col, row] : {std::pair{0, 0}, {17, 93}, {texture.cols - 1, texture.rows - 1}}) {
    const Eigen::Vector2d p(-hx + (col + 0.5) / texture.cols * 2.0 * hx,
                            hy - (row + 0.5) / texture.rows * 2.0 * hy);
    const Eigen::Vector3d albedo = TextureAlbedo(scene.table.texture, p);
    const cv::Vec3b bgr = texture.at<cv::Vec3b>(row, col);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(bgr[2 - c], 255.0 * LinearToSrgb(albedo[c]), 0.5 + 1e-9) << col << "," << row;
    }
  }
  for (const Eigen::Vector3d& v : table.model.mesh.vertices) {
    const Eigen::Vector3d p = ToWorld(table.world_from_obj * v);
    EXPECT_NEAR(std::abs(p.x()), hx, 1e-6);
    EXPECT_NEAR(std::abs(p.y()), hy, 1e-6);
    EXPECT_NEAR(p.z(), 0.0, 1e-6);
  }
  EXPECT_FALSE(MeshNamed(back, "wall").model.materials[0].texture.empty());

  EXPECT_LT((back.sky_color - scene.environment.sky_color).norm(), 1e-12);
  EXPECT_LT((back.ambient - scene.environment.ambient).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(back.exposure, 1.5);

  // The flattening reader sees every triangle of the scene.
  const ObjectModel merged = datasets::ReadGltf(dir / "scene.gltf");
  std::size_t faces = 0;
  for (const auto& mesh : back.meshes) faces += mesh.model.mesh.faces.size();
  EXPECT_EQ(merged.mesh.faces.size(), faces);
}

TEST(SceneToGltf, RejectsBadInput) {
  const std::vector<ObjectModel> models = Models();
  const Scene scene = ExampleScene(models);
  GltfExportOptions bad;
  bad.texels_per_m = 0.0;
  EXPECT_THROW(SceneToGltf(scene, models, bad), Error);
  const std::vector<ObjectModel> missing = {models[0]};
  try {
    SceneToGltf(scene, missing);
    ADD_FAILURE() << "no error for a missing model";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("obj_id"), std::string::npos) << e.what();
  }
  testing::ScratchDir dir("gltf_scene_bad");
  GltfExportOptions coarse;
  coarse.texels_per_m = 20.0;
  try {
    datasets::WriteGltfScene(dir / "scene.obj", SceneToGltf(scene, models, coarse));
    ADD_FAILURE() << "no error for a .obj file";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected .gltf or .glb"), std::string::npos) << e.what();
  }
  // A light node naming a light the file does not have.
  testing::WriteText(dir / "light.gltf",
                     R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "scene": 0,
                         "nodes": [{"extensions": {"KHR_lights_punctual": {"light": 3}}}]})");
  try {
    datasets::ReadGltfScene(dir / "light.gltf");
    ADD_FAILURE() << "no error for a light out of range";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("light 3 out of range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace glassbench::sim

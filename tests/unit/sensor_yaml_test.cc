// The scene file's sensor keys of the depth-only mode and the IR camera (sensor.rgb,
// sensor.ir_camera): parsed into SensorRig, written into the resolved description (what the
// suite's render stage and the resume logic hash), errors naming file, line and key.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

std::string Resolved(const SceneDescription& d) {
  const std::vector<datasets::ObjectModel> models = {datasets::MakeLibraryObject("glass")};
  return scenarios::SceneDescriptionToJson(d, SceneSampler(models, d).Sample(0));
}

TEST(SensorYaml, ParsesTheDepthOnlyAndIrCameraKeys) {
  const SceneDescription d = scenarios::ParseSceneYaml(R"(objects: [glass]
sensor:
  preset: kinect_v1
  rgb: false
  ir_camera:
    image: true
    fx: 590
    translation: [-0.026, 0.001, 0.0]
    rotation_deg: [0, 0.5, 0]
    projector_x: 0.07
    dot_count: 20000
    dot_contrast: 0.6
    dot_radius_px: 1.0
    dot_edge_px: 0.25
    dot_jitter: 0.4
    pattern_seed: 7
    ambient: 0.03
    noise: false
    electrons_per_unit: 3000
    full_well_electrons: 9000
    read_noise_electrons: 50
    bits: 12
)",
                                                       "s.yaml");
  EXPECT_FALSE(d.sensor.rgb);
  const IrCameraOptions& ir = d.sensor.ir;
  EXPECT_TRUE(ir.render);
  EXPECT_DOUBLE_EQ(ir.intrinsics.fx, 590.0);
  EXPECT_DOUBLE_EQ(ir.intrinsics.fy, 580.0);  // the preset's
  EXPECT_EQ(ir.intrinsics.width, 640);
  EXPECT_EQ(ir.rgb_from_ir.translation, Eigen::Vector3d(-0.026, 0.001, 0.0));
  EXPECT_NEAR(ir.rgb_from_ir.rotation(0, 2), std::sin(0.5 * std::numbers::pi / 180.0), 1e-12);
  EXPECT_DOUBLE_EQ(ir.projector_x, 0.07);
  EXPECT_EQ(ir.pattern.dot_count, 20000);
  EXPECT_DOUBLE_EQ(ir.pattern.contrast, 0.6);
  EXPECT_DOUBLE_EQ(ir.pattern.dot_radius_px, 1.0);
  EXPECT_DOUBLE_EQ(ir.pattern.dot_edge_px, 0.25);
  EXPECT_DOUBLE_EQ(ir.pattern.jitter, 0.4);
  EXPECT_EQ(ir.pattern.seed, 7u);
  EXPECT_DOUBLE_EQ(ir.ambient, 0.03);
  EXPECT_FALSE(ir.noise);
  EXPECT_DOUBLE_EQ(ir.electrons_per_unit, 3000.0);
  EXPECT_DOUBLE_EQ(ir.full_well_electrons, 9000.0);
  EXPECT_DOUBLE_EQ(ir.read_noise_electrons, 50.0);
  EXPECT_EQ(ir.bits, 12);
  std::string error;
  EXPECT_TRUE(ir.IsValid(&error)) << error;
  // Every key reaches the resolved description (hashed by the suite's render stage and resume).
  const std::string json = Resolved(d);
  for (const char* key :
       {"\"rgb\":false", "\"image\":true", "\"projector_x\":0.07", "\"dot_count\":20000",
        "\"dot_contrast\":0.6", "\"dot_radius_px\":1.0", "\"dot_edge_px\":0.25",
        "\"dot_jitter\":0.4", "\"pattern_seed\":7", "\"ambient\":0.03", "\"noise\":false",
        "\"electrons_per_unit\":3000.0", "\"full_well_electrons\":9000.0",
        "\"read_noise_electrons\":50.0", "\"bits\":12", "\"fx\":590.0", "-0.026"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  // Any change of the IR camera changes the description.
  SceneDescription other = d;
  other.sensor.ir.pattern.seed = 8;
  EXPECT_NE(Resolved(other), json);
}

TEST(SensorYaml, IrCameraFollowsTheSensorUnlessGiven) {
  // Scaled resolution and another baseline: the IR camera and the projector follow.
  const SceneDescription kinect = scenarios::ParseSceneYaml(
      "objects: [glass]\nsensor: {preset: kinect_v1, resolution: [320, 240], baseline: 0.08}\n",
      "s.yaml");
  EXPECT_TRUE(kinect.sensor.rgb);
  EXPECT_FALSE(kinect.sensor.ir.render);
  EXPECT_EQ(kinect.sensor.ir.intrinsics, kinect.sensor.camera);
  EXPECT_DOUBLE_EQ(kinect.sensor.ir.projector_x, 0.08);
  EXPECT_DOUBLE_EQ(kinect.sensor.ir.rgb_from_ir.translation.x(), -0.025);
  const SceneDescription d435 = scenarios::ParseSceneYaml(
      "objects: [glass]\nsensor: {preset: realsense_d435, ir_camera: {resolution: [424, 240]}}\n",
      "s.yaml");
  EXPECT_DOUBLE_EQ(d435.sensor.ir.projector_x, 0.025);  // midway between the imagers
  EXPECT_DOUBLE_EQ(d435.sensor.ir.rgb_from_ir.translation.x(), -0.015);
  EXPECT_EQ(d435.sensor.ir.intrinsics.width, 424);
  EXPECT_DOUBLE_EQ(d435.sensor.ir.intrinsics.fx, 212.5);
  EXPECT_EQ(d435.sensor.camera.width, 848);  // the RGB camera keeps its own
  EXPECT_EQ(d435.sensor.ir.pattern.dot_count, 5000);
  EXPECT_EQ(d435.sensor.ir.bits, 8);
}

// sensor.depth_model: a (model A, the default) or b (model B, depth_model_b.h), written into the
// resolved description (so that a suite's render stage reruns when it changes).
TEST(SensorYaml, DepthModelSelectsModelAOrB) {
  const SceneDescription plain = scenarios::ParseSceneYaml("objects: [glass]\n", "s.yaml");
  EXPECT_EQ(plain.sensor.depth.model, DepthModelKind::kAnalytic);
  EXPECT_NE(Resolved(plain).find("\"depth_model\":\"analytic\""), std::string::npos);
  for (const char* name : {"a", "analytic"}) {
    const SceneDescription d = scenarios::ParseSceneYaml(
        std::string("objects: [glass]\nsensor: {depth_model: ") + name + "}\n", "s.yaml");
    EXPECT_EQ(d.sensor.depth.model, DepthModelKind::kAnalytic) << name;
  }
  for (const char* name : {"b", "matched"}) {
    const SceneDescription d = scenarios::ParseSceneYaml(
        std::string("objects: [glass]\nsensor: {preset: realsense_d435, depth_model: ") + name +
            "}\n",
        "s.yaml");
    EXPECT_EQ(d.sensor.depth.model, DepthModelKind::kMatched) << name;
    EXPECT_EQ(d.sensor.depth.kind, DepthSensorKind::kActiveStereo) << name;
    EXPECT_NE(Resolved(d).find("\"depth_model\":\"matched\""), std::string::npos) << name;
  }
  // Under model B the `_real` presets keep their registration and RGB chain but not their
  // depth stages (calibrated on model A); an explicit depth_realism map still sets them.
  const SceneDescription real_b = scenarios::ParseSceneYaml(
      "objects: [glass]\nsensor: {preset: kinect_v1_real, depth_model: b}\n", "s.yaml");
  EXPECT_TRUE(MakeSensorPreset("kinect_v1_real").depth_realism.Enabled());
  EXPECT_FALSE(real_b.sensor.depth_realism.Enabled());
  EXPECT_TRUE(real_b.sensor.registration.enabled);
  EXPECT_EQ(real_b.sensor.rgb_realism.blur_sigma_px,
            MakeSensorPreset("kinect_v1_real").rgb_realism.blur_sigma_px);
  const SceneDescription real_a = scenarios::ParseSceneYaml(
      "objects: [glass]\nsensor: {preset: kinect_v1_real, depth_model: a}\n", "s.yaml");
  EXPECT_TRUE(real_a.sensor.depth_realism.Enabled());
  const SceneDescription explicit_b = scenarios::ParseSceneYaml(
      "objects: [glass]\nsensor: {preset: kinect_v1_real, depth_model: b, depth_realism: "
      "{speckle_density: 0.001}}\n",
      "s.yaml");
  EXPECT_EQ(explicit_b.sensor.depth_realism.speckle_density, 0.001);
  EXPECT_EQ(explicit_b.sensor.depth_realism.edge_hole_px, 0.0);
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\nsensor:\n  depth_model: c\n", "s.yaml"),
      "s.yaml:3", "sensor.depth_model", "unknown depth model", "\"c\"", "a or analytic");
}

TEST(SensorYaml, BadSensorKeysNameFileLineAndKey) {
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml("objects: [glass]\nsensor:\n  rgb: maybe\n", "s.yaml"),
                  "s.yaml:3", "sensor.rgb", "true or false");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(
                      "objects: [glass]\nsensor:\n  ir_camera:\n    dot_contrast: 2\n", "s.yaml"),
                  "s.yaml:4", "sensor.ir_camera.dot_contrast", "[0, 1]", "2");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\nsensor:\n  ir_camera:\n    dots: 5\n", "s.yaml"),
      "s.yaml:4", "sensor.ir_camera.dots", "unknown key");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml(
          "objects: [glass]\nsensor:\n  ir_camera:\n    translation: [0, 0]\n", "s.yaml"),
      "s.yaml:4", "sensor.ir_camera.translation", "3 numbers");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(
                      "objects: [glass]\nsensor:\n  ir_camera:\n    bits: 24\n", "s.yaml"),
                  "s.yaml:4", "sensor.ir_camera.bits", "[8, 16]");
  GB_EXPECT_ERROR(scenarios::ParseSceneYaml(
                      "objects: [glass]\nsensor:\n  ir_camera:\n    projector_x: 0\n", "s.yaml"),
                  "s.yaml:4", "sensor.ir_camera.projector_x", "must not be 0");
  GB_EXPECT_ERROR(
      scenarios::ParseSceneYaml("objects: [glass]\nsensor:\n  ir_camera: yes\n", "s.yaml"),
      "s.yaml:3", "sensor.ir_camera");
}

}  // namespace
}  // namespace glassbench::sim

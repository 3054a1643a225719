// `glassbench scene export-gltf`: a scene file's frame as a glTF scene the project's reader reads
// back with the scene's camera, and clear errors for a frame outside the scene and a bad path.

#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/gltf.h"
#include "test_support.h"

namespace glassbench {
namespace {

using testing::RunGlassbench;

TEST(SceneExportGltf, WritesAFileTheReaderReadsBack) {
  testing::ScratchDir dir("scene-export");
  testing::WriteText(dir / "scene.yaml",
                     "objects: [wine_glass]\nframes: 2\ntable: {texture: wood}\n"
                     "lighting: {preset: office}\nsensor: {preset: kinect_v1, resolution: [160, "
                     "120]}\n");
  const auto result = RunGlassbench("scene export-gltf " + (dir / "scene.yaml").string() + " " +
                                    (dir / "out.gltf").string() + " --frame 1 --texels-per-m 50");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("frame 1"), std::string::npos) << result.output;
  const datasets::GltfScene scene = datasets::ReadGltfScene(dir / "out.gltf");
  ASSERT_TRUE(scene.camera.has_value());
  EXPECT_EQ(scene.camera->intrinsics.width, 160);
  EXPECT_EQ(scene.camera->intrinsics.height, 120);
  EXPECT_EQ(scene.meshes.size(), 3u);  // table, the wine glass, the ceiling light
  EXPECT_EQ(scene.point_lights.size(), 1u);
}

TEST(SceneExportGltf, RejectsAFrameOutsideTheSceneAndABadExtension) {
  testing::ScratchDir dir("scene-export-bad");
  testing::WriteText(dir / "scene.yaml",
                     "objects: [glass]\nframes: 2\nsensor: {preset: kinect_v1, resolution: [80, "
                     "60]}\n");
  const std::string scene = (dir / "scene.yaml").string();
  const auto frame =
      RunGlassbench("scene export-gltf " + scene + " " + (dir / "a.gltf").string() + " --frame 2");
  EXPECT_EQ(frame.exit_code, 2) << frame.output;
  EXPECT_NE(frame.output.find("--frame: must lie in [0, 2)"), std::string::npos) << frame.output;
  const auto extension = RunGlassbench("scene export-gltf " + scene + " " +
                                       (dir / "a.obj").string() + " --texels-per-m 20");
  EXPECT_EQ(extension.exit_code, 2) << extension.output;
  EXPECT_NE(extension.output.find("expected .gltf or .glb"), std::string::npos) << extension.output;
}

}  // namespace
}  // namespace glassbench

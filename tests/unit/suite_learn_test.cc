// The suite file's `learn:` entries (docs/suites.md, "Learning stages"): parsed with their scenes,
// referenced by "{learn:NAME}" path options, and every malformed entry a clear error naming its
// line.
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/scenarios/suite.h"

namespace glassbench::scenarios {
namespace {

const char* kSuite = R"(suite: learn-test
sensor: {preset: kinect_v1, rgb: false}
learn:
  - name: table
    method: METHOD
    scenes:
      - name: wall
        objects: [wooden_cube]
        seed: 7
        frames: 3
        table: {size: [2.0, 2.0]}
        background: {wall: true, distance: 0.6}
        placement: {region: [[-0.1, 0.3], [0.1, 0.5]], yaw: 0, per_frame: true}
        camera: {path: fixed, eye: [0, -0.5, 0.3], target: [0, 0.83, 0.1]}
scenes:
  - name: cell
    objects: [wooden_cube]
    frames: 1
variants:
  - name: unmeasurable_area
    options: {table: "REF"}
)";

std::string With(std::string text, const std::string& method, const std::string& ref) {
  text.replace(text.find("METHOD"), 6, method);
  text.replace(text.find("REF"), 3, ref);
  return text;
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseSuiteYaml(text, "suite.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SuiteLearn, ParsesLearnEntriesAndTheirReferences) {
  const Suite s = ParseSuiteYaml(With(kSuite, "unmeasurable_area", "{learn:table}"), "suite.yaml");
  ASSERT_EQ(s.learn.size(), 1u);
  EXPECT_EQ(s.learn[0].name, "table");
  EXPECT_EQ(s.learn[0].method, "unmeasurable_area");
  ASSERT_EQ(s.learn[0].scenes.size(), 1u);
  EXPECT_EQ(s.learn[0].scenes[0].scene_id, 1);
  EXPECT_EQ(s.learn[0].scenes[0].description.frames, 3);
  EXPECT_EQ(s.learn[0].scenes[0].description.seed, 7u);
  EXPECT_EQ(s.scenes.size(), 1u);  // the learn scenes are not test scenes
  EXPECT_NE(SuiteToJson(s).find("\"learn\""), std::string::npos);
}

TEST(SuiteLearn, MalformedEntriesAreErrorsNamingTheLine) {
  const std::string no_learner = ErrorOf(With(kSuite, "depth_icp", "{learn:table}"));
  EXPECT_NE(no_learner.find("suite.yaml:5:"), std::string::npos) << no_learner;
  EXPECT_NE(no_learner.find("has no learning stage"), std::string::npos) << no_learner;
  const std::string unknown = ErrorOf(With(kSuite, "no_such_method", "{learn:table}"));
  EXPECT_NE(unknown.find("suite.yaml:5:"), std::string::npos) << unknown;
  const std::string dangling = ErrorOf(With(kSuite, "unmeasurable_area", "{learn:other}"));
  EXPECT_NE(dangling.find("names no entry of the suite's learn"), std::string::npos) << dangling;
  std::string bad_scene = With(kSuite, "unmeasurable_area", "{learn:table}");
  bad_scene.replace(bad_scene.find("frames: 3"), 9, "frames: -3");
  const std::string scene_error = ErrorOf(bad_scene);
  EXPECT_NE(scene_error.find("learn[0].scenes[0].frames"), std::string::npos) << scene_error;
}

}  // namespace
}  // namespace glassbench::scenarios

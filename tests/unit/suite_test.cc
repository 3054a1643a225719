// Suite files: the shipped suites parse, entries expand as documented (for_each_object, sweep,
// seeds, factors, variant options), and every kind of malformed suite is its own error naming the
// file, the line and the key.
#include "glassbench/scenarios/suite.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/commands.h"
#include "glassbench/scenarios/suite_runner.h"
#include "test_support.h"

namespace glassbench::scenarios {
namespace {

// A valid suite; the bad-suite tests change one line of it.
const char* kSuite = R"(suite: test
seed: 100
sensor: {preset: kinect_v1}
scenes:
  - name: single
    for_each_object: [glass, bank]
    frames: 2
    camera: {distance: [0.9, 1.0]}
    sweep: {key: table.texture, factor: background, values: [uniform, painting]}
  - name: pair
    objects: [glass, bottle]
    frames: 3
variants:
  - lysenkov2012
  - name: lysenkov2012
    label: lysenkov2012-strict
    options: {max_cost_px: 4, use_grabcut: false}
reports:
  references: [papers/000/fig8]
expectations:
  - variant: lysenkov2012
    metric: success_rate
    per: object
    at_least: 0.9
)";

Suite Parse(const std::string& text) { return ParseSuiteYaml(text, "suite.yaml"); }

// kSuite with the first occurrence of `from` replaced by `to`.
std::string With(const std::string& from, const std::string& to) {
  std::string s = kSuite;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(Suite, EntriesExpandByObjectAndSweepWithSharedSeeds) {
  const Suite suite = Parse(kSuite);
  EXPECT_EQ(suite.name, "test");
  EXPECT_EQ(suite.samples_per_pixel, 4);  // render: the defaults
  EXPECT_EQ(suite.area_light_rays, 1);
  EXPECT_FALSE(suite.adaptive);
  EXPECT_EQ(suite.adaptive_threshold, 6.0);
  ASSERT_EQ(suite.scenes.size(), 5u);  // 2 objects x 2 backgrounds + 1
  const std::vector<std::string> names = {"single/glass/uniform", "single/glass/painting",
                                          "single/bank/uniform", "single/bank/painting", "pair"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(suite.scenes[i].name, names[i]);
    EXPECT_EQ(suite.scenes[i].scene_id, static_cast<int>(i) + 1);
  }
  // A sweep changes its factor only: the same seed (viewpoints), another texture.
  EXPECT_EQ(suite.scenes[0].description.seed, 100u);
  EXPECT_EQ(suite.scenes[1].description.seed, 100u);
  EXPECT_EQ(suite.scenes[2].description.seed, 101u);
  EXPECT_EQ(suite.scenes[4].description.seed, 102u);
  EXPECT_EQ(suite.scenes[0].description.table.texture.kind, sim::TextureKind::kUniform);
  EXPECT_EQ(suite.scenes[1].description.table.texture.kind, sim::TextureKind::kPainting);
  EXPECT_EQ(suite.scenes[1].description.camera.distance,
            suite.scenes[0].description.camera.distance);
  EXPECT_EQ(suite.scenes[0].description.camera.distance, Eigen::Vector2d(0.9, 1.0));
  EXPECT_EQ(suite.scenes[3].factors.at("object"), "bank");
  EXPECT_EQ(suite.scenes[3].factors.at("background"), "painting");
  EXPECT_EQ(suite.scenes[4].description.objects,
            (std::vector<sim::ObjectEntry>{"glass", "bottle"}));
  EXPECT_EQ(suite.TotalFrames(), 4 * 2 + 3);
  EXPECT_EQ(suite.ObjectNames(), (std::vector<std::string>{"bank", "bottle", "glass"}));
  // The suite's sensor reaches every scene.
  for (const SuiteScene& s : suite.scenes) EXPECT_EQ(s.description.sensor.name, "kinect_v1");
}

TEST(Suite, VariantsCarryLabelsAndOptions) {
  const Suite suite = Parse(kSuite);
  ASSERT_EQ(suite.variants.size(), 2u);
  EXPECT_EQ(suite.variants[0].label, "lysenkov2012");
  EXPECT_EQ(suite.variants[1].label, "lysenkov2012-strict");
  EXPECT_EQ(suite.variants[1].options.GetDouble("max_cost_px"), 4.0);
  EXPECT_FALSE(suite.variants[1].options.GetBool("use_grabcut"));
  EXPECT_TRUE(suite.variants[0].options.GetBool("use_grabcut"));
  ASSERT_EQ(suite.expectations.size(), 1u);
  EXPECT_TRUE(suite.expectations[0].per_object);
  EXPECT_EQ(*suite.expectations[0].at_least, 0.9);
  EXPECT_EQ(suite.expectations[0].where, "suite.yaml:21");
  // The resolved JSON is a function of the file: the same text twice gives the same JSON, and an
  // option value is in it.
  EXPECT_EQ(SuiteToJson(suite), SuiteToJson(Parse(kSuite)));
  EXPECT_NE(SuiteToJson(suite).find("\"max_cost_px\": 4.0"), std::string::npos);
  EXPECT_NE(SuiteToJson(suite), SuiteToJson(Parse(With("max_cost_px: 4", "max_cost_px: 5"))));
}

TEST(Suite, TheShippedSuitesAreValid) {
  for (const char* name : {"smoke", "default", "d435_pose", "depth_failures",
                           "lysenkov2012/pose_accuracy", "lysenkov2012/clutter",
                           "lysenkov2012/ablations", "unmeasurable/smoke", "unmeasurable/fig12"}) {
    const std::filesystem::path file =
        testing::SourceDir() / "scenarios/suites" / (std::string(name) + ".yaml");
    SCOPED_TRACE(file.string());
    const Suite suite = LoadSuiteFile(file);
    EXPECT_EQ(suite.name, name);
    EXPECT_TRUE(IsSuiteFile(file));
    EXPECT_FALSE(suite.expectations.empty());
  }
  EXPECT_FALSE(IsSuiteFile(testing::SourceDir() / "scenarios/scenes/kinect_glasses.yaml"));
  // depth_failures: six entries of the same five objects and viewpoints, one failure rule off in
  // each but the first, the oracle sensor in the last.
  const Suite failures =
      LoadSuiteFile(testing::SourceDir() / "scenarios/suites/depth_failures.yaml");
  ASSERT_EQ(failures.scenes.size(), 30u);
  for (std::size_t i = 0; i < 30; ++i) {
    const SuiteScene& s = failures.scenes[i];
    EXPECT_EQ(s.description.seed, failures.scenes[i % 5].description.seed);
    EXPECT_EQ(s.description.camera.distance, failures.scenes[0].description.camera.distance);
  }
  EXPECT_TRUE(failures.scenes[0].description.sensor.depth.noise);
  EXPECT_FALSE(failures.scenes[5].description.sensor.depth.noise);
  EXPECT_EQ(failures.scenes[10].description.sensor.depth.scatter_coverage, 0.0);
  EXPECT_EQ(failures.scenes[15].description.sensor.depth.glint_cos, 1.0);
  EXPECT_EQ(failures.scenes[20].description.sensor.depth.max_layer_gap_px, 1000.0);
  EXPECT_FALSE(failures.scenes[20].description.sensor.depth.ideal_depth);
  EXPECT_TRUE(failures.scenes[25].description.sensor.depth.ideal_depth);
  // papers/000 VI-A: five objects, 100 frames each (70-120 in the paper), seeds 2012-2016.
  const Suite pose =
      LoadSuiteFile(testing::SourceDir() / "scenarios/suites/lysenkov2012/pose_accuracy.yaml");
  ASSERT_EQ(pose.scenes.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(pose.scenes[i].description.frames, 100);
    EXPECT_EQ(pose.scenes[i].description.seed, 2012u + i);
  }
  // The paper's method beside glassbench's, both under the paper's Fig. 8 protocol (a model's fit
  // only where that model alone would be recognised).
  ASSERT_EQ(pose.variants.size(), 2u);
  EXPECT_EQ(pose.variants[0].name, "lysenkov2012");
  EXPECT_EQ(pose.variants[1].name, "lysenkov2012/glassbench");
  for (const SuiteVariant& v : pose.variants) {
    EXPECT_TRUE(v.options.GetBool("report_every_model")) << v.name;
    EXPECT_TRUE(v.options.GetBool("every_model_alone")) << v.name;
  }
  // The default suite: the paper's method, glassbench's, the paper's no-plane ablation.
  const Suite default_suite = LoadSuiteFile(testing::SourceDir() / "scenarios/suites/default.yaml");
  std::vector<std::string> names;
  for (const SuiteVariant& v : default_suite.variants) names.push_back(v.name);
  EXPECT_EQ(names, (std::vector<std::string>{"lysenkov2012", "lysenkov2012/glassbench",
                                             "lysenkov2012/no-plane"}));
  EXPECT_TRUE(default_suite.variants[0].options.GetBool("every_model_alone"));
  // additions.yaml: the paper's method, glassbench's and glassbench without each addition.
  const Suite additions =
      LoadSuiteFile(testing::SourceDir() / "scenarios/suites/lysenkov2012/additions.yaml");
  ASSERT_EQ(additions.variants.size(), 11u);
  for (std::size_t i = 2; i < additions.variants.size(); ++i) {
    EXPECT_EQ(additions.variants[i].name.rfind("lysenkov2012/glassbench/", 0), 0u);
    EXPECT_TRUE(additions.variants[i].options.GetBool("every_model_alone"));
  }
}

// lysenkov2012/depth_model_b.yaml compares with default.yaml frame by frame: the same scenes with
// the same seeds and the same variants, only the depth model differs (docs/suites.md).
TEST(Suite, DepthModelBSuiteIsTheDefaultSuiteUnderModelB) {
  const Suite a = LoadSuiteFile(testing::SourceDir() / "scenarios/suites/default.yaml");
  const Suite b =
      LoadSuiteFile(testing::SourceDir() / "scenarios/suites/lysenkov2012/depth_model_b.yaml");
  ASSERT_EQ(a.scenes.size(), b.scenes.size());
  for (std::size_t i = 0; i < a.scenes.size(); ++i) {
    EXPECT_EQ(a.scenes[i].name, b.scenes[i].name);
    EXPECT_EQ(a.scenes[i].description.seed, b.scenes[i].description.seed) << a.scenes[i].name;
    EXPECT_EQ(a.scenes[i].description.frames, b.scenes[i].description.frames);
    EXPECT_EQ(a.scenes[i].description.sensor.depth.model, sim::DepthModelKind::kAnalytic);
    EXPECT_EQ(b.scenes[i].description.sensor.depth.model, sim::DepthModelKind::kMatched);
    EXPECT_EQ(a.scenes[i].description.sensor.camera, b.scenes[i].description.sensor.camera);
  }
  ASSERT_EQ(a.variants.size(), b.variants.size());
  for (std::size_t i = 0; i < a.variants.size(); ++i)
    EXPECT_EQ(a.variants[i].name, b.variants[i].name);
}

// A scene's `sensor` keys and sweeps of sensor keys change the depth model's options over the
// suite's sensor; the camera stays the suite's.
TEST(Suite, ScenesMayChangeTheSensorsDepthOptions) {
  const Suite suite = Parse(With("    frames: 3", R"(    frames: 3
    sensor: {noise: false}
    sweep: {key: sensor.scatter_coverage, factor: spots, values: [0, 0.5]})"));
  ASSERT_EQ(suite.scenes.size(), 6u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_TRUE(suite.scenes[i].description.sensor.depth.noise);
    EXPECT_EQ(suite.scenes[i].description.sensor.depth.scatter_coverage, 0.5);
  }
  for (std::size_t i = 4; i < 6; ++i) {
    const sim::SensorRig& rig = suite.scenes[i].description.sensor;
    EXPECT_EQ(rig.name, "kinect_v1");
    EXPECT_FALSE(rig.depth.noise);  // the entry's key over the suite's sensor
    EXPECT_EQ(rig.camera, suite.scenes[0].description.sensor.camera);
  }
  EXPECT_EQ(suite.scenes[4].name, "pair/0");
  EXPECT_EQ(suite.scenes[4].description.sensor.depth.scatter_coverage, 0.0);
  EXPECT_EQ(suite.scenes[5].description.sensor.depth.scatter_coverage, 0.5);
  EXPECT_EQ(suite.scenes[4].factors.at("spots"), "0");
  EXPECT_EQ(suite.scenes[4].description.seed, suite.scenes[5].description.seed);
  GB_EXPECT_ERROR(Parse(With("    frames: 3", R"(    frames: 3
    sweep: {key: sensor.resolution, values: [[320, 240]]})")),
                  "scenes", "another camera");
  GB_EXPECT_ERROR(Parse(With("    frames: 3", "    frames: 3\n    sensor: {z_max: 8}")),
                  "suite.yaml:10: scenes", "another depth scale", "6.5 m");
}

TEST(Suite, EachMalformedSuiteNamesFileLineAndKey) {
  // A byte that is not UTF-8 (found by fuzz_suite_yaml: the stage hash's JSON threw an internal
  // error on it) is refused where it is read, with its line.
  GB_EXPECT_ERROR(Parse(With("name: pair", "name: pair\xfe")), "suite.yaml:10:", "invalid UTF-8",
                  "0xFE");
  GB_EXPECT_ERROR(Parse(With("seed: 100", "seed: 100 # caf\xc3")),
                  "suite.yaml:2:", "invalid UTF-8");
  GB_EXPECT_ERROR(Parse(With("seed: 100", "seed: 100\ncolour: red")), "suite.yaml:3: colour",
                  "unknown key");
  GB_EXPECT_ERROR(Parse(With("frames: 2", "frames: two")), "suite.yaml:7: scenes[0].frames",
                  "an integer");
  GB_EXPECT_ERROR(Parse(With("frames: 3", "frames: 0")), "suite.yaml:12: scenes[1].frames",
                  "[1, 1000000]");
  GB_EXPECT_ERROR(Parse(With("frames: 3", "frame: 3")), "suite.yaml:12: scenes[1].frame",
                  "unknown key");
  GB_EXPECT_ERROR(Parse(With("distance: [0.9, 1.0]", "distance: [1.0, 0.9]")),
                  "suite.yaml:8: scenes[0].camera.distance", "min must not exceed max");
  GB_EXPECT_ERROR(Parse(With("distance: [0.9, 1.0]", "distanse: [0.9, 1.0]")),
                  "suite.yaml:8: scenes[0].camera.distanse", "unknown key");
  GB_EXPECT_ERROR(Parse(With("[glass, bank]", "[glass, banc]")),
                  "suite.yaml:6: scenes[0].for_each_object[1]", "unknown object \"banc\"");
  GB_EXPECT_ERROR(Parse(With("values: [uniform, painting]", "values: [uniform, marble]")),
                  "suite.yaml:9: scenes[0].table.texture", "marble");
  GB_EXPECT_ERROR(Parse(With("key: table.texture", "key: texture")), "suite.yaml:9",
                  "scenes[0].sweep.key", "SECTION.KEY");
  GB_EXPECT_ERROR(Parse(With("    objects: [glass, bottle]\n", "")), "scenes[1].objects",
                  "missing");
  GB_EXPECT_ERROR(Parse(With("    objects: [glass, bottle]",
                             "    objects: [glass]\n    for_each_object: [glass]")),
                  "scenes[1].for_each_object", "not both");
  GB_EXPECT_ERROR(
      Parse(With("    frames: 3", "    frames: 3\n    sensor: {preset: realsense_d435}")),
      "suite.yaml:10: scenes", "another camera", "one camera");
  GB_EXPECT_ERROR(Parse(With("    frames: 3", "    frames: 3\n    sensor: {noize: false}")),
                  "suite.yaml:13: scenes[1].sensor.noize", "unknown key");
  GB_EXPECT_ERROR(Parse(With("    frames: 3", "    frames: 3\n    sensor: 3")),
                  "suite.yaml:13: scenes[1].sensor", "a map of sensor keys");
  GB_EXPECT_ERROR(Parse(With("    frames: 3", "    frames: 3\n    sensor: {scatter_coverage: 2}")),
                  "suite.yaml:13: scenes[1].sensor.scatter_coverage", "[0, 1]");
  GB_EXPECT_ERROR(Parse(With("name: pair", "name: single")), "suite.yaml:10: scenes[1].name",
                  "used twice");
  GB_EXPECT_ERROR(Parse(With("  - lysenkov2012\n", "  - lysenkov2013\n")),
                  "suite.yaml:14: variants[0]", "unknown variant \"lysenkov2013\"",
                  "lysenkov2012/no-plane");
  GB_EXPECT_ERROR(Parse(With("label: lysenkov2012-strict", "label: lysenkov2012")), "suite.yaml:15",
                  "used twice");
  GB_EXPECT_ERROR(Parse(With("label: lysenkov2012-strict", "label: strict_one")),
                  "suite.yaml:16: variants[1].label", "letters, digits");
  GB_EXPECT_ERROR(Parse(With("max_cost_px: 4", "max_cost: 4")),
                  "suite.yaml:17: variants[1].options.max_cost", "unknown option of lysenkov2012",
                  "max_cost_px");
  GB_EXPECT_ERROR(Parse(With("max_cost_px: 4", "max_cost_px: -4")),
                  "suite.yaml:17: variants[1].options.max_cost_px", "[1e-09, 1000]");
  GB_EXPECT_ERROR(Parse(With("use_grabcut: false", "use_grabcut: maybe")),
                  "variants[1].options.use_grabcut", "expected true or false");
  GB_EXPECT_ERROR(Parse(With("papers/000/fig8", "papers/000/fig99")),
                  "suite.yaml:19: reports.references[0]", "fig99");
  GB_EXPECT_ERROR(Parse(With("  - variant: lysenkov2012\n", "  - variant: lysenkov2012-loose\n")),
                  "suite.yaml:21: expectations[0].variant", "no variant labelled",
                  "lysenkov2012-strict");
  GB_EXPECT_ERROR(Parse(With("metric: success_rate", "metric: sucess_rate")),
                  "suite.yaml:22: expectations[0].metric", "sucess_rate", "success_rate");
  GB_EXPECT_ERROR(Parse(With("per: object", "per: scene")), "suite.yaml:23: expectations[0].per",
                  "\"all\" or \"object\"");
  GB_EXPECT_ERROR(Parse(With("    at_least: 0.9\n", "")), "expectations[0]", "at_least or at_most");
  GB_EXPECT_ERROR(Parse(With("seed: 100", "seed: 100\nrender: {area_light_rays: -1}")),
                  "suite.yaml:3: render.area_light_rays", "[0, 1024]");
  GB_EXPECT_ERROR(Parse(With("seed: 100", "seed: 100\nrender: {adaptive_threshold: 300}")),
                  "suite.yaml:3: render.adaptive_threshold", "255");
  GB_EXPECT_ERROR(Parse(With("seed: 100", "seed: 100\nrender: {adaptive: maybe}")),
                  "suite.yaml:3: render.adaptive");
  GB_EXPECT_ERROR(Parse(With("suite: test", "name: test")), "suite.yaml: suite", "missing");
  GB_EXPECT_ERROR(Parse(With("scenes:", "scenes: 3\nx:")), "suite.yaml:4: scenes",
                  "non-empty list");
  GB_EXPECT_ERROR(Parse(With("frames: 2", "frames: [2")), "suite.yaml", "YAML syntax error");
  GB_EXPECT_ERROR(LoadSuiteFile("/nonexistent/suite.yaml"), "/nonexistent/suite.yaml", "no such");
}

// The BOP scores' bounds are fractions like the rates'.
// `where:` selects scenes by the factors the suite's scenes have (for_each_object's `object`, the
// sweep's `background`); a name or value no scene has is an error at its own line and key.
TEST(Suite, ExpectationsSelectScenesByTheirFactors) {
  const std::string where = "    per: object\n    where: {object: glass, background: painting}\n";
  const Suite suite = Parse(With("    per: object\n", where));
  ASSERT_EQ(suite.expectations.size(), 1u);
  const std::map<std::string, std::string> expected = {{"background", "painting"},
                                                       {"object", "glass"}};
  EXPECT_EQ(suite.expectations[0].factors, expected);
  EXPECT_EQ(reports::Describe(suite.expectations[0]),
            "lysenkov2012 success_rate >= 0.9 per object where background=painting, object=glass");
  EXPECT_TRUE(Parse(kSuite).expectations[0].factors.empty());
  // papers/003's two gates: one cell of one object each.
  const Suite fig12 =
      LoadSuiteFile(testing::SourceDir() / "scenarios/suites/unmeasurable/fig12.yaml");
  ASSERT_EQ(fig12.expectations.size(), 2u);
  for (const char* object : {"wooden_cube", "plastic_bottle"}) {
    const std::map<std::string, std::string> cell = {
        {"grid_col", "1"}, {"grid_row", "0"}, {"object", object}};
    EXPECT_TRUE(std::any_of(fig12.expectations.begin(), fig12.expectations.end(),
                            [&](const reports::Expectation& e) {
                              return e.factors == cell && *e.at_least == 0.9 &&
                                     e.metric == reports::SuiteMetric::kClassificationRate;
                            }))
        << object;
  }
  // A number reads as the factor's text (grid_row: 0 is grid_row "0").
  const std::string number = "    factors: {grid_row: \"0\"}\n    frames: 3\n";
  const Suite rows = Parse(With("    frames: 3\n", number) + "    where: {grid_row: 0}\n");
  EXPECT_EQ(rows.expectations[0].factors.at("grid_row"), "0");

  GB_EXPECT_ERROR(Parse(With("    per: object\n", "    per: object\n    where: {grid_row: 0}\n")),
                  "suite.yaml:24: expectations[0].where.grid_row",
                  "no scene of this suite has the factor \"grid_row\"", "background, object");
  GB_EXPECT_ERROR(Parse(With("    per: object\n", "    per: object\n    where: {object: cup}\n")),
                  "suite.yaml:24: expectations[0].where.object", "no scene has object \"cup\"",
                  "bank, glass");
  GB_EXPECT_ERROR(Parse(With("    per: object\n", "    per: object\n    where: [object]\n")),
                  "suite.yaml:24: expectations[0].where", "expected a map of scene factors");
  GB_EXPECT_ERROR(Parse(With("    per: object\n", "    per: object\n    where: {}\n")),
                  "suite.yaml:24: expectations[0].where", "at least one factor");
  GB_EXPECT_ERROR(
      Parse(With("    frames: 3\n", number) + "    where: {grid_row: 0, object: glass}\n"),
      "expectations[0].where", "no scene has all of these factors together");
  GB_EXPECT_ERROR(
      Parse(With("    per: object\n", "    per: object\n    where: {object: {a: 1}}\n")),
      "suite.yaml:24: expectations[0].where.object", "expected a value");
}

TEST(Suite, BopMetricBoundsLieInTheUnitInterval) {
  const std::string expectation = "metric: success_rate\n    per: object\n    at_least: 0.9";
  const Suite suite =
      Parse(With(expectation, "metric: bop24_map\n    per: object\n    at_least: 0.25"));
  ASSERT_EQ(suite.expectations.size(), 1u);
  EXPECT_EQ(suite.expectations[0].metric, reports::SuiteMetric::kBop24Map);
  EXPECT_TRUE(suite.expectations[0].per_object);
  EXPECT_EQ(*suite.expectations[0].at_least, 0.25);
  GB_EXPECT_ERROR(Parse(With(expectation, "metric: bop19_ar\n    at_least: 1.5")),
                  "suite.yaml:23: expectations[0].at_least", "[0, 1]");
  GB_EXPECT_ERROR(Parse(With(expectation, "metric: bop19_ar_mspd\n    at_most: -0.1")),
                  "expectations[0].at_most", "[0, 1]");
  GB_EXPECT_ERROR(Parse(With(expectation, "metric: bop24_mapp\n    at_least: 0.5")),
                  "expectations[0].metric", "bop24_mapp", "bop24_map_mssd");
}

// What the CLI audit of session 6 found accepted: repeated keys (yaml-cpp reads the first),
// misspelled required keys, sweep keys without a line, expectations that can never hold.
TEST(Suite, RepeatedMisspelledAndImpossibleEntriesAreErrors) {
  GB_EXPECT_ERROR(Parse(With("seed: 100", "seed: 100\nseed: 7")), "suite.yaml:3: seed",
                  "given twice", "first on line 2");
  GB_EXPECT_ERROR(Parse(With("    frames: 3", "    frames: 3\n    frames: 4")),
                  "suite.yaml:13: scenes[1].frames", "given twice", "line 12");
  GB_EXPECT_ERROR(Parse(With("variants:", "variants: [lysenkov2012]\nvariants:")),
                  "suite.yaml:14: variants", "given twice", "line 13");
  GB_EXPECT_ERROR(Parse(With("suite: test", "suitee: test")), "suite.yaml: suite", "missing",
                  "'suitee' on line 1");
  GB_EXPECT_ERROR(Parse(With("key: table.texture", "key: table.texure")), "suite.yaml:9",
                  "scenes[0].table.texure", "unknown key");
  GB_EXPECT_ERROR(Parse(With("at_least: 0.9", "at_least: 2.0")),
                  "suite.yaml:24: expectations[0].at_least", "[0, 1]");
  GB_EXPECT_ERROR(Parse(With("at_least: 0.9", "at_least: 0.9\n    at_most: 0.1")),
                  "suite.yaml:25: expectations[0].at_most", "below at_least", "never hold");
  GB_EXPECT_ERROR(Parse(With("metric: success_rate", "metric: mean_image_time_s")),
                  "suite.yaml:23: expectations[0].per", "\"all\" only");
  GB_EXPECT_ERROR(Parse(With("metric: success_rate\n    per: object\n    at_least: 0.9",
                             "metric: mean_abs_translation_error_m\n    at_most: -0.01")),
                  "expectations[0].at_most", "[0, ");
  GB_EXPECT_ERROR(Parse(""), "suite.yaml", "empty");
  // Sensor values the parser let through and the renderer refused (after files were written).
  GB_EXPECT_ERROR(Parse(With("    frames: 3", "    frames: 3\n    sensor: {max_incidence_deg: 0}")),
                  "suite.yaml:13: scenes[1].sensor.max_incidence_deg", "[0.01, 90]");
  GB_EXPECT_ERROR(Parse(With("    frames: 3", "    frames: 3\n    sensor: {z_max: 100}")),
                  "suite.yaml:13: scenes[1].sensor.z_max", "[0, 65]");
  GB_EXPECT_ERROR(Parse(With("sensor: {preset: kinect_v1}",
                             "sensor: {preset: kinect_v1, resolution: [161.7, 121]}")),
                  "suite.yaml:3: scenes[0].sensor.resolution", "whole numbers");
  GB_EXPECT_ERROR(Parse(With("seed: 100", "seed: 100\nmodels:\n  - name: all\n    file: a.ply")),
                  "suite.yaml:4: models[0].name", "pooled rows");
}

TEST(Suite, ModelsFromFilesAreObjectsOfTheScenesAndRunEndToEnd) {
  testing::ScratchDir dir("suite-models");
  // A user model: the library glass written as a BOP PLY (millimetres).
  datasets::WriteModels(dir.path(), {datasets::MakeLibraryObject("glass")});
  const std::string suite_text = R"(suite: files
models:
  - name: my-glass
    file: models/obj_000004.ply
    scale: 0.001
    material: glass
    symmetry: continuous_z
sensor: {preset: kinect_v1, resolution: [160, 120]}
render: {samples_per_pixel: 1, area_light_rays: 0, adaptive: true, adaptive_threshold: 2.5}
scenes:
  - name: mine
    objects: [my-glass, bank]
    frames: 1
variants: [lysenkov2012]
reports: {formats: [md], sections: [pose_accuracy, timing], overlays: 0}
)";
  testing::WriteText(dir / "suite.yaml", suite_text);
  const Suite suite = LoadSuiteFile(dir / "suite.yaml");
  EXPECT_EQ(suite.samples_per_pixel, 1);
  EXPECT_EQ(suite.area_light_rays, 0);
  EXPECT_TRUE(suite.adaptive);
  EXPECT_EQ(suite.adaptive_threshold, 2.5);
  ASSERT_EQ(suite.user_models.size(), 1u);
  const datasets::ObjectModel& mine = suite.user_models[0];
  EXPECT_EQ(mine.id, kFirstFileModelId);
  EXPECT_EQ(mine.material_class, datasets::MaterialClass::kTransparent);
  EXPECT_NEAR(mine.diameter, datasets::MakeLibraryObject("glass").diameter, 1e-3);
  EXPECT_EQ(suite.ObjectNames(), (std::vector<std::string>{"bank", "my-glass"}));

  SuiteRunOptions options;
  options.out = dir / "run";
  options.progress = false;
  std::ostringstream out, progress;
  EXPECT_EQ(RunSuite(suite, options, out, progress), 0) << out.str();
  EXPECT_TRUE(std::filesystem::exists(dir / "run/dataset/models/obj_001000.ply"));
  const std::string gt = datasets::ReadFileToString(dir / "run/dataset/test/000001/scene_gt.json");
  EXPECT_NE(gt.find("1000"), std::string::npos) << gt;
  // Only the sections asked for.
  const std::string report = datasets::ReadFileToString(dir / "run/report/report.md");
  EXPECT_NE(report.find("## Pose accuracy"), std::string::npos);
  EXPECT_NE(report.find("## Timing"), std::string::npos);
  EXPECT_EQ(report.find("## BOP scores"), std::string::npos);
  EXPECT_EQ(report.find("## Overview"), std::string::npos);

  // Bad entries name the key.
  const auto bad = [&](const std::string& from, const std::string& to) {
    std::string text = suite_text;
    text.replace(text.find(from), from.size(), to);
    testing::WriteText(dir / "bad.yaml", text);
    return dir / "bad.yaml";
  };
  GB_EXPECT_ERROR(LoadSuiteFile(bad("models/obj_000004.ply", "models/none.ply")),
                  "bad.yaml:4: models[0].file", "no such file");
  GB_EXPECT_ERROR(LoadSuiteFile(bad("name: my-glass", "name: glass")), "bad.yaml:3: models[0].name",
                  "already a model's name");
  GB_EXPECT_ERROR(LoadSuiteFile(bad("material: glass", "material: crystal")),
                  "bad.yaml:6: models[0].material", "glass or opaque");
  GB_EXPECT_ERROR(LoadSuiteFile(bad("sections: [pose_accuracy,", "sections: [pose,")),
                  "bad.yaml:15: reports.sections[0]", "unknown section \"pose\"", "pose_accuracy");
  GB_EXPECT_ERROR(LoadSuiteFile(bad("[my-glass, bank]", "[my-glas, bank]")), "scenes[0].objects[0]",
                  "my-glass");
}

TEST(Suite, ShardsParseAndBadOnesAreErrors) {
  EXPECT_EQ(ParseShard("0/1").count, 1);
  EXPECT_EQ(ParseShard("3/8").index, 3);
  EXPECT_EQ(ParseShard("3/8").count, 8);
  for (const char* bad : {"8/8", "-1/4", "1", "a/b", "1/0", "1/4x", ""})
    GB_EXPECT_ERROR(ParseShard(bad), "--shard");
}

TEST(SuiteYaml, VariantsWhoseInputsTheScenesLackAreErrorsBeforeAnyRender) {
  // lysenkov2012 reads RGB: a depth-only scene is an error naming the variant's line and the scene.
  GB_EXPECT_ERROR(Parse(With("    frames: 3\n", "    frames: 3\n    sensor: {rgb: false}\n")),
                  "suite.yaml:15", "lysenkov2012 reads RGB", "scene pair", "sensor.rgb: false");
  // linemod learns from training views: without a train split it is an error, with one it parses.
  GB_EXPECT_ERROR(Parse(With("  - lysenkov2012\n", "  - linemod\n  - lysenkov2012\n")),
                  "suite.yaml:14", "linemod learns from training views", "train:");
  std::string trained = With("  - lysenkov2012\n", "  - linemod\n  - lysenkov2012\n");
  trained.replace(trained.find("seed: 100\n"), 10, "seed: 100\ntrain: {azimuths: 2}\n");
  EXPECT_EQ(Parse(trained).train_scenes.size(), 3u);  // glass, bank, bottle
}

}  // namespace
}  // namespace glassbench::scenarios

namespace glassbench::scenarios {
namespace {

// estimate.captured_models: the run captures the suite's models into dataset/captured/ (the
// scan, not the exact mesh), the estimators train on them, and a change of the capture options
// estimates again without rendering again.
TEST(Suite, CapturedModelsAreScannedOnceAndTrainTheEstimators) {
  testing::ScratchDir dir("suite-captured");
  std::string suite_text = R"(suite: captured
sensor: {preset: kinect_v1, resolution: [160, 120]}
render: {samples_per_pixel: 1, area_light_rays: 0}
estimate:
  captured_models: {voxel_size_mm: 4, views: 6, scale_error: 0.03, base: stand}
scenes:
  - name: one
    objects: [glass]
    frames: 1
variants: [lysenkov2012]
reports: {formats: [md], sections: [pose_accuracy], overlays: 0}
)";
  testing::WriteText(dir / "suite.yaml", suite_text);
  const Suite suite = LoadSuiteFile(dir / "suite.yaml");
  ASSERT_TRUE(suite.capture.has_value());
  EXPECT_EQ(suite.capture->voxel_size, 0.004);
  EXPECT_EQ(suite.capture->views, 6);
  EXPECT_EQ(suite.capture->base, sim::CaptureBase::kStand);
  EXPECT_NE(SuiteToJson(suite).find("captured_models"), std::string::npos);

  SuiteRunOptions options;
  options.out = dir / "run";
  options.progress = false;
  std::ostringstream out, progress;
  EXPECT_EQ(RunSuite(suite, options, out, progress), 0) << out.str();
  EXPECT_NE(out.str().find("captured 1 models"), std::string::npos) << out.str();
  // The scan: its own mesh and diameter (3 % larger, the table's square under it), the exact
  // model kept for the evaluation in models/.
  const datasets::ObjectModel exact = datasets::LoadBopModels(dir / "run/dataset").front();
  const datasets::ObjectModel scan = datasets::LoadBopModels(dir / "run/dataset/captured").front();
  EXPECT_EQ(scan.id, exact.id);
  EXPECT_NE(scan.mesh.vertices.size(), exact.mesh.vertices.size());
  EXPECT_GT(scan.diameter, 1.03 * exact.diameter);
  EXPECT_EQ(exact.diameter, datasets::MakeLibraryObject("glass").diameter);

  // Another scale error: the models are captured and estimated again, the frames are not rendered.
  suite_text.replace(suite_text.find("0.03"), 4, "0.00");
  testing::WriteText(dir / "suite.yaml", suite_text);
  std::ostringstream again;
  EXPECT_EQ(RunSuite(LoadSuiteFile(dir / "suite.yaml"), options, again, progress), 0);
  EXPECT_NE(again.str().find("captured 1 models"), std::string::npos) << again.str();
  EXPECT_NE(again.str().find("estimated 1 images"), std::string::npos) << again.str();
  EXPECT_EQ(again.str().find("rendered"), std::string::npos) << again.str();

  // `glassbench estimate --models-root`: a folder without the dataset's model is an error naming
  // it.
  EstimateCommandOptions estimate;
  estimate.dataset = dir / "run/dataset";
  estimate.out = dir / "estimate.csv";
  estimate.progress = false;
  estimate.models_root = dir / "nowhere";
  GB_EXPECT_ERROR(EstimateCommand(estimate, out, progress), "nowhere/models/models_info.json",
                  "missing");
  datasets::WriteModels(dir / "other", {datasets::MakeLibraryObject("bank")});
  estimate.models_root = dir / "other";
  GB_EXPECT_ERROR(EstimateCommand(estimate, out, progress), "has no object 4");
  estimate.models_root = dir / "run/dataset/captured";
  EXPECT_EQ(EstimateCommand(estimate, out, progress), 0);

  suite_text.replace(suite_text.find("base: stand"), 11, "base: under");
  testing::WriteText(dir / "bad.yaml", suite_text);
  GB_EXPECT_ERROR(LoadSuiteFile(dir / "bad.yaml"), "bad.yaml:5: estimate.captured_models.base",
                  "unknown base \"under\"");
  suite_text.replace(suite_text.find("views: 6"), 8, "views: 2");
  testing::WriteText(dir / "bad.yaml", suite_text);
  GB_EXPECT_ERROR(LoadSuiteFile(dir / "bad.yaml"), "bad.yaml:5: estimate.captured_models.views");
}

// estimate.captured_models.points: the scan resampled into a point cloud (papers/000's models),
// part of the suite's resolved description (so a change captures and estimates again).
TEST(Suite, CapturedModelsPointsKey) {
  testing::ScratchDir dir("suite-captured-points");
  const std::string text = R"(suite: captured
estimate:
  captured_models: {points: 1080, base: closed}
scenes:
  - name: one
    objects: [glass]
    frames: 1
variants: [lysenkov2012]
)";
  testing::WriteText(dir / "suite.yaml", text);
  const Suite suite = LoadSuiteFile(dir / "suite.yaml");
  ASSERT_TRUE(suite.capture.has_value());
  EXPECT_EQ(suite.capture->points, 1080);
  EXPECT_NE(SuiteToJson(suite).find("\"points\": 1080"), std::string::npos);
  std::string bad = text;
  bad.replace(bad.find("1080"), 4, "-3");
  testing::WriteText(dir / "bad.yaml", bad);
  GB_EXPECT_ERROR(LoadSuiteFile(dir / "bad.yaml"), "bad.yaml:3", "estimate.captured_models.points");
}

}  // namespace
}  // namespace glassbench::scenarios

#pragma once
// Suite files (YAML, docs/suites.md): the scenes to render, the variants to run on them, the report
// to write and the expectations that decide pass or fail, parsed into a Suite whose scenes are
// already expanded (one SuiteScene per BOP scene folder: `for_each_object` and `sweep` multiply an
// entry). Every key is checked: unknown keys, wrong types and out-of-range values throw
// glassbench::Error naming the file, the line and the key path ("suite.yaml:12:
// scenes[0].camera.distance: ...").

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "glassbench/datasets/object_model.h"
#include "glassbench/engine/registry.h"
#include "glassbench/reports/gates.h"
#include "glassbench/reports/references.h"
#include "glassbench/reports/report_writers.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/captured_model.h"
#include "glassbench/simulator/sampler.h"

namespace glassbench::scenarios {

// One BOP scene of a suite: a scene description and the factors it stands for.
struct SuiteScene {
  int scene_id = 1;   // BOP scene folder, 1, 2, ... in file order
  std::string name;   // entry name, plus "/VALUE" per expansion, e.g. "single_object/glass"
  std::string where;  // "suite.yaml:14" (the entry), for messages
  sim::SceneDescription description;  // seed resolved (the entry's, else derived from the suite's)
  // Scenario factors written to scene_meta.json and grouped by in the reports: "object" for
  // for_each_object, the sweep's factor name, and the entry's `factors`.
  std::map<std::string, std::string> factors;
};

struct SuiteVariant {
  // A variant of `glassbench list variants`, or an external method's name (`command` set).
  std::string label;  // method name in results and tables: letters, digits, '-', '.'; unique
  std::string name;
  engine::MethodOptions options;  // the variant's defaults with the entry's `options:` applied
  // An external method (`command: [prog, ARGS...]`, placeholders of external_method.h): run once
  // per dataset, it writes the BOP results; `options` is then empty.
  std::vector<std::string> command;
  double timeout_s = 3600.0;  // `timeout_s`: the program is killed after this long
  bool external() const { return !command.empty(); }
  std::string where;
};

// A learning stage (`learn:`): scenes of a known set-up rendered into a dataset of their own
// (OUT/learn/NAME/dataset) whose observations the method's learner (engine::MethodEntry::learner)
// turns into a file, OUT/learn/NAME/table.csv, that variant path options name as "{learn:NAME}".
// Content-hashed like the other stages; the estimates that name it depend on it.
struct SuiteLearn {
  std::string name;
  std::string method;  // a registered method with a learner
  std::string where;
  std::vector<SuiteScene> scenes;  // scene ids 1, 2, ... of the learn dataset
};

struct SuiteReport {
  std::string title;  // default: the suite's name
  std::vector<reports::ReportFormat> formats = reports::AllReportFormats();
  std::vector<std::string> references;                    // ids as written, e.g. papers/000/fig8
  std::vector<reports::ReferenceTable> reference_tables;  // the tables of `references`, loaded
  int overlays = 4;
  std::vector<std::string> sections;  // reports::StandardReportSections keys; empty = all
};

struct Suite {
  std::filesystem::path file;
  std::string name;  // `suite:`
  std::string description;
  std::uint64_t seed = 0;
  int samples_per_pixel = 4;  // render.samples_per_pixel
  int area_light_rays = 1;    // render.area_light_rays (RgbOptions::primary_area_light_samples)
  bool adaptive = false;      // render.adaptive (RgbOptions::adaptive)
  double adaptive_threshold = 6.0;  // render.adaptive_threshold, 8-bit levels in [0, 255]
  std::vector<std::string> models;  // estimate.models: names the estimators look for; empty = all
                                    // objects of the suite's scenes
  bool every_model = false;  // estimate.every_model: sets each variant's report_every_model option
  // estimate.captured_models (sim::CaptureOptions, seed = the suite's): the estimators train on
  // models the simulator captures (simulator/captured_model.h: the object painted, scanned by the
  // sensor of the first scene that holds it, fused in a TSDF), RUN/dataset/captured/, and never see
  // the exact meshes; the evaluation still scores against the exact ones. nullopt: the exact
  // meshes.
  std::optional<sim::CaptureOptions> capture;
  // Models from files (`models:`), usable by name in the scenes beside the library's; obj_ids
  // kFirstFileModelId, +1, ... in file order. `user_model_files` is parallel to `user_models`.
  std::vector<datasets::ObjectModel> user_models;
  std::vector<std::filesystem::path> user_model_files;
  std::vector<SuiteScene> scenes;
  // `train:` (sim::TrainingViewGrid): a train split beside test, one scene per object of the suite
  // (scene_id = obj_id), under the table, wall, lighting and sensor of the first scene that holds
  // the object (its arrangement too, with `clutter: true`).
  std::optional<sim::TrainingViewGrid> train;
  std::vector<SuiteScene> train_scenes;
  std::vector<SuiteLearn> learn;
  std::vector<SuiteVariant> variants;
  SuiteReport report;
  std::vector<reports::Expectation> expectations;

  int TotalFrames() const;
  // The distinct library objects of all scenes, in obj_id order.
  std::vector<std::string> ObjectNames() const;
};

// The most scenes a suite may expand to (for_each_object x sweep values, every entry of `scenes`):
// an Error naming the entry's line beyond it, raised before the scenes are made (docs/datasets.md
// Limits). BOP's six-digit scene folders allow 999,999; expanding one scene takes ~35 KB.
inline constexpr std::size_t kMaxSuiteScenes = 100'000;

// Parses a suite file; `text` is its content and `file_name` what messages call it.
Suite ParseSuiteYaml(const std::string& text, const std::filesystem::path& file_name);
Suite LoadSuiteFile(const std::filesystem::path& path);
// True when the YAML file's top level has the key `suite` (a suite, not a scene file).
bool IsSuiteFile(const std::filesystem::path& path);

// The resolved suite as JSON (every scene's resolved description, the variants with every option
// value, the report and the expectations): stored beside the run and part of the stage hashes.
std::string SuiteToJson(const Suite& suite);

}  // namespace glassbench::scenarios

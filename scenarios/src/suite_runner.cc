#include "glassbench/scenarios/suite_runner.h"
#include "glassbench/datasets/dataset_writer.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <system_error>
#include <thread>

#include <nlohmann/json.hpp>

#include "external_method.h"
#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/bop_gt_format.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/detections.h"
#include "glassbench/datasets/error.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/gates.h"
#include "glassbench/scenarios/commands.h"
#include "glassbench/scenarios/progress.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/captured_model.h"
#include "hashing.h"

namespace glassbench::scenarios {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

using internal::Hasher;
using internal::Stage;
using internal::StageCodeHash;

// ---- stamps -------------------------------------------------------------------------------------

// A stage's stamp: the hash of its inputs and whether it finished. The stages of frames (render
// and estimate, per scene) also list the frames they cover: the hash leaves the number of frames
// out (frames are independent), so that a scene given more frames keeps what it has and adds
// the rest.
struct Stamp {
  std::string hash;
  bool complete = false;
  std::vector<int> frames;
};

fs::path StampPath(const fs::path& out, const std::string& key) {
  return out / ".stages" / (key + ".json");
}

std::optional<Stamp> ReadStamp(const fs::path& out, const std::string& key) {
  const fs::path path = StampPath(out, key);
  if (!fs::exists(path)) return std::nullopt;
  try {
    const Json j = Json::parse(datasets::ReadFileToString(path));
    return Stamp{j.at("hash").get<std::string>(), j.at("complete").get<bool>(),
                 j.value("frames", std::vector<int>{})};
  } catch (const Json::exception&) {
    return std::nullopt;  // a stamp that cannot be read counts as none: the stage runs again
  }
}

void WriteStamp(const fs::path& out, const std::string& key, const Stamp& stamp) {
  Json j = {{"stage", key}, {"hash", stamp.hash}, {"complete", stamp.complete}};
  if (!stamp.frames.empty()) j["frames"] = stamp.frames;
  datasets::WriteFileAtomically(StampPath(out, key), j.dump(2) + "\n");
}

// `frames`: the frames a stage of frames is to cover (sorted), or empty for the other stages.
bool IsCurrent(const fs::path& out, const std::string& key, const std::string& hash,
               const std::vector<int>& frames = {}) {
  const std::optional<Stamp> s = ReadStamp(out, key);
  return s && s->complete && s->hash == hash && s->frames == frames;
}

// How a stage starts: skipped (its stamp is complete with this hash and these frames), resumed
// (the same hash, interrupted, or some of the frames still to do), or fresh (no stamp, another
// hash, or frames done that are no longer wanted: the caller removes the old outputs). A resumed
// or fresh stage marks its stamp incomplete with the new frames before it starts.
enum class StageStart { kSkip, kResume, kFresh };
StageStart BeginStage(const fs::path& out, const std::string& key, const std::string& hash,
                      const std::vector<int>& frames = {}) {
  const std::optional<Stamp> s = ReadStamp(out, key);
  if (!s || s->hash != hash) return StageStart::kFresh;
  if (s->frames == frames) return s->complete ? StageStart::kSkip : StageStart::kResume;
  // More frames than before: the ones done stay (both lists are sorted).
  return std::includes(frames.begin(), frames.end(), s->frames.begin(), s->frames.end())
             ? StageStart::kResume
             : StageStart::kFresh;
}

// ---- the plan of a run --------------------------------------------------------------------------

const std::string kDatasetName = "glassbench";
const std::string kSplit = "test";

std::string StageName(SuiteStage s) {
  switch (s) {
    case SuiteStage::kRender:
      return "render";
    case SuiteStage::kEstimate:
      return "estimate";
    case SuiteStage::kEvaluate:
      return "evaluate";
    case SuiteStage::kReport:
      return "report";
  }
  return "?";
}

struct ScenePlan {
  const SuiteScene* scene = nullptr;
  std::string split = kSplit;  // "train" for the suite's training views
  std::vector<int> frames;     // this run's frames (a shard's part, or all)
  std::string render_key, render_hash;
};

// A learn entry (Suite::learn): its dataset, the file its method's learner writes, its hash.
struct LearnPlan {
  const SuiteLearn* learn = nullptr;
  fs::path dataset, table;
  std::string key, hash;
};

struct VariantPlan {
  const SuiteVariant* variant = nullptr;
  std::vector<std::string> estimate_keys, estimate_hashes;  // per scene
};

struct Plan {
  const Suite* suite = nullptr;
  // When the plan was made, at the start of run or merge: JUnit's time attribute.
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
  fs::path out, dataset, results_dir, evaluation, report;
  std::string suite_json;
  std::string dataset_hash, models_hash;
  // estimate.captured_models: the captured models' folder hash (empty without), what the
  // estimators train on then.
  std::string captured_hash;
  std::vector<ScenePlan> scenes;
  // The train split (Suite::train_scenes): every shard renders all of it, estimates depend on it.
  std::vector<ScenePlan> train_scenes;
  std::string train_hash;  // empty without a train split
  std::vector<LearnPlan> learn;
  std::vector<VariantPlan> variants;
  std::string evaluate_hash, report_hash;
};

// The variant's options with every "{learn:NAME}" path replaced by the learned file (absolute),
// "{occupancy}" by the run's occupancy/LABEL folder and "{cache}" by its cache folder (absolute).
engine::MethodOptions ResolveLearnPaths(const Plan& plan, const SuiteVariant& variant) {
  const engine::MethodOptions& options = variant.options;
  engine::MethodOptions resolved = options;
  for (const engine::OptionSpec& o : options.specs()) {
    if (o.type != engine::OptionType::kPath) continue;
    const std::string& value = options.GetString(o.name);
    for (const LearnPlan& lp : plan.learn) {
      if (value == "{learn:" + lp.learn->name + "}")
        resolved.Set(o.name, fs::absolute(lp.table).string());
    }
    // A method's own output folder in the run (papers/003's occupancy grids).
    if (value == "{occupancy}")
      resolved.Set(o.name, fs::absolute(plan.out / "occupancy" / variant.label).string());
    // papers/001's reconstructed profiles (PLY), where its report reads them.
    if (value == "{profiles}")
      resolved.Set(o.name, fs::absolute(plan.out / "profiles" / variant.label).string());
    // The run's cache folder, shared by its variants (papers/004's training database): inside
    // the run folder, never the working folder.
    if (value == "{cache}") resolved.Set(o.name, fs::absolute(plan.out / "cache").string());
  }
  return resolved;
}

// The hashes of the learn stages a variant's options name.
std::string LearnHashesOf(const Plan& plan, const engine::MethodOptions& options) {
  std::string hashes;
  const std::string text = options.CanonicalText();
  for (const LearnPlan& lp : plan.learn) {
    if (text.find("{learn:" + lp.learn->name + "}") != std::string::npos) hashes += lp.hash;
  }
  return hashes;
}

fs::path ResultsFile(const Plan& plan, const SuiteVariant& v) {
  return plan.results_dir / (v.label + "_" + kDatasetName + "-" + kSplit + ".csv");
}

fs::path JournalPath(const fs::path& out, const SuiteVariant& v, int scene_id) {
  return out / "estimates" / v.label / (datasets::FormatId(scene_id) + ".jsonl");
}

std::string ShardText(const std::optional<Shard>& shard) {
  return shard ? std::to_string(shard->index) + "/" + std::to_string(shard->count) : "all";
}

// ResolvedSceneJson of frame 0 of a suite scene (its objects placed: the frame count aside,
// what the scene renders); a placement that fails names the scene's entry.
std::string SuiteSceneJson(const Suite& suite, const SuiteScene& scene) {
  sim::SceneDescription one_frame = scene.description;
  one_frame.frames = 1;
  try {
    return ResolvedSceneJson(one_frame, &suite.user_models);
  } catch (const Error& e) {
    throw Error(scene.where + ": scene \"" + scene.name + "\"", e.what());
  }
}

bool ReadsSequences(const SuiteVariant& v) {
  return !v.external() && engine::Registry::Default().Variant(v.name).needs.sequence;
}

// Where an external method runs and what it writes.
fs::path ExternalDir(const fs::path& out, const SuiteVariant& v) {
  return out / "external" / v.label;
}
fs::path ExternalResults(const fs::path& out, const SuiteVariant& v) {
  return ExternalDir(out, v) / (v.label + "_" + kDatasetName + "-" + kSplit + ".csv");
}
std::vector<std::string> ExternalArgv(const Suite& suite, const fs::path& out,
                                      const SuiteVariant& v, int threads) {
  return SubstitutePlaceholders(v.command,
                                {{"dataset", fs::absolute(out / "dataset").string()},
                                 {"split", kSplit},
                                 {"out", fs::absolute(ExternalResults(out, v)).string()},
                                 {"threads", std::to_string(threads)},
                                 {"suite_dir", fs::absolute(suite.file).parent_path().string()}});
}

// RUN/dataset/captured/: the models a capture made (a BOP models folder of its own).
constexpr const char* kCapturedFolder = "captured";

// The first scene of the suite whose objects include `name` (every object is in one).
const SuiteScene& SceneHolding(const Suite& suite, const std::string& name) {
  for (const SuiteScene& s : suite.scenes) {
    const std::vector<std::string> names = s.description.ModelNames();
    if (std::find(names.begin(), names.end(), name) != names.end()) return s;
  }
  GB_CHECK(false);
  return suite.scenes.front();
}

Plan MakePlan(const Suite& suite, const fs::path& out, const std::optional<Shard>& shard) {
  Plan plan;
  plan.suite = &suite;
  plan.out = out;
  plan.dataset = out / "dataset";
  plan.results_dir = out / "results";
  plan.evaluation = out / "evaluation";
  plan.report = out / "report";
  plan.suite_json = SuiteToJson(suite);
  const std::string& render_code = StageCodeHash(Stage::kRender);
  // The dataset's camera.json: a change of it invalidates every scene.
  const datasets::BopCamera camera = DatasetCameraOf(suite.scenes.front().description);
  {
    const datasets::CameraIntrinsics& k = camera.intrinsics;
    std::ostringstream text;
    text.precision(17);
    text << k.fx << " " << k.fy << " " << k.cx << " " << k.cy << " " << k.width << " " << k.height
         << " " << camera.depth_scale;
    plan.dataset_hash = Hasher().Add(render_code).Add("dataset").Add(text.str()).Hex();
  }
  // The models folder holds every object of the suite; it changes with them without touching
  // the scenes (each scene renders its own objects), but what is estimated and evaluated does.
  // Models from files count with their content (an edited file renders again).
  std::string file_models;
  for (std::size_t i = 0; i < suite.user_models.size(); ++i) {
    file_models += suite.user_models[i].name + "=" +
                   Hasher().Add(datasets::ReadFileToString(suite.user_model_files[i])).Hex() + ";";
  }
  Hasher models;
  models.Add(render_code).Add("models").Add(file_models);
  for (const std::string& name : suite.ObjectNames()) models.Add(name);
  plan.models_hash = models.Hex();
  if (suite.capture) {
    // The captured models follow the exact ones, the capture options and the scanning sensors.
    Hasher captured;
    captured.Add(render_code).Add("captured").Add(plan.models_hash);
    captured.Add(Json::parse(plan.suite_json)["estimate"].dump());
    for (const std::string& name : suite.ObjectNames()) {
      const SuiteScene& holder = SceneHolding(suite, name);
      captured.Add(name).Add(SuiteSceneJson(suite, holder));
    }
    plan.captured_hash = captured.Hex();
  }
  // Shards take frames in turn; when a variant reads whole sequences, they take whole scenes.
  const bool by_scene = std::any_of(suite.variants.begin(), suite.variants.end(),
                                    [](const SuiteVariant& v) { return ReadsSequences(v); });
  int global = 0;
  for (std::size_t si = 0; si < suite.scenes.size(); ++si) {
    const SuiteScene& s = suite.scenes[si];
    ScenePlan sp;
    sp.scene = &s;
    for (int f = 0; f < s.description.frames; ++f, ++global) {
      const int unit = by_scene ? static_cast<int>(si) : global;
      if (!shard || unit % shard->count == shard->index) sp.frames.push_back(f);
    }
    sp.render_key = "render-" + datasets::FormatId(s.scene_id);
    Hasher h;
    h.Add(render_code).Add("render").Add(plan.dataset_hash).Add(file_models);
    // Without the number of frames (the stamp lists them): frame f is the same whatever it is.
    h.Add(SuiteSceneJson(suite, s));
    for (const auto& [k, v] : s.factors) h.Add(k).Add(v);
    h.Add(std::to_string(suite.samples_per_pixel)).Add(std::to_string(suite.area_light_rays));
    h.Add(suite.adaptive ? "adaptive" : "every-sample").Add(Json(suite.adaptive_threshold).dump());
    h.Add(ShardText(shard));
    sp.render_hash = h.Hex();
    plan.scenes.push_back(std::move(sp));
  }
  if (!suite.train_scenes.empty()) {
    Hasher train;
    for (const SuiteScene& s : suite.train_scenes) {
      ScenePlan sp;
      sp.scene = &s;
      sp.split = "train";
      for (int f = 0; f < s.description.frames; ++f) sp.frames.push_back(f);
      sp.render_key = "render-train-" + datasets::FormatId(s.scene_id);
      Hasher h;
      h.Add(render_code).Add("render").Add(plan.dataset_hash).Add(file_models);
      h.Add(SuiteSceneJson(suite, s));
      h.Add(std::to_string(suite.samples_per_pixel)).Add(std::to_string(suite.area_light_rays));
      sp.render_hash = h.Hex();
      train.Add(sp.render_hash);
      plan.train_scenes.push_back(std::move(sp));
    }
    plan.train_hash = train.Hex();
  }
  for (const SuiteLearn& l : suite.learn) {
    LearnPlan lp;
    lp.learn = &l;
    lp.dataset = out / "learn" / l.name / "dataset";
    lp.table = out / "learn" / l.name / "table.csv";
    lp.key = "learn-" + l.name;
    Hasher h;
    h.Add(StageCodeHash(Stage::kLearn)).Add("learn").Add(l.method);
    h.Add(engine::Registry::Default().DefaultOptions(l.method).CanonicalText());
    for (const SuiteScene& s : l.scenes) {
      h.Add(SuiteSceneJson(suite, s)).Add(std::to_string(s.description.frames));
    }
    lp.hash = h.Hex();
    plan.learn.push_back(std::move(lp));
  }
  Hasher evaluate;
  evaluate.Add(StageCodeHash(Stage::kEvaluate)).Add("evaluate").Add(plan.models_hash);
  for (const ScenePlan& sp : plan.scenes) {
    evaluate.Add(sp.render_hash);
    for (int f : sp.frames) evaluate.Add(std::to_string(f));
  }
  for (const SuiteVariant& v : suite.variants) {
    VariantPlan vp;
    vp.variant = &v;
    std::string options = v.options.CanonicalText();
    if (v.external()) {
      // Run once over the whole dataset: every scene's stage depends on all of it, and on the
      // command and the bytes of the files it names.
      Hasher all;
      for (const ScenePlan& sp : plan.scenes) {
        all.Add(sp.render_hash);
        for (int f : sp.frames) all.Add(std::to_string(f));
      }
      options = "external:" + ExternalCommandIdentity(v.command, ExternalArgv(suite, out, v, 1)) +
                ":" + std::to_string(v.timeout_s) + ":" + all.Hex();
    }
    for (const ScenePlan& sp : plan.scenes) {
      vp.estimate_keys.push_back("estimate-" + v.label + "-" +
                                 datasets::FormatId(sp.scene->scene_id));
      Hasher h;
      h.Add(StageCodeHash(Stage::kEstimate))
          .Add("estimate")
          .Add(sp.render_hash)
          .Add(v.name)
          .Add(v.label)
          .Add(options);
      if (!plan.train_hash.empty()) h.Add(plan.train_hash);  // what a method may learn from
      h.Add(LearnHashesOf(plan, v.options));                 // the learned files it reads
      // The models it trains: the named ones, or all of the dataset's.
      if (suite.models.empty()) h.Add(plan.models_hash);
      for (const std::string& m : suite.models) h.Add(m);
      h.Add(plan.captured_hash);
      vp.estimate_hashes.push_back(h.Hex());
      evaluate.Add(vp.estimate_hashes.back());
    }
    plan.variants.push_back(std::move(vp));
  }
  plan.evaluate_hash = evaluate.Hex();
  Hasher report;
  report.Add(StageCodeHash(Stage::kReport))
      .Add("report")
      .Add(plan.evaluate_hash)
      .Add(suite.report.title);
  for (const reports::ReportFormat f : suite.report.formats) report.Add(reports::ToString(f));
  for (const std::string& r : suite.report.references) report.Add(r);
  report.Add(std::to_string(suite.report.overlays));
  for (const std::string& k : suite.report.sections) report.Add(k);
  plan.report_hash = report.Hex();
  return plan;
}

// ---- render -------------------------------------------------------------------------------------

// The frames of a scene folder that are complete: AddFrame writes the images first and
// scene_gt_info.json last, so an image listed there has all its files.
std::set<int> RenderedFrames(const fs::path& scene_dir) {
  std::set<int> done;
  const fs::path info = scene_dir / "scene_gt_info.json";
  if (!fs::exists(info)) return done;
  for (const auto& [im_id, entries] : datasets::ReadSceneGtInfo(info)) done.insert(im_id);
  return done;
}

// Returns true when it rendered anything.
bool RenderStage(const Plan& plan, const SuiteRunOptions& options, std::ostream& out,
                 std::ostream& progress) {
  bool ran = false;
  const Suite& suite = *plan.suite;
  if (!IsCurrent(plan.out, "dataset", plan.dataset_hash)) {
    // Another camera (or program): nothing rendered before is valid.
    if (fs::exists(plan.dataset)) fs::remove_all(plan.dataset);
    for (const ScenePlan& sp : plan.scenes) fs::remove(StampPath(plan.out, sp.render_key));
    for (const ScenePlan& sp : plan.train_scenes) fs::remove(StampPath(plan.out, sp.render_key));
    fs::remove(StampPath(plan.out, "models"));
    ran = true;
    datasets::DatasetWriter(plan.dataset, DatasetCameraOf(suite.scenes.front().description));
    WriteStamp(plan.out, "dataset", {plan.dataset_hash, true});
  }
  if (!IsCurrent(plan.out, "models", plan.models_hash)) {
    ran = true;
    datasets::WriteModels(plan.dataset, SceneModels(suite.ObjectNames(), &suite.user_models));
    WriteStamp(plan.out, "models", {plan.models_hash, true});
  }
  if (suite.capture && !IsCurrent(plan.out, "captured", plan.captured_hash)) {
    ran = true;
    fs::remove_all(plan.dataset / kCapturedFolder);
    const auto start = std::chrono::steady_clock::now();
    std::vector<datasets::ObjectModel> captured;
    for (const datasets::ObjectModel& exact :
         SceneModels(suite.ObjectNames(), &suite.user_models)) {
      sim::CaptureOptions capture = *suite.capture;
      capture.threads = options.jobs;
      captured.push_back(
          sim::CaptureModel(exact, SceneHolding(suite, exact.name).description.sensor, capture));
    }
    datasets::WriteModels(plan.dataset / kCapturedFolder, captured);
    WriteStamp(plan.out, "captured", {plan.captured_hash, true});
    out << "captured " << captured.size() << " models in "
        << FormatDuration(
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
        << std::endl;
  }
  // The targets file lists what is on disk: gone while frames are added, written after.
  const fs::path targets = plan.dataset / datasets::kTestTargetsBop19File;
  std::vector<const ScenePlan*> scene_plans;
  for (const ScenePlan& sp : plan.scenes) scene_plans.push_back(&sp);
  for (const ScenePlan& sp : plan.train_scenes) scene_plans.push_back(&sp);
  for (std::size_t i = 0; i < scene_plans.size(); ++i) {
    const ScenePlan& sp = *scene_plans[i];
    const fs::path scene_dir = plan.dataset / sp.split / datasets::FormatId(sp.scene->scene_id);
    const StageStart stage_start = BeginStage(plan.out, sp.render_key, sp.render_hash, sp.frames);
    if (stage_start == StageStart::kSkip) continue;
    datasets::RemoveTestTargets(plan.dataset);
    RenderSceneOptions r;
    r.split = sp.split;
    r.scene_id = sp.scene->scene_id;
    r.samples_per_pixel = suite.samples_per_pixel;
    r.area_light_rays = suite.area_light_rays;
    r.adaptive = suite.adaptive;
    r.adaptive_threshold = suite.adaptive_threshold;
    r.threads = options.jobs;
    r.progress = options.progress;
    r.factors = sp.scene->factors;
    r.user_models = &suite.user_models;
    r.progress_label = "render " + std::to_string(i + 1) + "/" +
                       std::to_string(scene_plans.size()) + " " + sp.scene->name;
    std::set<int> done;
    if (stage_start == StageStart::kResume) {
      done = RenderedFrames(scene_dir);
    } else if (fs::exists(scene_dir)) {
      fs::remove_all(scene_dir);
    }
    WriteStamp(plan.out, sp.render_key, {sp.render_hash, false, sp.frames});
    for (int f : sp.frames) {
      if (!done.count(f)) r.frames.push_back(f);
    }
    ran = true;
    if (!r.frames.empty()) {
      const auto start = std::chrono::steady_clock::now();
      RenderSceneFrames(sp.scene->description, plan.dataset, r, progress);
      out << "rendered " << r.frames.size() << " frames of " << sp.scene->name
          << (done.empty() ? "" : " (resumed)") << " in "
          << FormatDuration(
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
          << std::endl;  // a line per stage as it ends (CI logs)
    }
    WriteStamp(plan.out, sp.render_key, {sp.render_hash, true, sp.frames});
  }
  if (!fs::exists(targets) || !fs::exists(plan.dataset / datasets::kTestTargetsBop24File))
    datasets::WriteTestTargetsOfSplit(plan.dataset);
  return ran;
}

// ---- estimate -----------------------------------------------------------------------------------

Json ImageToJson(const ImageEstimates& image) {
  Json estimates = Json::array();
  for (const datasets::Estimate& e : image.estimates) {
    Json r = Json::array(), t = Json::array();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r.push_back(e.cam_from_obj.rotation(i, j));
      t.push_back(e.cam_from_obj.translation[i]);
    }
    estimates.push_back({{"obj_id", e.obj_id}, {"score", e.score}, {"R", r}, {"t", t}});
  }
  Json stages = Json::array();
  for (const datasets::StageTime& s : image.stage_times)
    stages.push_back({{"stage", s.stage}, {"seconds", s.seconds}});
  Json j = {{"scene_id", image.scene_id},
            {"im_id", image.im_id},
            {"seconds", image.seconds},
            {"estimates", estimates},
            {"stages", stages}};
  if (!image.detections.empty()) {
    Json detections = Json::array();
    for (const datasets::Detection& d : image.detections) {
      Json position = nullptr;
      if (d.position_in_cam) {
        position = {d.position_in_cam->x(), d.position_in_cam->y(), d.position_in_cam->z()};
      }
      detections.push_back({{"obj_id", d.obj_id},
                            {"label", d.label},
                            {"score", d.score},
                            {"box", {d.box.x, d.box.y, d.box.w, d.box.h}},
                            {"position", position},
                            {"mask", d.mask.empty() ? "" : datasets::EncodeMaskRuns(d.mask)}});
    }
    j["detections"] = detections;
  }
  return j;
}

ImageEstimates ImageFromJson(const Json& j) {
  ImageEstimates image;
  image.scene_id = j.at("scene_id").get<int>();
  image.im_id = j.at("im_id").get<int>();
  image.seconds = j.at("seconds").get<double>();
  for (const Json& e : j.at("estimates")) {
    datasets::Estimate est;
    est.scene_id = image.scene_id;
    est.im_id = image.im_id;
    est.obj_id = e.at("obj_id").get<int>();
    est.score = e.at("score").get<double>();
    est.time_s = image.seconds;
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) est.cam_from_obj.rotation(i, k) = e.at("R").at(3 * i + k);
      est.cam_from_obj.translation[i] = e.at("t").at(i).get<double>();
    }
    image.estimates.push_back(est);
  }
  for (const Json& s : j.at("stages"))
    image.stage_times.push_back(
        {.stage = s.at("stage").get<std::string>(), .seconds = s.at("seconds").get<double>()});
  if (j.contains("detections")) {
    for (const Json& d : j.at("detections")) {
      datasets::Detection det;
      det.scene_id = image.scene_id;
      det.im_id = image.im_id;
      det.obj_id = d.at("obj_id").get<int>();
      det.label = d.at("label").get<std::string>();
      det.score = d.at("score").get<double>();
      const Json& box = d.at("box");
      det.box = {box.at(0).get<int>(), box.at(1).get<int>(), box.at(2).get<int>(),
                 box.at(3).get<int>()};
      if (!d.at("position").is_null()) {
        const Json& p = d.at("position");
        det.position_in_cam =
            Eigen::Vector3d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
      }
      const std::string mask = d.at("mask").get<std::string>();
      if (!mask.empty()) det.mask = datasets::DecodeMaskRuns(mask, "journal");
      image.detections.push_back(std::move(det));
    }
  }
  return image;
}

// The images of a journal. A line cut short by a kill (no newline, or not JSON) ends the journal:
// it and anything after it are dropped, and the file is rewritten without them so that appending
// goes on from a whole line.
std::vector<ImageEstimates> ReadJournal(const fs::path& path) {
  std::vector<ImageEstimates> images;
  if (!fs::exists(path)) return images;
  const std::string text = datasets::ReadFileToString(path);
  std::size_t begin = 0, good_end = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;
    try {
      images.push_back(ImageFromJson(Json::parse(text.substr(begin, end - begin))));
    } catch (const Json::exception&) {
      break;
    }
    begin = end + 1;
    good_end = begin;
  }
  if (good_end != text.size()) datasets::WriteFileAtomically(path, text.substr(0, good_end));
  return images;
}

// The threads a run uses: --jobs, or every core.
int JobThreads(const SuiteRunOptions& options) {
  return options.jobs > 0 ? options.jobs
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// An external method: runs its command once over the dataset when any scene's stage is not
// current, reads its results (checked against the dataset) and writes them as every scene's
// journal, so that evaluation treats it as any variant.
bool ExternalStage(const Plan& plan, const VariantPlan& vp, const SuiteRunOptions& options,
                   std::ostream& out) {
  const Suite& suite = *plan.suite;
  const SuiteVariant& v = *vp.variant;
  bool current = true;
  for (std::size_t s = 0; s < plan.scenes.size(); ++s) {
    current = current && BeginStage(plan.out, vp.estimate_keys[s], vp.estimate_hashes[s],
                                    plan.scenes[s].frames) == StageStart::kSkip;
  }
  if (current) return false;
  for (std::size_t s = 0; s < plan.scenes.size(); ++s) {
    WriteStamp(plan.out, vp.estimate_keys[s],
               {vp.estimate_hashes[s], false, plan.scenes[s].frames});
  }
  const std::vector<std::string> argv = ExternalArgv(suite, plan.out, v, JobThreads(options));
  const fs::path dir = ExternalDir(plan.out, v);
  const fs::path results = ExternalResults(plan.out, v);
  fs::remove_all(dir);
  const std::string where = v.where + ": variant " + v.label;
  const auto start = std::chrono::steady_clock::now();
  RunExternalCommand(argv, dir / "cwd", dir / "log.txt", v.timeout_s, where);
  if (!fs::is_regular_file(results)) {
    throw Error(where, "the external method did not write its results file " + results.string() +
                           " ({out})");
  }
  const datasets::BopDataset dataset = datasets::BopDataset::Open(plan.dataset, kSplit);
  std::vector<datasets::Estimate> estimates;
  try {
    estimates = ReadMethodResults(dataset, results, v.label, nullptr).estimates;
  } catch (const Error& e) {
    throw Error(where,
                "the external method wrote a malformed results file: " + std::string(e.what()));
  }
  for (std::size_t s = 0; s < plan.scenes.size(); ++s) {
    const ScenePlan& sp = plan.scenes[s];
    std::map<int, ImageEstimates> images;
    for (int f : sp.frames) images[f] = {sp.scene->scene_id, f, -1.0, {}, {}};
    for (const datasets::Estimate& e : estimates) {
      if (e.scene_id != sp.scene->scene_id || !images.count(e.im_id)) continue;
      images[e.im_id].estimates.push_back(e);
      images[e.im_id].seconds = e.time_s;
    }
    const fs::path journal = JournalPath(plan.out, v, sp.scene->scene_id);
    fs::create_directories(journal.parent_path());
    std::string text;
    for (const auto& [f, image] : images) text += ImageToJson(image).dump() + "\n";
    datasets::WriteFileAtomically(journal, text);
    WriteStamp(plan.out, vp.estimate_keys[s], {vp.estimate_hashes[s], true, sp.frames});
  }
  out << "ran external method " << v.label << ": " << estimates.size() << " estimates in "
      << FormatDuration(
             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
      << std::endl;
  return true;
}

// ---- learn --------------------------------------------------------------------------------------

// Renders each learn entry's scenes into its own dataset and runs the method's learner on their
// observations (never their ground truth). Returns true when it learned anything.
bool LearnStage(const Plan& plan, const SuiteRunOptions& options, std::ostream& out,
                std::ostream& progress) {
  bool ran = false;
  const Suite& suite = *plan.suite;
  for (const LearnPlan& lp : plan.learn) {
    if (IsCurrent(plan.out, lp.key, lp.hash) && fs::exists(lp.table)) continue;
    ran = true;
    const auto start = std::chrono::steady_clock::now();
    WriteStamp(plan.out, lp.key, {lp.hash, false});
    if (fs::exists(lp.dataset)) fs::remove_all(lp.dataset);
    const std::vector<SuiteScene>& scenes = lp.learn->scenes;
    datasets::DatasetWriter(lp.dataset, DatasetCameraOf(scenes.front().description));
    std::vector<std::string> names;
    for (const SuiteScene& s : scenes) {
      for (const std::string& n : s.description.ModelNames()) {
        if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
      }
    }
    datasets::WriteModels(lp.dataset, SceneModels(names, &suite.user_models));
    int frames = 0;
    for (const SuiteScene& s : scenes) {
      RenderSceneOptions r;
      r.scene_id = s.scene_id;
      r.samples_per_pixel = suite.samples_per_pixel;
      r.area_light_rays = suite.area_light_rays;
      r.threads = options.jobs;
      r.progress = options.progress;
      r.user_models = &suite.user_models;
      r.progress_label = "learn " + lp.learn->name + " " + s.name;
      for (int f = 0; f < s.description.frames; ++f) r.frames.push_back(f);
      frames += RenderSceneFrames(s.description, lp.dataset, r, progress);
    }
    const datasets::BopDataset dataset = datasets::BopDataset::Open(lp.dataset, kSplit);
    std::vector<datasets::Observation> observations;
    for (const SuiteScene& s : scenes) {
      for (int f = 0; f < s.description.frames; ++f)
        observations.push_back(dataset.LoadObservation(s.scene_id, f));
    }
    const engine::Registry& registry = engine::Registry::Default();
    registry.Method(lp.learn->method)
        .learner(observations, registry.DefaultOptions(lp.learn->method), lp.table);
    WriteStamp(plan.out, lp.key, {lp.hash, true});
    out << "learned " << lp.learn->name << " (" << lp.learn->method << ") from "
        << observations.size() << " frames in "
        << FormatDuration(
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
        << std::endl;  // a line per stage as it ends (CI logs)
    (void)frames;
  }
  return ran;
}

// Returns true when it estimated anything.
bool EstimateStage(const Plan& plan, const SuiteRunOptions& options, std::ostream& out,
                   std::ostream& progress) {
  const Suite& suite = *plan.suite;
  bool ran = false;
  std::optional<datasets::BopDataset> dataset;
  for (const VariantPlan& vp : plan.variants) {
    if (vp.variant->external()) {
      ran = ExternalStage(plan, vp, options, out) || ran;
      continue;
    }
    for (std::size_t s = 0; s < plan.scenes.size(); ++s) {
      const ScenePlan& sp = plan.scenes[s];
      const std::string& key = vp.estimate_keys[s];
      const std::string& hash = vp.estimate_hashes[s];
      const StageStart stage_start = BeginStage(plan.out, key, hash, sp.frames);
      if (stage_start == StageStart::kSkip) continue;
      const fs::path journal = JournalPath(plan.out, *vp.variant, sp.scene->scene_id);
      std::set<int> done;
      if (stage_start == StageStart::kResume) {
        for (const ImageEstimates& image : ReadJournal(journal)) done.insert(image.im_id);
      }
      // A method that reads whole sequences resumes whole scenes: a part of one is done again.
      const bool whole_scene = ReadsSequences(*vp.variant) && done.size() != sp.frames.size();
      if (stage_start != StageStart::kResume || whole_scene) {
        done.clear();
        fs::remove(journal);
      }
      WriteStamp(plan.out, key, {hash, false, sp.frames});
      ran = true;
      if (!dataset) dataset = datasets::BopDataset::Open(plan.dataset, kSplit);
      std::vector<std::pair<int, int>> images;
      for (int f : sp.frames) {
        if (!done.count(f)) images.emplace_back(sp.scene->scene_id, f);
      }
      if (!images.empty()) {
        EstimateImagesOptions e;
        e.variant = vp.variant->name;
        e.options = ResolveLearnPaths(plan, *vp.variant);
        e.models = suite.models;
        if (suite.capture) e.models_root = plan.dataset / kCapturedFolder;
        e.threads = options.jobs;
        e.progress = options.progress;
        e.progress_label = "estimate " + vp.variant->label + " " + sp.scene->name;
        e.batch = options.estimate_batch > 0 ? options.estimate_batch
                                             : std::max(4, 2 * JobThreads(options));
        fs::create_directories(journal.parent_path());
        std::ofstream append(journal, std::ios::app | std::ios::binary);
        if (!append) throw Error(journal.string(), "cannot open the journal for writing");
        const auto start = std::chrono::steady_clock::now();
        EstimateImages(*dataset, images, e, progress, [&](std::vector<ImageEstimates> batch) {
          for (const ImageEstimates& image : batch) append << ImageToJson(image).dump() << "\n";
          append.flush();
          if (!append) {
            throw Error(journal.string(),
                        "cannot write the journal (" + std::string(std::strerror(errno)) + ")");
          }
        });
        out << "estimated " << images.size() << " images of " << sp.scene->name << " with "
            << vp.variant->label << (done.empty() ? "" : " (resumed)") << " in "
            << FormatDuration(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
            << std::endl;  // a line per stage as it ends (CI logs)
      }
      WriteStamp(plan.out, key, {hash, true, sp.frames});
    }
  }
  return ran;
}

// ---- evaluate, report, gates --------------------------------------------------------------------

// Every image of a variant over the suite's scenes, in (scene, image) order.
std::vector<ImageEstimates> CollectJournals(const Plan& plan, const SuiteVariant& v) {
  std::vector<ImageEstimates> all;
  for (const ScenePlan& sp : plan.scenes) {
    std::vector<ImageEstimates> images = ReadJournal(JournalPath(plan.out, v, sp.scene->scene_id));
    std::sort(images.begin(), images.end(),
              [](const ImageEstimates& a, const ImageEstimates& b) { return a.im_id < b.im_id; });
    // A resumed batch may repeat an image written just before a kill; keep one.
    images.erase(std::unique(images.begin(), images.end(),
                             [](const ImageEstimates& a, const ImageEstimates& b) {
                               return a.im_id == b.im_id;
                             }),
                 images.end());
    for (ImageEstimates& image : images) all.push_back(std::move(image));
  }
  return all;
}

void EvaluateStage(const Plan& plan, const SuiteRunOptions& options, std::ostream& out) {
  const datasets::AnnotatedDataset annotated =
      datasets::AnnotatedDataset::Open(plan.dataset, kSplit);
  const datasets::BopDataset& dataset = annotated.dataset();
  std::vector<reports::MethodResults> methods;
  for (const VariantPlan& vp : plan.variants) {
    const SuiteVariant& v = *vp.variant;
    // The journals become the results files the run leaves, and those files are what is scored:
    // `glassbench evaluate` on the run's results/ gives the same numbers.
    const fs::path results = ResultsFile(plan, v);
    WriteResultsFiles(results, CollectJournals(plan, v));
    reports::MethodResults m = ReadMethodResults(dataset, results, v.label, nullptr);
    // An external method's own side files (labels, stages) lie beside its results.
    if (v.external()) ReadSideFiles(dataset, ExternalResults(plan.out, v), &m, nullptr);
    methods.push_back(std::move(m));
  }
  EvaluateMethods(annotated, methods, options.jobs, plan.evaluation);
  out << "evaluated " << plan.variants.size() << " variant(s) -> " << plan.evaluation.string()
      << std::endl;  // a line per stage as it ends (CI logs)
  WriteStamp(plan.out, "evaluate", {plan.evaluate_hash, true});
}

void ReportStage(const Plan& plan, std::ostream& out) {
  const SuiteReport& report = plan.suite->report;
  reports::StandardReportOptions r;
  r.title = report.title;
  r.references = report.reference_tables;
  r.overlays = report.overlays;
  r.sections = report.sections;
  WriteStandardReport(reports::ReadEvaluation(plan.evaluation), r, report.formats, plan.report,
                      out);
  WriteStamp(plan.out, "report", {plan.report_hash, true});
}

int Gates(const Plan& plan, const SuiteRunOptions& options, std::ostream& out) {
  const Suite& suite = *plan.suite;
  const reports::EvaluationData data = reports::ReadEvaluation(plan.evaluation);
  const bool timing =
      std::any_of(suite.expectations.begin(), suite.expectations.end(),
                  [](const reports::Expectation& e) { return reports::IsTimingMetric(e.metric); });
  reports::SuiteResults results;
  results.suite = suite.name;
  results.version = GLASSBENCH_VERSION;
  results.metrics = reports::ComputeSuiteMetrics(data, timing);
  results.expectations = reports::CheckExpectations(data, results.metrics, suite.expectations);
  if (!options.baseline.empty()) {
    results.baseline =
        reports::CompareToBaseline(reports::ReadSuiteMetrics(options.baseline), results.metrics);
  }
  datasets::WriteFileAtomically(plan.out / "results.json", reports::SuiteResultsJson(results));
  const fs::path junit = options.junit.empty() ? plan.out / "junit.xml" : options.junit;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - plan.started).count();
  datasets::WriteFileAtomically(junit, reports::JUnitXml(results, seconds));
  for (const reports::ExpectationOutcome& o : results.expectations) out << o.summary << "\n";
  int regressions = 0;
  for (const reports::BaselineComparison& c : results.baseline) {
    if (c.regressed) {
      out << c.summary << "\n";
      ++regressions;
    }
  }
  if (!options.baseline.empty()) {
    out << "baseline " << options.baseline.string() << ": " << results.baseline.size()
        << " values compared, " << regressions << " regressed\n";
  }
  const bool passed = results.Passed();
  out << suite.name << ": " << (passed ? "PASSED" : "FAILED") << " (" << results.expectations.size()
      << " expectations) -> " << (plan.out / "results.json").string() << ", " << junit.string()
      << "\n";
  return passed ? 0 : 1;
}

// Error when a stage that is not run is not up to date.
void RequireCurrent(const Plan& plan, SuiteStage stage) {
  bool current = true;
  switch (stage) {
    case SuiteStage::kRender:
      current = IsCurrent(plan.out, "dataset", plan.dataset_hash) &&
                IsCurrent(plan.out, "models", plan.models_hash) &&
                (plan.captured_hash.empty() || IsCurrent(plan.out, "captured", plan.captured_hash));
      for (const ScenePlan& sp : plan.scenes)
        current = current && IsCurrent(plan.out, sp.render_key, sp.render_hash, sp.frames);
      for (const ScenePlan& sp : plan.train_scenes)
        current = current && IsCurrent(plan.out, sp.render_key, sp.render_hash, sp.frames);
      break;
    case SuiteStage::kEstimate:
      for (const VariantPlan& vp : plan.variants) {
        for (std::size_t s = 0; s < vp.estimate_keys.size(); ++s)
          current = current && IsCurrent(plan.out, vp.estimate_keys[s], vp.estimate_hashes[s],
                                         plan.scenes[s].frames);
      }
      break;
    case SuiteStage::kEvaluate:
      current = IsCurrent(plan.out, "evaluate", plan.evaluate_hash);
      break;
    case SuiteStage::kReport:
      current = true;  // nothing comes after it
      break;
  }
  if (!current) {
    throw Error(plan.out.string(), "the " + StageName(stage) +
                                       " stage is missing or out of date for this suite: run "
                                       "`glassbench " +
                                       StageName(stage) + " " + plan.suite->file.string() +
                                       " --out " + plan.out.string() +
                                       "` (or `glassbench run`) first");
  }
}

void WriteSuiteJson(const Plan& plan, const std::optional<Shard>& shard) {
  Json j = Json::parse(plan.suite_json);
  j["shard"] = ShardText(shard);
  j["file"] = plan.suite->file.string();
  datasets::WriteFileAtomically(plan.out / "suite.json", j.dump(2) + "\n");
}

int RunPlan(const Plan& plan, const SuiteRunOptions& options, std::ostream& out,
            std::ostream& progress) {
  const auto wants = [&](SuiteStage s) {
    return options.stages.empty() || options.stages.count(s) > 0;
  };
  const std::vector<SuiteStage> order = {SuiteStage::kRender, SuiteStage::kEstimate,
                                         SuiteStage::kEvaluate, SuiteStage::kReport};
  // A stage alone needs the stages before it.
  if (!options.stages.empty()) {
    const SuiteStage first = *options.stages.begin();
    for (SuiteStage s : order) {
      if (s >= first) break;
      RequireCurrent(plan, s);
    }
  }
  // A stage that ran (even to finish an interrupted one of the same hash) makes the later ones run.
  bool changed = false;
  if (wants(SuiteStage::kRender)) changed = RenderStage(plan, options, out, progress);
  if (wants(SuiteStage::kEstimate)) {
    changed = LearnStage(plan, options, out, progress) || changed;
    changed = EstimateStage(plan, options, out, progress) || changed;
  }
  if (options.shard) {
    out << "shard " << ShardText(options.shard) << " of " << plan.suite->name
        << " rendered and estimated in " << plan.out.string()
        << "; combine the shards with `glassbench merge`\n";
    return 0;
  }
  bool evaluated = false;
  if (wants(SuiteStage::kEvaluate)) {
    if (!changed && IsCurrent(plan.out, "evaluate", plan.evaluate_hash)) {
      out << "evaluation up to date\n";
    } else {
      EvaluateStage(plan, options, out);
      changed = true;
    }
    evaluated = true;
  }
  if (wants(SuiteStage::kReport)) {
    if (!wants(SuiteStage::kEvaluate)) RequireCurrent(plan, SuiteStage::kEvaluate);
    if (!changed && IsCurrent(plan.out, "report", plan.report_hash)) {
      out << "report up to date: " << plan.report.string() << "\n";
    } else {
      ReportStage(plan, out);
    }
  }
  if (evaluated) return Gates(plan, options, out);
  return 0;
}

}  // namespace

namespace {

// An environment variable as a whole number; nullopt when unset. Throws Error naming it otherwise.
std::optional<int> EnvInt(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return std::nullopt;
  int v = 0;
  const char* end = value + std::strlen(value);
  const auto [ptr, ec] = std::from_chars(value, end, v);
  if (ec != std::errc() || ptr != end || v < 0)
    throw Error("--shard auto", std::string("environment variable ") + name +
                                    ": expected a non-negative whole number (got \"" + value +
                                    "\")");
  return v;
}

// --shard auto (a Slurm job array: SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT, or of
// SLURM_ARRAY_TASK_MIN..SLURM_ARRAY_TASK_MAX) and --shard auto/N (a Kubernetes Indexed Job:
// JOB_COMPLETION_INDEX of N completions) as INDEX/COUNT.
std::string ShardFromScheduler(const std::string& text) {
  if (text == "auto") {
    const std::optional<int> id = EnvInt("SLURM_ARRAY_TASK_ID");
    if (!id)
      throw Error("--shard auto",
                  "SLURM_ARRAY_TASK_ID is not set (not a Slurm job array task); for a Kubernetes "
                  "Indexed Job give auto/COMPLETIONS, elsewhere INDEX/COUNT");
    if (const std::optional<int> count = EnvInt("SLURM_ARRAY_TASK_COUNT"); count) {
      const std::optional<int> min = EnvInt("SLURM_ARRAY_TASK_MIN");
      return std::to_string(*id - min.value_or(0)) + "/" + std::to_string(*count);
    }
    const std::optional<int> min = EnvInt("SLURM_ARRAY_TASK_MIN");
    const std::optional<int> max = EnvInt("SLURM_ARRAY_TASK_MAX");
    if (!min || !max)
      throw Error("--shard auto",
                  "SLURM_ARRAY_TASK_ID is set but neither SLURM_ARRAY_TASK_COUNT nor "
                  "SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX (an array of unit steps, "
                  "--array=0-N, is expected)");
    return std::to_string(*id - *min) + "/" + std::to_string(*max - *min + 1);
  }
  const std::string prefix = "auto/";
  if (text.rfind(prefix, 0) == 0) {
    const std::optional<int> index = EnvInt("JOB_COMPLETION_INDEX");
    if (!index)
      throw Error("--shard " + text,
                  "JOB_COMPLETION_INDEX is not set (not a Kubernetes Indexed Job task)");
    return std::to_string(*index) + "/" + text.substr(prefix.size());
  }
  return text;
}

}  // namespace

Shard ParseShard(const std::string& given) {
  const std::string text = ShardFromScheduler(given);
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument(text);
    const std::string count = text.substr(slash + 1);
    s.count = std::stoi(count, &used);
    if (used != count.size()) throw std::invalid_argument(text);
  } catch (const std::logic_error&) {
    throw Error("--shard", "expected INDEX/COUNT, e.g. 0/4 (got \"" + text + "\")");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw Error("--shard", "expected 0 <= INDEX < COUNT (got \"" + text + "\")");
  }
  return s;
}

namespace {

// What `run` and `merge` would otherwise find wrong only at the end of the run: the --baseline
// file must be readable results.json, the --junit file's folder must exist.
void CheckRunOptions(const SuiteRunOptions& options) {
  if (options.out.empty()) throw Error("--out", "a run folder is required");
  if (options.jobs < 0) throw Error("--jobs", "must be >= 0");
  if (!options.baseline.empty()) {
    if (fs::is_directory(options.baseline)) {
      throw Error("--baseline", options.baseline.string() +
                                    " is a folder (give the results.json of an earlier run)");
    }
    reports::ReadSuiteMetrics(options.baseline);
  }
  if (!options.junit.empty()) {
    const fs::path parent = fs::absolute(options.junit).parent_path();
    if (!fs::is_directory(parent)) {
      throw Error("--junit",
                  options.junit.string() + ": the folder " + parent.string() + " does not exist");
    }
    if (fs::is_directory(options.junit))
      throw Error("--junit", options.junit.string() + " is a folder (give a file name)");
  }
}

}  // namespace

int RunSuite(const Suite& suite, const SuiteRunOptions& options, std::ostream& out,
             std::ostream& progress) {
  CheckRunOptions(options);
  const Plan plan = MakePlan(suite, options.out, options.shard);
  // A folder of another suite or shard is not reused: its stages would be thrown away one by one.
  const fs::path suite_json = options.out / "suite.json";
  if (fs::exists(suite_json)) {
    const Json old = Json::parse(datasets::ReadFileToString(suite_json), nullptr, false);
    if (old.is_object() && old.value("suite", std::string()) != suite.name) {
      throw Error(
          options.out.string(),
          "holds a run of suite \"" + old.value("suite", std::string()) + "\"; give another --out");
    }
    if (old.is_object() && old.value("shard", std::string("all")) != ShardText(options.shard)) {
      throw Error(options.out.string(), "holds shard " + old.value("shard", std::string("all")) +
                                            " of this suite; give each shard its own --out");
    }
  }
  fs::create_directories(options.out);
  WriteSuiteJson(plan, options.shard);
  return RunPlan(plan, options, out, progress);
}

// An external method's side files beside its results (docs/suites.md: labels, detections, stage
// times; each shard's program wrote its own over its images): the merged run's hold every shard's
// rows, in shard order, under the first one's header line, so that evaluation reads them as it
// reads one run's. `indices[i]` is the shard index of `shards[i]`.
void MergeExternalSideFiles(const Plan& plan, const std::vector<Plan>& shards,
                            const std::vector<int>& indices) {
  std::vector<std::size_t> order(shards.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return indices[a] < indices[b]; });
  for (const VariantPlan& vp : plan.variants) {
    const SuiteVariant& v = *vp.variant;
    if (!v.external()) continue;
    for (const char* kind : {"labels", "detections", "stages"}) {
      fs::path merged = ExternalResults(plan.out, v);
      merged.replace_extension(std::string(kind) + ".csv");
      std::string header, rows;
      bool any = false;
      for (std::size_t i : order) {
        fs::path side = ExternalResults(shards[i].out, v);
        side.replace_extension(std::string(kind) + ".csv");
        if (!fs::exists(side)) continue;
        const std::string text = datasets::ReadFileToString(side);
        const std::size_t eol = text.find('\n');
        if (!any) header = text.substr(0, eol == std::string::npos ? text.size() : eol) + "\n";
        if (eol != std::string::npos && eol + 1 < text.size()) {
          rows += text.substr(eol + 1);
          if (rows.back() != '\n') rows += '\n';
        }
        any = true;
      }
      if (!any) {
        fs::remove(merged);  // of an earlier merge into this folder
        continue;
      }
      fs::create_directories(merged.parent_path());
      datasets::WriteFileAtomically(merged, header + rows);
    }
  }
}

int MergeShards(const Suite& suite, const std::vector<fs::path>& shard_dirs,
                const SuiteRunOptions& options, std::ostream& out, std::ostream& progress) {
  if (shard_dirs.empty()) throw Error("merge", "give the shard folders to merge");
  CheckRunOptions(options);
  // The merge replaces OUT's dataset: OUT must not be one of the shards it reads.
  for (const fs::path& dir : shard_dirs) {
    if (fs::weakly_canonical(fs::absolute(dir)) ==
        fs::weakly_canonical(fs::absolute(options.out))) {
      throw Error("--out", options.out.string() + " is the shard folder " + dir.string() +
                               "; merge into another folder (nothing was changed)");
    }
  }
  // Every shard of one N exactly once, each a complete render + estimate of this suite.
  std::vector<int> seen;
  int count = 0;
  std::vector<Plan> shard_plans;
  for (const fs::path& dir : shard_dirs) {
    const fs::path sj = dir / "suite.json";
    if (!fs::exists(sj)) throw Error(dir.string(), "is not a run folder (no suite.json)");
    const Json j = Json::parse(datasets::ReadFileToString(sj));
    const Shard shard =
        ParseShard(j.value("shard", std::string("all")) == "all" ? std::string("0/1")
                                                                 : j.value("shard", std::string()));
    if (count == 0) count = shard.count;
    if (shard.count != count) {
      throw Error(dir.string(), "is shard " + std::to_string(shard.index) + "/" +
                                    std::to_string(shard.count) + ", the others are of " +
                                    std::to_string(count));
    }
    if (std::find(seen.begin(), seen.end(), shard.index) != seen.end())
      throw Error(dir.string(), "shard " + std::to_string(shard.index) + " is given twice");
    seen.push_back(shard.index);
    Plan p = MakePlan(suite, dir, shard);
    for (SuiteStage s : {SuiteStage::kRender, SuiteStage::kEstimate}) {
      try {
        RequireCurrent(p, s);
      } catch (const Error&) {
        throw Error(dir.string(), "shard " + ShardText(shard) +
                                      " is not complete or is of another "
                                      "suite or program (its " +
                                      StageName(s) +
                                      " stage does not match); run it again with --shard " +
                                      ShardText(shard));
      }
    }
    shard_plans.push_back(std::move(p));
  }
  for (int i = 0; i < count; ++i) {
    if (std::find(seen.begin(), seen.end(), i) == seen.end())
      throw Error("merge",
                  "shard " + std::to_string(i) + "/" + std::to_string(count) + " is missing");
  }

  const Plan plan = MakePlan(suite, options.out, std::nullopt);
  fs::create_directories(options.out);
  WriteSuiteJson(plan, std::nullopt);
  // The dataset: models and camera once, each scene's images from the shards and the union of
  // their annotation files.
  if (fs::exists(plan.dataset)) fs::remove_all(plan.dataset);
  fs::create_directories(plan.dataset);
  const fs::path first = shard_plans.front().dataset;
  fs::copy(first / "models", plan.dataset / "models", fs::copy_options::recursive);
  if (fs::exists(first / "models_eval"))
    fs::copy(first / "models_eval", plan.dataset / "models_eval", fs::copy_options::recursive);
  if (suite.capture) {
    fs::copy(first / kCapturedFolder, plan.dataset / kCapturedFolder, fs::copy_options::recursive);
    WriteStamp(plan.out, "captured", {plan.captured_hash, true});
  }
  fs::copy_file(first / "camera.json", plan.dataset / "camera.json");
  WriteStamp(plan.out, "dataset", {plan.dataset_hash, true});
  WriteStamp(plan.out, "models", {plan.models_hash, true});
  const datasets::BopCamera camera = DatasetCameraOf(suite.scenes.front().description);
  for (const ScenePlan& sp : plan.scenes) {
    const std::string id = datasets::FormatId(sp.scene->scene_id);
    const fs::path target = plan.dataset / kSplit / id;
    datasets::SceneCamera scene_camera;
    datasets::SceneGt scene_gt;
    datasets::SceneGtInfo scene_gt_info;
    for (const Plan& p : shard_plans) {
      const fs::path source = p.dataset / kSplit / id;
      if (!fs::exists(source / "scene_gt_info.json")) continue;  // a shard without its frames
      for (const auto& entry : fs::recursive_directory_iterator(source)) {
        if (!entry.is_regular_file()) continue;
        const fs::path rel = fs::relative(entry.path(), source);
        if (rel.parent_path().empty()) continue;  // the scene's JSON files are merged below
        fs::create_directories((target / rel).parent_path());
        fs::copy_file(entry.path(), target / rel, fs::copy_options::overwrite_existing);
      }
      for (auto& [k, v] : datasets::ReadSceneCamera(
               source / "scene_camera.json", camera.intrinsics.width, camera.intrinsics.height))
        scene_camera[k] = v;
      for (auto& [k, v] : datasets::ReadSceneGt(source / "scene_gt.json")) scene_gt[k] = v;
      for (auto& [k, v] : datasets::ReadSceneGtInfo(source / "scene_gt_info.json"))
        scene_gt_info[k] = v;
      if (!fs::exists(target / "scene_meta.json"))
        fs::copy_file(source / "scene_meta.json", target / "scene_meta.json");
    }
    datasets::WriteSceneCamera(target / "scene_camera.json", scene_camera);
    datasets::WriteSceneGt(target / "scene_gt.json", scene_gt);
    datasets::WriteSceneGtInfo(target / "scene_gt_info.json", scene_gt_info);
    WriteStamp(plan.out, sp.render_key, {sp.render_hash, true, sp.frames});
  }
  // The train split: every shard rendered all of it, the same bytes; the first shard's.
  if (!plan.train_scenes.empty()) {
    fs::copy(first / "train", plan.dataset / "train", fs::copy_options::recursive);
    for (const ScenePlan& sp : plan.train_scenes)
      WriteStamp(plan.out, sp.render_key, {sp.render_hash, true, sp.frames});
  }
  datasets::WriteTestTargetsOfSplit(plan.dataset);
  MergeExternalSideFiles(plan, shard_plans, seen);
  // The journals, image by image in order.
  for (const VariantPlan& vp : plan.variants) {
    for (std::size_t s = 0; s < plan.scenes.size(); ++s) {
      const int scene_id = plan.scenes[s].scene->scene_id;
      std::vector<ImageEstimates> images;
      for (const Plan& p : shard_plans) {
        for (ImageEstimates& image : ReadJournal(JournalPath(p.out, *vp.variant, scene_id)))
          images.push_back(std::move(image));
      }
      std::sort(images.begin(), images.end(),
                [](const ImageEstimates& a, const ImageEstimates& b) { return a.im_id < b.im_id; });
      std::string text;
      for (const ImageEstimates& image : images) text += ImageToJson(image).dump() + "\n";
      datasets::WriteFileAtomically(JournalPath(plan.out, *vp.variant, scene_id), text);
      WriteStamp(plan.out, vp.estimate_keys[s],
                 {vp.estimate_hashes[s], true, plan.scenes[s].frames});
    }
  }
  out << "merged " << shard_dirs.size() << " shards of " << suite.name << " into "
      << options.out.string() << "\n";
  SuiteRunOptions rest = options;
  rest.stages = {SuiteStage::kEvaluate, SuiteStage::kReport};
  rest.shard.reset();
  return RunPlan(plan, rest, out, progress);
}

int ValidateSuite(const Suite& suite, std::ostream& out) {
  // The objects of every scene can be placed (frame 0; per-frame placements draw again).
  for (const SuiteScene& s : suite.scenes) SuiteSceneJson(suite, s);
  out << suite.file.string() << ": suite " << suite.name << " is valid\n";
  out << "  " << suite.scenes.size() << " scene(s), " << suite.TotalFrames() << " frames ("
      << suite.scenes.front().description.sensor.name << ", " << suite.samples_per_pixel
      << " samples per pixel):\n";
  for (const SuiteScene& s : suite.scenes) {
    out << "    " << s.scene_id << "  " << s.name << ": " << s.description.frames
        << " frames, seed " << s.description.seed << ", objects";
    for (const std::string& o : s.description.ModelNames()) out << " " << o;
    const sim::CountRange n = s.description.InstanceCount();
    if (n.min != n.max || n.max != static_cast<int>(s.description.objects.size()))
      out << " (" << n.min << "-" << n.max << " instances)";
    if (s.description.objects.empty()) out << " (none: a background scene)";
    for (const auto& [k, v] : s.factors) out << ", " << k << "=" << v;
    out << "\n";
  }
  if (!suite.train_scenes.empty()) {
    int frames = 0;
    for (const SuiteScene& s : suite.train_scenes) frames += s.description.frames;
    out << "  train split: " << suite.train_scenes.size() << " scene(s) (one per object), "
        << frames << " frames\n";
  }
  out << "  " << suite.variants.size() << " variant(s):";
  for (const SuiteVariant& v : suite.variants) {
    out << " " << v.label;
    // The options the entry changed from the variant's defaults, or the external command.
    std::string changed;
    if (v.external()) {
      changed = ", external:";
      for (const std::string& a : v.command) changed += " " + a;
    } else {
      const engine::MethodOptions defaults = engine::Registry::Default().DefaultOptions(v.name);
      for (const engine::OptionSpec& o : v.options.specs()) {
        if (v.options.Get(o.name) != defaults.Get(o.name))
          changed += ", " + o.name + "=" + engine::OptionValueText(v.options.Get(o.name));
      }
    }
    if (v.label != v.name || !changed.empty()) out << " (" << v.name << changed << ")";
  }
  out << "\n  " << suite.expectations.size() << " expectation(s)";
  for (const reports::Expectation& e : suite.expectations) out << "\n    " << reports::Describe(e);
  out << "\n";
  return 0;
}

}  // namespace glassbench::scenarios

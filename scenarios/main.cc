// The glassbench command line. Argument parsing only: every command is a function in
// glassbench/scenarios/commands.h. Exit codes (DESIGN.md): 0 pass, 1 an expectation failed, 2 bad
// input, 3 internal error (a bug).

#include <charconv>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <initializer_list>
#include <iostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/scenarios/commands.h"
#include "glassbench/scenarios/scene_export.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/scenarios/suite.h"
#include "glassbench/scenarios/suite_runner.h"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternalError = 3;  // as GB_CHECK's failures (datasets/src/error.cc)

// A whole number in [0, 2^64): CLI11 would wrap "-1" and clamp values beyond the range.
const CLI::Validator kUnsigned64(
    [](std::string& text) -> std::string {
      std::uint64_t value = 0;
      const char* end = text.data() + text.size();
      const auto [ptr, ec] = std::from_chars(text.data(), end, value);
      if (text.empty() || ec != std::errc() || ptr != end)
        return "expected a whole number in [0, 18446744073709551615] (got \"" + text + "\")";
      return "";
    },
    "UINT64");

// A path that is not empty (an empty --out would write into the current folder).
const CLI::Validator kNonEmptyPath(
    [](std::string& text) -> std::string { return text.empty() ? "must not be empty" : ""; },
    "PATH");

// Threads and jobs: 0 = all cores.
const CLI::Range kThreads(0, 4096);

// `--jobs N`, the one name of a command's parallelism, plus `--threads N`, its old name on render,
// estimate and evaluate: hidden from --help, still accepted (WarnDeprecatedThreads says so).
void AddJobsOption(CLI::App* sub, int* jobs, const std::string& help) {
  sub->add_option("--jobs", *jobs, help)->capture_default_str()->check(kThreads);
  // CLI11 leaves the name of a hidden option out of its messages: the check names it.
  const CLI::Validator named_range(
      [](std::string& text) -> std::string {
        const std::string error = kThreads(text);
        return error.empty() ? "" : "--threads (the old name of --jobs): " + error;
      },
      "");
  sub->add_option("--threads", *jobs, "Deprecated: use --jobs")->group("")->check(named_range);
}

// One line on stderr when `sub` was given the deprecated --threads.
void WarnDeprecatedThreads(const CLI::App& sub, std::ostream& err) {
  if (sub.count("--threads") > 0) {
    err << "glassbench: warning: " << sub.get_name()
        << " --threads is deprecated; use --jobs (the same meaning)\n";
  }
}

// The options of `sub` given on the command line among `names`, which a suite file sets itself:
// an error naming the first, instead of ignoring it. `instead` says what takes the option.
void RejectWithSuite(const CLI::App& sub, std::initializer_list<const char*> names,
                     const std::string& instead) {
  for (const char* name : names) {
    if (sub.count(name) > 0) {
      throw glassbench::Error(name,
                              "not used with a suite file, which sets it (docs/suites.md); "
                              "give it with " +
                                  instead + " instead, or change the suite");
    }
  }
}

// --shard outside suites.
void RejectShardWithoutSuite(const CLI::App& sub) {
  if (sub.count("--shard") > 0)
    throw glassbench::Error("--shard", "applies to suite files only (see `glassbench run`)");
}

}  // namespace

int main(int argc, char** argv) {
  namespace gs = glassbench::scenarios;
  CLI::App app{
      "glassbench: an offline benchmark for recognising transparent objects and estimating their "
      "6DoF pose from "
      "RGB-D images.\nDatasets are BOP format; see README.md and docs/ for the layout and the "
      "commands.",
      "glassbench"};
  app.set_version_flag("--version", std::string("glassbench ") + GLASSBENCH_VERSION);
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success, 1 an expectation failed, 2 bad input or configuration, 3 internal "
      "error (a bug: please report it).");

  // Progress bars redraw one line with \r: on a terminal. In a log (CI, a pipe, a file) they would
  // be noise, so they are off there unless --progress asks for them; --quiet turns them off always.
  bool force_progress = false;
  app.add_flag("--progress", force_progress,
               "Progress bars even when stderr is not a terminal (by default they are drawn on a "
               "terminal only; a command's --quiet turns them off)");
  app.fallthrough();  // --progress may follow the subcommand (subcommands made after this inherit
                      // it)

  // ---- validate / run / merge ----
  CLI::App* validate = app.add_subcommand(
      "validate",
      "Check a suite file without running it (every key, type and range; errors name file, "
      "line and key) and print what a run would do");
  std::string validate_suite;
  validate->add_option("SUITE", validate_suite, "Suite file (YAML, docs/suites.md)")->required();

  CLI::App* run = app.add_subcommand(
      "run",
      "Run a suite: render its scenes, estimate every variant, evaluate, report and check the "
      "expectations (exit 1 when one fails). Stages whose inputs, options and program are "
      "unchanged are skipped; an interrupted run resumes where it stopped");
  std::string run_suite;
  gs::SuiteRunOptions run_options;
  std::string run_shard;
  bool run_quiet = false;
  run->add_option("SUITE", run_suite, "Suite file (YAML, docs/suites.md)")->required();
  run->add_option("--out", run_options.out, "Run folder (created or resumed)")
      ->required()
      ->check(kNonEmptyPath);
  run->add_option("--jobs", run_options.jobs,
                  "Threads (0: all cores; the results never depend on it)")
      ->capture_default_str()
      ->check(kThreads);
  run->add_flag(
      "--quiet", run_quiet,
      "No progress bars, even on a terminal (in a log or pipe there are none unless --progress)");
  run->add_option("--shard", run_shard,
                  "Render and estimate only shard INDEX/COUNT (0 <= INDEX < COUNT) of the frames "
                  "(frame k of the suite goes to shard k mod COUNT); combine the shards' folders "
                  "with `glassbench merge`. `auto`: a Slurm job array task's (SLURM_ARRAY_TASK_ID "
                  "of SLURM_ARRAY_TASK_COUNT); `auto/N`: a Kubernetes Indexed Job's "
                  "(JOB_COMPLETION_INDEX of N); docs/scale-out.md");
  run->add_option("--baseline", run_options.baseline,
                  "results.json of an earlier run: a value worse than the baseline's beyond its "
                  "95 % interval is a regression (exit 1)");
  run->add_option("--junit", run_options.junit, "JUnit XML file to write (default OUT/junit.xml)");

  CLI::App* merge = app.add_subcommand(
      "merge",
      "Combine the run folders of a suite's shards (`run --shard i/N`, every i once) into one "
      "run folder, then evaluate, report and check it as `run` would");
  std::string merge_suite;
  std::vector<std::string> merge_dirs;
  gs::SuiteRunOptions merge_options;
  bool merge_quiet = false;
  merge->add_option("SUITE", merge_suite, "Suite file the shards ran")->required();
  merge->add_option("SHARDS", merge_dirs, "The shards' run folders")->required();
  merge
      ->add_option("--out", merge_options.out,
                   "Run folder to write (a new folder or an earlier merge's, not a shard's)")
      ->required()
      ->check(kNonEmptyPath);
  merge->add_option("--jobs", merge_options.jobs, "Threads (0: all cores)")
      ->capture_default_str()
      ->check(kThreads);
  merge->add_flag("--quiet", merge_quiet, "No progress bars");
  merge->add_option("--baseline", merge_options.baseline, "As for `run`");
  merge->add_option("--junit", merge_options.junit, "As for `run`");

  // ---- models ----
  CLI::App* models =
      app.add_subcommand("models", "The built-in object library (procedural glassware and boxes)");
  models->require_subcommand(1);
  CLI::App* models_list =
      models->add_subcommand("list", "List the library objects with id, paper, class, diameter");
  CLI::App* models_export = models->add_subcommand(
      "export",
      "Write library objects as a BOP models folder: DIR/models/obj_XXXXXX.ply (mm), "
      "models_info.json, "
      "models_glassbench.json (materials), DIR/models_eval/ (the eval meshes: the evaluation "
      "points with faces, and their models_info.json)");
  std::string export_dir;
  std::vector<std::string> export_names;
  models_export->add_option("DIR", export_dir, "Output folder (created if needed)")
      ->required()
      ->check(kNonEmptyPath);
  models_export->add_option("NAMES", export_names,
                            "Objects to export (default: all; see `glassbench models list`)");

  CLI::App* models_capture = models->add_subcommand(
      "capture",
      "Scan library objects as KinectFusion would (issue 20): each painted opaque, its depth seen "
      "by the sensor from a ring of views, fused in a TSDF, meshed by marching tetrahedra; "
      "writes DIR/models (BOP) and prints the scan's error against the exact mesh. Suites train "
      "on such scans with estimate.captured_models (docs/suites.md)");
  gs::ModelsCaptureOptions capture_options;
  std::string capture_base = "open";
  double capture_voxel_mm = 1e3 * capture_options.capture.voxel_size;
  models_capture->add_option("NAMES", capture_options.names, "Library objects to capture")
      ->required();
  models_capture->add_option("--out", capture_options.out, "Output folder (created if needed)")
      ->required()
      ->check(kNonEmptyPath);
  models_capture->add_option("--sensor", capture_options.sensor, "Sensor preset that scans")
      ->capture_default_str();
  models_capture->add_option("--voxel-mm", capture_voxel_mm, "TSDF voxel edge, mm")
      ->capture_default_str();
  models_capture
      ->add_option("--truncation-voxels", capture_options.capture.truncation_voxels,
                   "TSDF truncation distance, voxels")
      ->capture_default_str();
  models_capture->add_option("--views", capture_options.capture.views, "Views on the ring")
      ->capture_default_str();
  models_capture
      ->add_option("--elevation-deg", capture_options.capture.elevation_deg,
                   "Elevation of the ring (the second ring of --base closed below)")
      ->capture_default_str();
  models_capture
      ->add_option("--distance-m", capture_options.capture.distance,
                   "Camera distance from the object's centre, m")
      ->capture_default_str();
  models_capture
      ->add_option("--scale-error", capture_options.capture.scale_error,
                   "Relative scale error of the scan about the base point (0.03 = 3 %)")
      ->capture_default_str();
  models_capture
      ->add_option("--base", capture_base,
                   "open (bottom never seen, missing), closed (a second ring from below) "
                   "or stand (on the table: the table under it merged in)")
      ->capture_default_str();
  models_capture
      ->add_option("--points", capture_options.capture.points,
                   "0: the scan's mesh; N: the scan resampled into N evenly spaced points with "
                   "normals, no faces (papers/000's models: about 1,080 points, the WG sample's "
                   "trainObject_*.ply)")
      ->capture_default_str();
  models_capture->add_option("--seed", capture_options.capture.seed, "Seed of the depth noise")
      ->capture_default_str();
  models_capture->add_option("--jobs", capture_options.capture.threads, "Threads (0 = all cores)")
      ->capture_default_str();

  // ---- inspect ----
  CLI::App* inspect =
      app.add_subcommand("inspect",
                         "Summarise a BOP dataset: scenes, images, objects, instances, valid-depth "
                         "fraction per image; "
                         "reads every file it lists and reports the first malformed one");
  std::string inspect_root;
  gs::InspectOptions inspect_options;
  bool inspect_json = false;
  inspect->add_option("DATASET", inspect_root, "Dataset root (the folder holding camera.json)")
      ->required();
  inspect->add_option("--split", inspect_options.split, "Split folder to read")
      ->capture_default_str();
  inspect->add_flag("--all-images", inspect_options.all_images,
                    "List every annotated image, also those without image files");
  inspect->add_flag("--json", inspect_json, "Print the summary as JSON (machine-readable)");
  inspect->add_flag("--frame-statistics", inspect_options.frame_statistics,
                    "Measure each image as docs/realism.md calibrates the sensor presets: RGB "
                    "flat-patch noise (DN), step-edge 10-90 % and 25-75 % rise (px) and largest "
                    "one-pixel step, Canny 50/150 density; depth invalid fraction and hole-size "
                    "histogram outside depth_ignore/; the registration mask's band widths. The "
                    "same numbers on a real capture (`import`) and a render");
  inspect
      ->add_option("--edge-baselines", inspect_options.edge_baselines,
                   "With --frame-statistics: also the holes beside depth jumps against the "
                   "geometry's, for these baselines B_S,B_P in metres: the projector's and the "
                   "depth camera's offsets from the image's camera along x (a Kinect v1's "
                   "registered depth: 0.05,0.025; its IR image: 0.075,0). Prints, per image, the "
                   "median px lost beyond the projector's shadow and beyond the registration's "
                   "disocclusion")
      ->expected(2)
      ->delimiter(',')
      ->needs("--frame-statistics");
  inspect
      ->add_option("--completed-depth", inspect_options.completed_depth,
                   "A folder of an external method's completed depth maps, named as the "
                   "split's depth files (SCENE/depth/IM.png at the image's depth_scale): "
                   "scored with the depth-completion metrics (RMSE, MAE, REL, delta < 1.05 / "
                   "1.10 / 1.25) beside the raw depth on the transparent pixels with ideal "
                   "depth")
      ->check(CLI::ExistingDirectory);

  // ---- evaluate ----
  CLI::App* evaluate = app.add_subcommand(
      "evaluate",
      "Compute the pose errors of BOP results files against a dataset's ground truth and models "
      "(no images needed) and save them as an evaluation folder: evaluation.json, gt.csv, "
      "errors.csv "
      "(one row per estimate and ground-truth instance, every metric), estimates/, extras/ (the "
      "methods' material labels, fitness values and stage times from the side files)");
  gs::EvaluateCommandOptions evaluate_options;
  std::string evaluate_suite;
  evaluate->add_option("SUITE", evaluate_suite,
                       "A suite file: evaluate the suite's run folder --out (then --dataset and "
                       "--results are not given) and check its expectations");
  evaluate->add_option("--dataset", evaluate_options.dataset,
                       "BOP dataset root (the folder holding camera.json)");
  evaluate->add_option("--split", evaluate_options.split, "Split folder of the dataset")
      ->capture_default_str();
  evaluate->add_option(
      "--results", evaluate_options.results,
      "BOP results CSV files (scene_id,im_id,obj_id,score,R,t,time), one per method, named "
      "METHOD_DATASET-SPLIT.csv. Optional side files beside each are read when present: "
      "METHOD_DATASET-SPLIT.labels.csv (scene_id,im_id,obj_id,material_class[,fitness_mm]; "
      "class opaque, transparent or partly_transparent; applies to every estimate of that "
      "object in that image) and METHOD_DATASET-SPLIT.stages.csv "
      "(scene_id,im_id,stage,seconds; any number of stages per image); see docs/reports.md");
  evaluate
      ->add_option("--out", evaluate_options.out,
                   "Evaluation folder to write (suite: the run folder)")
      ->required()
      ->check(kNonEmptyPath);
  evaluate
      ->add_option("--metrics", evaluate_options.metrics,
                   "The errors to compute: all, bop19 (mssd, mspd, vsd) or a comma-separated list "
                   "of add, adds, adds_rotation, mssd, mspd, vsd (te, re and the up-axis angle "
                   "always). The others are NaN in errors.csv, evaluation.json names the computed "
                   "ones, and the report leaves out the sections that need the others")
      ->capture_default_str();
  AddJobsOption(evaluate, &evaluate_options.threads,
                "Threads (0: all cores; results never depend on it)");

  // ---- report ----
  CLI::App* report = app.add_subcommand(
      "report",
      "Write the tables and plots of an evaluation folder: BOP19/BOP24 scores, papers/000 pose "
      "accuracy and recognition, papers/002 ADD-S accuracy curves, papers/004 detection table, "
      "timing, per-factor success, example overlays");
  gs::ReportCommandOptions report_options;
  report
      ->add_option("EVALUATION", report_options.evaluation,
                   "Evaluation folder written by `glassbench evaluate`, or a suite file (then "
                   "--out is the suite's run folder)")
      ->required();
  report
      ->add_option("--format", report_options.formats, "Comma-separated: md, tex, csv, json, html")
      ->capture_default_str();
  report
      ->add_option("--out", report_options.out,
                   "Report folder (default: EVALUATION/report; suite: the run folder)")
      ->check(kNonEmptyPath);
  report->add_option(
      "--reference", report_options.references,
      "Published tables to print beside ours, e.g. papers/000/fig8 (see reports/references/)");
  report->add_option("--overlays", report_options.overlays, "Example overlay figures (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

  // ---- oracle ----
  CLI::App* oracle = app.add_subcommand(
      "oracle",
      "Write a dataset's ground truth as a BOP results file: an explicit oracle that must score "
      "perfectly (a check of an evaluation setup), optionally with seeded translation noise");
  gs::OracleCommandOptions oracle_options;
  oracle->add_option("--dataset", oracle_options.dataset, "BOP dataset root")->required();
  oracle->add_option("--split", oracle_options.split, "Split folder")->capture_default_str();
  oracle
      ->add_option("--out", oracle_options.out,
                   "Results CSV to write (name it oracle_DATASET-SPLIT.csv)")
      ->required()
      ->check(kNonEmptyPath);
  oracle
      ->add_option("--noise", oracle_options.noise_m, "Gaussian translation noise per axis, metres")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  oracle->add_option("--seed", oracle_options.seed, "Seed of the noise")
      ->capture_default_str()
      ->check(kUnsigned64);

  // ---- render ----
  CLI::App* render = app.add_subcommand(
      "render",
      "Render a scene file (docs/simulator.md) as a BOP dataset: RGB, sensor depth, masks, ideal "
      "depth, normals, material classes, fail reasons and scene_meta.json. Into a folder that "
      "holds frames of the same scene, settings and program it renders only the missing ones (an "
      "interrupted or shorter render resumes); otherwise the scene folder is rendered afresh");
  gs::RenderCommandOptions render_options;
  std::string render_adaptive;  // --adaptive on|off
  std::uint64_t render_seed = 0;
  render
      ->add_option("SCENE", render_options.scene_file,
                   "Scene file (YAML, docs/simulator.md), or a suite file: then its scenes into "
                   "the run folder --out, with the suite's settings (only --jobs, --quiet "
                   "and --shard apply)")
      ->required();
  render
      ->add_option("--out", render_options.out,
                   "Dataset root to write (created or extended; suite: the run folder)")
      ->required()
      ->check(kNonEmptyPath);
  render->add_option("--frames", render_options.frames, "Frames to render (0: the scene's)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  CLI::Option* render_seed_option =
      render->add_option("--seed", render_seed, "Root seed (default: the scene's)")
          ->check(kUnsigned64);
  AddJobsOption(render, &render_options.scene.threads,
                "Threads (0: all cores; files never depend on it)");
  render
      ->add_option("--scene-id", render_options.scene.scene_id, "BOP scene id of the output folder")
      ->capture_default_str()
      ->check(CLI::Range(0, 999999));
  render
      ->add_option("--spp", render_options.scene.samples_per_pixel,
                   "RGB samples per pixel (stratified; depth and ground truth take one ray each)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  render
      ->add_option("--area-light-rays", render_options.scene.area_light_rays,
                   "Shadow rays to each area light per RGB sample on the surfaces the camera sees "
                   "(1: one per sample, the samples of a pixel taking turns over the light's "
                   "strata; 0: the light's own sample count on every sample, 4 for the presets: "
                   "smoother soft shadows, slower)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  render_adaptive = "off";
  render
      ->add_option("--adaptive", render_adaptive,
                   "Adaptive RGB sampling: on takes one sample per pixel first and the other "
                   "--spp - 1 only at edges and contrasts of at least --adaptive-threshold "
                   "levels (docs/simulator.md, Speed); off takes every sample on every pixel")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  render
      ->add_option("--adaptive-threshold", render_options.scene.adaptive_threshold,
                   "8-bit levels of neighbour contrast from which a pixel takes all its samples "
                   "(0: every pixel)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 255.0));
  std::string render_shadow_rays = "refracted";
  render
      ->add_option("--shadow-rays", render_shadow_rays,
                   "Shadow rays through glass: refracted (the light's path traced back through "
                   "each interface; it arrives only where that path still reaches the light) or "
                   "straight (through the glass unbent, Fresnel and Beer only: the images before "
                   "issue 21; docs/pathtrace.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"refracted", "straight"}));
  render->add_flag("--preview", render_options.scene.preview,
                   "Write a contact sheet per frame into OUT/preview/");
  bool render_quiet = false;
  render->add_flag("--quiet", render_quiet, "No progress bar");
  std::string render_shard;
  render->add_option("--shard", render_shard,
                     "Suite files only: render shard INDEX/COUNT of the frames (see `run`)");

  // ---- scene ----
  CLI::App* scene = app.add_subcommand("scene", "Scene files: export them for other renderers");
  scene->require_subcommand(1);
  CLI::App* scene_export = scene->add_subcommand(
      "export-gltf",
      "Write one frame of a scene file as a glTF 2.0 scene that Blender imports and Cycles "
      "renders (docs/pathtrace.md): the table and wall with their textures baked to PNG, the "
      "objects at their poses (glass: KHR_materials_transmission, _ior, _volume), area lights as "
      "emissive quads (KHR_materials_emissive_strength = radiance), point lights "
      "(KHR_lights_punctual, candela = 683 x W/sr), the RGB camera (yfov, aspect; exact fx, fy, "
      "cx, cy in its extras) and the environment in the scene's extras. The file is y-up (glTF); "
      "scripts/pathtrace_check.py renders it");
  gs::SceneExportOptions scene_export_options;
  std::uint64_t scene_export_seed = 0;
  scene_export
      ->add_option("SCENE", scene_export_options.scene_file, "Scene file (YAML, docs/simulator.md)")
      ->required();
  scene_export->add_option("OUT", scene_export_options.out, "The .gltf or .glb file to write")
      ->required()
      ->check(kNonEmptyPath);
  scene_export->add_option("--frame", scene_export_options.frame, "Which frame of the scene")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  CLI::Option* scene_export_seed_option =
      scene_export->add_option("--seed", scene_export_seed, "Root seed (default: the scene's)")
          ->check(kUnsigned64);
  scene_export
      ->add_option("--texels-per-m", scene_export_options.texels_per_m,
                   "Resolution of the baked table and wall textures")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 10000.0));
  scene_export
      ->add_option("--exposure", scene_export_options.exposure,
                   "Linear radiance that maps to white, recorded for the comparison")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  // ---- estimate ----
  CLI::App* estimate = app.add_subcommand(
      "estimate",
      "Run a pose-estimation variant (see `glassbench list variants`) over every image of a BOP "
      "dataset: writes BOP results (per-image wall time) and a .stages.csv side file with the "
      "per-stage times, optionally overlay PNGs of what the method found");
  gs::EstimateCommandOptions estimate_options;
  std::string estimate_suite;
  estimate->add_option("SUITE", estimate_suite,
                       "A suite file: estimate every variant of the suite in its run folder --out "
                       "(rendered before; --dataset, --split, --variant, --models, --overlays and "
                       "--every-model are then the suite's and not given)");
  estimate->add_option("--dataset", estimate_options.dataset, "BOP dataset root");
  std::string estimate_shard;
  estimate->add_option("--shard", estimate_shard,
                       "Suite files only: estimate shard INDEX/COUNT of the frames (see `run`)");
  estimate->add_option("--split", estimate_options.split, "Split folder")->capture_default_str();
  estimate->add_option("--variant", estimate_options.variant, "Variant name")
      ->capture_default_str();
  estimate->add_option("--models", estimate_options.models,
                       "Models to train and look for, by name or obj_id (default: all of the "
                       "dataset's models/)");
  estimate->add_option("--models-root", estimate_options.models_root,
                       "Train on the models of this BOP models folder's root (ROOT/models, e.g. "
                       "`glassbench models capture --out ROOT`) instead of the dataset's; the "
                       "evaluation still uses the dataset's");
  estimate
      ->add_option("--out", estimate_options.out,
                   "Results CSV to write (name it VARIANT_DATASET-SPLIT.csv, '/' in the variant "
                   "replaced, e.g. lysenkov2012-no-plane_sim-test.csv); suite: the run folder")
      ->required()
      ->check(kNonEmptyPath);
  estimate->add_option("--overlays", estimate_options.overlays,
                       "Folder for one overlay PNG per image (the method's contours, points and "
                       "labels drawn on the RGB image)");
  estimate->add_option("--set", estimate_options.set,
                       "An option of the variant's method, NAME=VALUE (repeatable; see `glassbench "
                       "list options METHOD`), e.g. --set lysenkov2012.max_cost_px=8");
  AddJobsOption(estimate, &estimate_options.threads,
                "Threads (0: all cores; the results never depend on it)");
  estimate->add_flag("--every-model", estimate_options.every_model,
                     "Write every model's fit of each kept segment, not only the recognised one "
                     "(scores keep the recognised first: pose accuracy per model and recognition "
                     "from one run)");
  bool estimate_quiet = false;
  estimate->add_flag("--quiet", estimate_quiet, "No progress bar");

  // ---- import ----
  std::string import_formats_help;
  for (const auto& [name, help] : gs::ImportFormats())
    import_formats_help += "\n  " + name + ": " + help;
  CLI::App* import = app.add_subcommand(
      "import",
      "Convert a real capture to a BOP dataset every command reads (no ground-truth poses unless "
      "the format has them; pixels the sensor leaves without depth for reasons outside the scene "
      "go to depth_ignore/). Formats:" +
          import_formats_help);
  gs::ImportCommandOptions import_options;
  import->add_option("FORMAT", import_options.format, "The capture's format (see above)")
      ->required();
  import->add_option("SOURCE", import_options.source, "The capture's folder")->required();
  import->add_option("--out", import_options.out, "A new dataset folder")
      ->required()
      ->check(kNonEmptyPath);
  import->add_option("--sensor", import_options.sensor,
                     "The sensor name for scene_meta.json (default: the format's, see above)");

  // ---- list ----
  CLI::App* list = app.add_subcommand("list", "List what the program knows");
  list->require_subcommand(1);
  CLI::App* list_variants =
      list->add_subcommand("variants", "The pose-estimation variants, one per line");
  CLI::App* list_options = list->add_subcommand(
      "options",
      "Every method's options (full name, type, range, default, help), what it reads and what "
      "each variant sets");
  std::string list_options_method;
  list_options->add_option("METHOD", list_options_method, "Only this method (e.g. lysenkov2012)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  const bool show_progress = force_progress || ::isatty(STDERR_FILENO) != 0;
  for (const CLI::App* sub : {render, estimate, evaluate}) {
    if (*sub) WarnDeprecatedThreads(*sub, std::cerr);
  }
  try {
    // Every command's output folder (or file) is checked for links that would lead its writes out.
    const std::vector<std::pair<const CLI::App*, std::filesystem::path>> outputs = {
        {models_export, export_dir},      {models_capture, capture_options.out},
        {run, run_options.out},           {merge, merge_options.out},
        {evaluate, evaluate_options.out}, {report, report_options.out},
        {oracle, oracle_options.out},     {render, render_options.out},
        {estimate, estimate_options.out}, {import, import_options.out}};
    for (const auto& [sub, out] : outputs)
      if (*sub && !out.empty()) glassbench::datasets::RefuseLinksInside(out);
    if (*models_list) return gs::ModelsList(std::cout);
    if (*models_export) return gs::ModelsExport(export_dir, export_names, std::cout);
    if (*scene_export) {
      if (*scene_export_seed_option) scene_export_options.seed = scene_export_seed;
      return gs::SceneExportGltfCommand(scene_export_options, std::cout);
    }
    if (*models_capture) {
      capture_options.capture.voxel_size = 1e-3 * capture_voxel_mm;
      capture_options.capture.base = glassbench::sim::ParseCaptureBase(capture_base);
      return gs::ModelsCapture(capture_options, std::cout);
    }
    if (*inspect) return gs::Inspect(inspect_root, inspect_options, inspect_json, std::cout);
    // A stage of a suite alone: `render|estimate|evaluate|report SUITE --out RUN`.
    const auto suite_stage = [&](const std::string& file, gs::SuiteStage stage,
                                 const std::filesystem::path& out, int jobs, bool quiet,
                                 const std::string& shard) {
      gs::SuiteRunOptions o;
      o.out = out;
      o.jobs = jobs;
      o.progress = !quiet && show_progress;
      o.stages = {stage};
      if (!shard.empty()) o.shard = gs::ParseShard(shard);
      return gs::RunSuite(gs::LoadSuiteFile(file), o, std::cout, std::cerr);
    };
    if (*validate) return gs::ValidateSuite(gs::LoadSuiteFile(validate_suite), std::cout);
    if (*run) {
      run_options.progress = !run_quiet && show_progress;
      if (!run_shard.empty()) run_options.shard = gs::ParseShard(run_shard);
      return gs::RunSuite(gs::LoadSuiteFile(run_suite), run_options, std::cout, std::cerr);
    }
    if (*merge) {
      merge_options.progress = !merge_quiet && show_progress;
      std::vector<std::filesystem::path> dirs(merge_dirs.begin(), merge_dirs.end());
      return gs::MergeShards(gs::LoadSuiteFile(merge_suite), dirs, merge_options, std::cout,
                             std::cerr);
    }
    if (*evaluate) {
      if (!evaluate_suite.empty()) {
        RejectWithSuite(*evaluate, {"--dataset", "--split", "--results", "--metrics"},
                        "--results and --dataset");
        return suite_stage(evaluate_suite, gs::SuiteStage::kEvaluate, evaluate_options.out,
                           evaluate_options.threads, false, "");
      }
      if (evaluate_options.dataset.empty())
        throw glassbench::Error("--dataset", "required (or give a suite file)");
      return gs::EvaluateCommand(evaluate_options, std::cout);
    }
    if (*report) {
      if (std::filesystem::is_regular_file(report_options.evaluation) &&
          gs::IsSuiteFile(report_options.evaluation)) {
        RejectWithSuite(*report, {"--format", "--reference", "--overlays"}, "an evaluation folder");
        if (report_options.out.empty())
          throw glassbench::Error("--out", "required with a suite file (the run folder)");
        return suite_stage(report_options.evaluation.string(), gs::SuiteStage::kReport,
                           report_options.out, 0, false, "");
      }
      return gs::ReportCommand(report_options, std::cout);
    }
    if (*oracle) return gs::OracleCommand(oracle_options, std::cout);
    if (*estimate) {
      if (!estimate_suite.empty()) {
        RejectWithSuite(*estimate,
                        {"--dataset", "--split", "--variant", "--models", "--overlays",
                         "--every-model", "--set"},
                        "--dataset");
        return suite_stage(estimate_suite, gs::SuiteStage::kEstimate, estimate_options.out,
                           estimate_options.threads, estimate_quiet, estimate_shard);
      }
      RejectShardWithoutSuite(*estimate);
      if (estimate_options.dataset.empty())
        throw glassbench::Error("--dataset", "required (or give a suite file)");
      estimate_options.progress = !estimate_quiet && show_progress;
      return gs::EstimateCommand(estimate_options, std::cout, std::cerr);
    }
    if (*import) return gs::ImportCommand(import_options, std::cout);
    if (*list_variants) return gs::ListVariantsCommand(std::cout);
    if (*list_options) return gs::ListOptionsCommand(list_options_method, std::cout);
    if (*render) {
      if (gs::IsSuiteFile(render_options.scene_file)) {
        RejectWithSuite(*render,
                        {"--frames", "--seed", "--scene-id", "--spp", "--area-light-rays",
                         "--adaptive", "--adaptive-threshold", "--shadow-rays", "--preview"},
                        "a scene file");
        return suite_stage(render_options.scene_file.string(), gs::SuiteStage::kRender,
                           render_options.out, render_options.scene.threads, render_quiet,
                           render_shard);
      }
      RejectShardWithoutSuite(*render);
      render_options.scene.progress = !render_quiet && show_progress;
      render_options.scene.adaptive = render_adaptive == "on";
      render_options.scene.refracted_shadow_rays = render_shadow_rays == "refracted";
      if (*render_seed_option) render_options.seed = render_seed;
      return gs::RenderCommand(render_options, std::cout, std::cerr);
    }
  } catch (const glassbench::Error& e) {
    std::cerr << "glassbench: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    // "filesystem error: cannot create directories: Permission denied [P]" -> "P: cannot ...".
    std::string text = e.what();
    const std::string prefix = "filesystem error: ";
    if (text.rfind(prefix, 0) == 0) text = text.substr(prefix.size());
    const std::size_t paths = text.find(" [");
    if (paths != std::string::npos) text = text.substr(0, paths);
    std::cerr << "glassbench: error: " << e.path1().string() << ": " << text << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "glassbench: internal error: out of memory\n";
    return kExitInternalError;
  } catch (const std::exception& e) {
    // Bad input throws glassbench::Error, which names the file: anything else escaping here is a
    // library's exception glassbench did not turn into one, a bug to report.
    std::cerr << "glassbench: internal error: " << e.what()
              << " (a bug: please report it with the command line)\n";
    return kExitInternalError;
  }
  return kExitBadInput;
}

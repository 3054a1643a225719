#pragma once
// The glassbench commands as plain functions (the CLI in main.cc only parses arguments and calls
// these), so tests run them without a process. Each returns the exit code of DESIGN.md: 0 pass, 1
// an expectation failed, 2 bad input; bad input inside throws glassbench::Error, which main.cc
// prints and turns into 2.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/depth_statistics.h"
#include "glassbench/datasets/frame_statistics.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/engine/pose_estimator.h"
#include "glassbench/engine/registry.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/report_writers.h"
#include "glassbench/reports/standard_report.h"
#include "glassbench/simulator/captured_model.h"

namespace glassbench::scenarios {

// `glassbench models list`: one line per library object (id, name, paper, class, diameter,
// description).
int ModelsList(std::ostream& out);

// `glassbench models export DIR [NAMES...]`: the named library objects (all when none is named) as
// a BOP models folder DIR/models (+ DIR/models_eval). Unknown names are an Error before anything is
// written.
int ModelsExport(const std::filesystem::path& dir, const std::vector<std::string>& names,
                 std::ostream& out);

// `glassbench models capture NAMES --out DIR`: the named library objects captured as
// simulator/captured_model.h scans them (painted, a ring of `sensor` depth views, TSDF, marching
// tetrahedra) written as a BOP models folder DIR/models (+ DIR/models_eval, the captured meshes'
// own points), and per object the scan's error against the exact mesh: the distance of the
// captured vertices to the exact surface and of the exact surface to the captured one (mean, 95th
// percentile) and the share of the exact surface within two voxels of the capture.
struct ModelsCaptureOptions {
  std::vector<std::string> names;  // library objects (at least one)
  std::filesystem::path out;
  std::string sensor = "kinect_v1";  // a sensor preset (sim::MakeSensorPreset)
  sim::CaptureOptions capture;
};
int ModelsCapture(const ModelsCaptureOptions& options, std::ostream& out);

// What `glassbench inspect` finds in a dataset.
struct ImageSummary {
  int im_id = 0;
  int instances = 0;
  std::vector<int> obj_ids;  // sorted, unique
  bool has_rgb = false;
  bool has_depth = false;
  double valid_depth_fraction = -1.0;  // pixels with depth > 0; -1 when the image has no depth file
  // The statistic SENSORS.md gives for real D435 frames, over the pixels that show a transparent
  // surface (material/ code 1) and have ideal depth (depth_gt/): glassbench datasets only; 0 pixels
  // = not computed.
  int glass_pixels = 0;
  double glass_missing_or_wrong = 0.0;  // fraction with no depth or |depth - ideal| > 1 cm
  double glass_missing = 0.0;           // fraction with no depth
  double glass_median_error_m = 0.0;    // median |depth - ideal| where depth exists
  double glass_behind = 0.0;  // fraction of those where depth > ideal (background seen through)
  // The depth-completion metrics where depth exists (DepthErrorStatistic: rmse_m, mae_m, rel,
  // delta_105, delta_110, delta_125).
  datasets::DepthErrorStatistic glass_statistic;
  // The same metrics of an external method's completed depth (InspectOptions::completed_depth) on
  // the same pixels; pixels == 0 when not asked for.
  datasets::DepthErrorStatistic completed_statistic;
  std::string role;                                // scene_meta.json image_roles ("" when none)
  std::optional<Eigen::Vector3d> camera_in_world;  // the camera centre, from cam_R_w2c / cam_t_w2c
  // datasets/frame_statistics.h's statistics of the image (InspectOptions::frame_statistics): the
  // same function measures a real capture and a render, so a sensor knob is set from the one and
  // checked on the other (docs/realism.md). Absent when not asked for or the file is missing.
  std::optional<datasets::RgbFrameStatistics> rgb_statistics;
  std::optional<datasets::DepthHoleStatistics> depth_holes;          // outside depth_ignore/
  std::optional<datasets::RegistrationMaskStatistics> registration;  // when depth_ignore/ exists
  std::optional<datasets::DepthEdgeRunStatistics>
      depth_edges;  // with InspectOptions::edge_baselines
};
struct SceneSummary {
  int scene_id = 0;
  int images = 0;             // listed in scene_camera.json
  int images_with_files = 0;  // with an RGB or depth file
  int instances = 0;
  std::string sensor;  // from scene_meta.json, if any
  // The camera path of a glassbench scene, e.g. "burst x3 (detect), views x2 (locate)"; "" when
  // scene_meta.json has none (the default hemisphere, or not a glassbench dataset).
  std::string camera_path;
  std::vector<ImageSummary> image_summaries;  // images with files, or all images when `all_images`
};
struct ModelSummary {
  std::string name;
  std::string material_class;
  double diameter_m = 0.0;
  int vertices = 0, faces = 0, eval_points = 0;
};
struct DatasetSummary {
  std::filesystem::path root;
  std::string split;
  bool models_only = false;  // a models folder without camera.json (`models export`)
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0, depth_scale = 1.0;
  std::map<int, ModelSummary> models;  // models_info.json (+ the PLY files when load_models)
  std::map<int, int> instances_per_object;
  int images = 0, images_with_files = 0, instances = 0;
  int test_targets = -1;  // -1 when no test_targets_bop19.json
  std::vector<SceneSummary> scenes;
  struct Split {
    std::string name;  // a folder of ROOT with scene folders: test, train, val, ...
    int scenes = 0, images = 0;
  };
  std::vector<Split> splits;  // every split of the dataset, the inspected one included
  // Over every image's transparent pixels with ideal depth together (pixels == 0: none): the raw
  // sensor depth and, when asked for, the completed depth.
  datasets::DepthErrorStatistic glass_pooled, completed_pooled;
  bool has_completed = false;  // completed_depth was given
};

struct InspectOptions {
  std::string split = "test";
  bool all_images = false;  // list every annotated image, not only those with image files
  bool load_models = true;  // read each model's PLY (proves the models load)
  // A folder of an external method's completed depth maps named as the split's depth files
  // (SCENE/depth/IM.png, 16-bit PNG at the image's depth_scale of scene_camera.json), scored with
  // the depth-completion metrics beside the raw sensor depth on the transparent pixels with ideal
  // depth; empty: none. Every image with a depth file needs one (Error naming it otherwise).
  std::filesystem::path completed_depth;
  // Measure each image's RGB and depth statistics (ImageSummary::rgb_statistics, depth_holes,
  // registration).
  bool frame_statistics = false;
  // With frame_statistics: the depth-edge runs (datasets::MeasureDepthEdgeRuns) for these two
  // baselines, metres: the projector's and the depth camera's offsets from the image's camera
  // along x (a Kinect v1's registered depth: 0.05, 0.025). Empty: not measured.
  std::vector<double> edge_baselines;
};
DatasetSummary InspectDataset(const std::filesystem::path& root,
                              const InspectOptions& options = {});
void PrintSummaryText(const DatasetSummary& summary, std::ostream& out);
void PrintSummaryJson(const DatasetSummary& summary, std::ostream& out);

// `glassbench inspect DATASET [--json] [--all-images] [--split S]`.
int Inspect(const std::filesystem::path& root, const InspectOptions& options, bool json,
            std::ostream& out);

// `glassbench evaluate --dataset D --results R.csv [R2.csv ...] --out E/`: the errors of any
// method's BOP results against the dataset's ground truth, saved as an evaluation folder
// (reports/evaluation.h). The method name is the part of the file name before the first '_' (BOP's
// METHOD_DATASET-SPLIT.csv). Beside a results file R.csv, the side files R.labels.csv (material
// class and fitness per estimate, reports::ReadMethodLabels) and R.stages.csv (per-stage times,
// datasets::ReadStageTimes) are read when they exist.
struct EvaluateCommandOptions {
  std::filesystem::path dataset;
  std::string split = "test";
  std::vector<std::filesystem::path> results;
  std::filesystem::path out;
  int threads = 0;
  // The errors to compute (reports::ErrorMetricsFromList): all, bop19 or a list.
  std::string metrics = "all";
};
int EvaluateCommand(const EvaluateCommandOptions& options, std::ostream& out);
// The core of `evaluate` and of a suite's evaluate stage. ReadMethodResults reads a results file
// (checked against the dataset's images and obj_ids) with its side files, ReadSideFiles only the
// side files beside `results` (into `m`, whose estimates are given); a line per file to `out`
// unless it is null.
reports::MethodResults ReadMethodResults(const datasets::BopDataset& dataset,
                                         const std::filesystem::path& results,
                                         const std::string& name, std::ostream* out);
void ReadSideFiles(const datasets::BopDataset& dataset, const std::filesystem::path& results,
                   reports::MethodResults* m, std::ostream* out);
// Every error of `methods` against the dataset's ground truth (reports::Evaluate), saved in
// `out_dir`.
reports::EvaluationData EvaluateMethods(const datasets::AnnotatedDataset& dataset,
                                        const std::vector<reports::MethodResults>& methods,
                                        int threads, const std::filesystem::path& out_dir,
                                        const reports::ErrorMetrics& metrics = {});
// The method name BOP results file names carry: "lysenkov2012_glass-test.csv" -> "lysenkov2012".
std::string MethodNameFromResultsFile(const std::filesystem::path& path);
// The side file of kind `kind` ("labels", "stages") of a results file: "A_lmo-test.csv" ->
// "A_lmo-test.labels.csv".
std::filesystem::path SideFileOf(const std::filesystem::path& results, const std::string& kind);

// `glassbench oracle --dataset D --out R.csv`: the dataset's ground truth written as a BOP results
// file (score 1, time -1), an explicit oracle for checking an evaluation setup (it must score
// perfectly) and for upper bounds; with noise_m > 0 every translation is perturbed by a seeded
// Gaussian of that standard deviation per axis (a calibration of the metrics, named as such).
struct OracleCommandOptions {
  std::filesystem::path dataset;
  std::string split = "test";
  std::filesystem::path out;
  double noise_m = 0.0;
  std::uint64_t seed = 0;
};
int OracleCommand(const OracleCommandOptions& options, std::ostream& out);

// `glassbench import FORMAT SOURCE --out DATASET`: a real capture converted to a BOP dataset that
// every command reads (scene 1; no ground-truth poses unless the format has them). Formats:
//   wg   the wg-perception/transparent_objects sample layout (papers/000's authors): image.png,
//        depth.xml.gz (FileStorage depth_image, metres, NaN = none), camera.yml (camera.K, width,
//        height), registrationMask.png (-> depth_ignore/), trainObject_N.ply (-> models, named by
//        their stems).
//   cleargrasp  ClearGrasp's real test sets: raw depth, the opaque replicas' depth as depth_gt/,
//        the masks as material/, im_id = the frame number.
struct ImportCommandOptions {
  std::string format;
  std::filesystem::path source;
  std::filesystem::path out;
  std::string sensor;  // scene_meta.json's sensor; empty: the format's (ImportFormats)
};
int ImportCommand(const ImportCommandOptions& options, std::ostream& out);
// The formats ImportCommand knows, with a line of help each.
std::vector<std::pair<std::string, std::string>> ImportFormats();

// `glassbench report E/ --format md,tex,csv,json,html [--out DIR] [--reference ID ...]`.
struct ReportCommandOptions {
  std::filesystem::path evaluation;
  std::string formats = "md,tex,csv,json,html";
  std::filesystem::path out;  // default: E/report
  std::vector<std::string>
      references;    // published tables to print beside ours, e.g. papers/000/fig8
  int overlays = 4;  // overlay figures (needs the dataset's RGB images)
  std::string title = "glassbench evaluation";
  std::vector<std::string> sections;  // StandardReportOptions::sections; empty = all
};
int ReportCommand(const ReportCommandOptions& options, std::ostream& out);
// The core of `report` and of a suite's report stage: the standard report of `data` in `formats`
// to `dir`, and one line saying so to `out`.
void WriteStandardReport(const reports::EvaluationData& data,
                         const reports::StandardReportOptions& options,
                         const std::vector<reports::ReportFormat>& formats,
                         const std::filesystem::path& dir, std::ostream& out);

// `glassbench list variants`: one line per pose-estimation variant (name, tab, description).
int ListVariantsCommand(std::ostream& out);
// `glassbench list options [METHOD]`: per method (all, or the one named) what it reads, every
// option (full name, type, range, default, help) and the options each of its variants sets.
int ListOptionsCommand(const std::string& method, std::ostream& out);

// `glassbench estimate --dataset D --variant NAME [--models M...] --out R.csv [--overlays DIR]`:
// trains the variant on the models (default: every model of the dataset) for the dataset's camera
// and estimates every image that has image files. Writes R.csv (BOP results; time = the image's
// wall seconds of Estimate, training excluded) and R.stages.csv (SideFileOf: per-image stage
// times), both atomically once all images are done; with `overlays`, one PNG per image (the
// method's debug primitives drawn on the RGB image). Images run in parallel (`threads`, 0 = all
// cores); a method that reads sequences gets one scene at a time; the files are in (scene, image)
// order whatever the thread count. Oracle variants read the ground truth they declare
// (engine::OracleNeeds) of the selected models; methods that learn from training views get the
// dataset's train split.
struct EstimateCommandOptions {
  std::filesystem::path dataset;
  std::string split = "test";
  std::string variant = "lysenkov2012";
  std::vector<std::string> models;    // library names or obj ids; empty = all of the dataset's
  std::filesystem::path models_root;  // EstimateImagesOptions::models_root (`--models-root`)
  std::filesystem::path out;
  std::filesystem::path overlays;  // empty: none
  int threads = 0;
  bool every_model = false;  // sets the method's report_every_model option (an error without one)
  std::vector<std::string> set;  // "NAME=VALUE" option settings (`--set`), after every_model
  bool progress = true;
};
int EstimateCommand(const EstimateCommandOptions& options, std::ostream& out,
                    std::ostream& progress);

// The estimates of one image.
struct ImageEstimates {
  int scene_id = 0, im_id = 0;
  double seconds = 0.0;                         // wall time of Estimate (training excluded)
  std::vector<datasets::Estimate> estimates;    // time_s = seconds
  std::vector<datasets::Detection> detections;  // pose-free findings (scene_id, im_id set)
  std::vector<datasets::StageTime> stage_times;
};
struct EstimateImagesOptions {
  std::string variant = "lysenkov2012";
  engine::MethodOptions options;    // of the variant's method; default-constructed: its defaults
  std::vector<std::string> models;  // library names or obj ids; empty = all of the dataset's
  // A BOP models folder's root (ROOT/models, ROOT/models_eval) the estimator trains on instead of
  // the dataset's, e.g. the captured models of `models capture` (each of the dataset's obj_ids
  // chosen must be in it); empty: the dataset's own models.
  std::filesystem::path models_root;
  int threads = 0;
  std::filesystem::path overlays;  // empty: none
  bool progress = true;
  std::string progress_label;  // default "estimate VARIANT"
  int batch = 0;               // images per on_batch call (checkpoints); 0 = all at once
};
// The core of `estimate`: trains the variant (once per distinct camera) and estimates `images`
// ((scene_id, im_id), in this order), each batch in parallel; `on_batch` receives every batch's
// results in image order once the batch is done. Results never depend on threads or batch.
void EstimateImages(const datasets::BopDataset& dataset,
                    const std::vector<std::pair<int, int>>& images,
                    const EstimateImagesOptions& options, std::ostream& progress,
                    const std::function<void(std::vector<ImageEstimates>)>& on_batch);
// Writes `results` (BOP results CSV) and its stages side file, atomically, in the given order.
void WriteResultsFiles(const std::filesystem::path& results,
                       const std::vector<ImageEstimates>& images);

// The overlay `estimate --overlays` writes: the result's debug primitives (contours, points, text)
// drawn on the RGB image (black when there is none).
cv::Mat DrawEstimationOverlay(const datasets::Observation& observation,
                              const engine::EstimationResult& result);

}  // namespace glassbench::scenarios

#pragma once
// Scene files (YAML) -> sim::SceneDescription, and the `glassbench render` command that turns one
// into a BOP dataset. docs/simulator.md documents every key. Every key is checked: unknown keys,
// wrong types and out-of-range values throw glassbench::Error whose message names the file, the
// line (1-based) and the key path, e.g. "scene.yaml:7: camera.distance: ...".

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/dataset_writer.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/simulator/sampler.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::scenarios {

// The obj_id of the first model from a file, in scene and suite files (library objects are 1-28).
constexpr int kFirstFileModelId = 1000;

// A scene file: the description and the models from files its `models` key names (docs/
// simulator.md; obj_ids from kFirstFileModelId), usable by name in `objects` beside the library's.
struct SceneFile {
  sim::SceneDescription description;
  std::vector<datasets::ObjectModel> models;
};
SceneFile LoadScene(const std::filesystem::path& path);
// The same from text; `file_name` is what error messages call the file (and the folder that
// relative model paths start from).
SceneFile ParseSceneFileYaml(const std::string& text, const std::string& file_name);

// A scene file of library objects only (a `models` key is an Error naming LoadScene).
sim::SceneDescription LoadSceneFile(const std::filesystem::path& path);
sim::SceneDescription ParseSceneYaml(const std::string& text, const std::string& file_name);

// The resolved scene description as a JSON object (scene_meta.json's "scene"): every option with
// its value after defaults and presets, plus the static parts of `first_frame` (lights,
// environment, table and wall with resolved texture seeds, sensor).
std::string SceneDescriptionToJson(const sim::SceneDescription& description,
                                   const sim::Scene& first_frame);

// The models of the objects `names` (each once), in obj_id order: the model of `user_models` of
// that name (a suite's models from files), else the library object.
std::vector<datasets::ObjectModel> SceneModels(
    const std::vector<std::string>& names,
    const std::vector<datasets::ObjectModel>* user_models = nullptr);
// The glass of a model file without materials of its own (`material: glass`, importers' glasses):
// a dielectric of soda-lime glass.
datasets::Material FileGlassMaterial();
// The depth PNGs' scale for depths up to `z_max_m`: 0.1 mm steps when they fit 16 bits (6.5 m),
// else 1 mm.
double DepthScaleFor(double z_max_m);
// The camera.json of a dataset of `description`'s sensor (intrinsics, DepthScaleFor(z_max)).
datasets::BopCamera DatasetCameraOf(const sim::SceneDescription& description);
// SceneDescriptionToJson with the description's first frame.
std::string ResolvedSceneJson(const sim::SceneDescription& description,
                              const std::vector<datasets::ObjectModel>* user_models = nullptr);

struct RenderSceneOptions {
  std::string split = "test";  // "train" for training views (sim::TrainingSceneOf)
  int scene_id = 1;
  int samples_per_pixel = 4;
  int area_light_rays = 1;  // RgbOptions::primary_area_light_samples (0: the light's own count)
  // RgbOptions::adaptive and adaptive_threshold (8-bit levels): off by default (the 0.92x frame
  // it buys does not pay for changing every reproduction's images; docs/simulator.md, Speed).
  bool adaptive = false;
  double adaptive_threshold = 6.0;
  // RgbOptions::refracted_shadow_rays: false for the straight shadow rays of glassbench before
  // issue 21 (docs/pathtrace.md, before/after figures).
  bool refracted_shadow_rays = true;
  int threads = 0;
  bool preview = false;
  bool progress = true;
  std::string progress_label;                  // default "render"
  std::vector<int> frames;                     // frame indices to render; empty = 0 .. frames - 1
  std::map<std::string, std::string> factors;  // scene_meta.json factors
  const std::vector<datasets::ObjectModel>* user_models = nullptr;  // see SceneModels
};
// Renders frames of `description` into the scene folder scene_id of the dataset at `root`
// (camera.json created or checked; the models folder is the caller's and must be written first:
// scene_meta.json's `render` key hashes its PLY files), each frame written before the next starts,
// and writes its scene_meta.json. Returns the number of frames rendered.
int RenderSceneFrames(const sim::SceneDescription& description, const std::filesystem::path& root,
                      const RenderSceneOptions& options, std::ostream& progress);

// `glassbench render SCENE.yaml --out DIR [--frames N] [--seed S] [--jobs T] [--preview]`.
struct RenderCommandOptions {
  std::filesystem::path scene_file;
  std::filesystem::path out;          // dataset root (created or extended)
  int frames = 0;                     // 0: the scene file's `frames`
  std::optional<std::uint64_t> seed;  // replaces the scene file's `seed`
  // scene_id (BOP scene folder OUT/test/SCENE_ID), samples_per_pixel, area_light_rays, threads
  // (0: all cores; files never depend on it), preview (contact sheets in OUT/preview/), progress;
  // its frames and user_models are the command's.
  RenderSceneOptions scene;
};
// Writes OUT/models (WriteModels), OUT/camera.json and the scene folder (DatasetWriter) with
// scene_meta.json. Frames the scene folder already holds of the same scene description, render
// settings, models and program are kept and only the missing ones rendered; any other content of
// the scene folder (and its previews) is removed first. Returns 0; bad input throws Error.
int RenderCommand(const RenderCommandOptions& options, std::ostream& out, std::ostream& progress);

}  // namespace glassbench::scenarios

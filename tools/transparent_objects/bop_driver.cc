// bop_driver: runs the transparent-object detector of Lysenkov, Eruhimov and Bradski (RSS 2012),
// as implemented by its authors in wg-perception/transparent_objects (transpod::Detector), over a
// BOP dataset and writes the BOP19 results CSV that glassbench scores as an external method.
//
//   bop_driver --dataset DATASET_ROOT --split test --models MODELS_DIR --out results.csv [--threads
//   N]
//              [--scenes 1,2] [--objects 4] [--first-images 20] [--morphology sample]
//
// glassbench's adapter (not part of its build; docs/suites.md, "The authors' implementation of
// papers/000", says how to build it against a user's build of that repository). --scenes keeps only
// those scene ids, --objects trains only those obj_ids: papers/000's Fig. 8 estimated each object's
// pose with that object's model alone, a protocol the caller states by running one scene with its
// object (scripts/authors_fig8.sh).
//
// Training: one detector holds every object of MODELS_DIR (models_info.json + obj_NNNNNN.ply, in
// millimetres; ASCII or binary PLY, read by PCL; the vertices, with their normals when the file has
// them, are the training point cloud, given to the detector in metres). Detector parameters: the
// library's defaults (glass segmentation closingIterations 12, openingIterations 6, the values
// glassbench's lysenkov2012 takes), or with --morphology sample those of the authors'
// sample/sample.cpp (closing 6, opening 10, set for its one frame).
//
// Test: for every scene SPLIT/NNNNNN and every image listed in its scene_camera.json, the driver
// reads cam_K, depth_scale, rgb/NNNNNN.png, depth/NNNNNN.png (uint16 * depth_scale = mm; 0 = no
// depth, given to the detector as NaN metres) and depth_ignore/NNNNNN.png when present (non-zero =
// no depth only because of the RGB-depth registration: the detector's registration mask; absent:
// all zero). It reads nothing else of the scene (no ground truth).
//
// Output: one row per returned pose, `scene_id,im_id,obj_id,score,R,t,time`; R row-major, t in mm,
// in the frame of the BOP model; score = 1 / (1 + error), where error is the detector's pose
// quality (lower is better), so a higher score is better; time = wall-clock seconds of that image's
// detect() call.
//
// Exit codes: 0 success; 1 runtime failure (cannot write the output, training failed); 2 bad usage
// or bad input. An image on which detect() throws is logged and gets no rows.

#include "edges_pose_refiner/detector.hpp"
#include "edges_pose_refiner/pinholeCamera.hpp"
#include "edges_pose_refiner/poseRT.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// An error in the input (bad usage, a missing or malformed file): exit code 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void Fail(const std::string& message) { throw InputError(message); }

// ---------------------------------------------------------------------------------------------------
// Command line

struct Options {
  fs::path dataset;
  std::string split = "test";
  fs::path models;
  fs::path out;
  int threads = 0;                 // 0: the libraries' defaults
  std::vector<int> scenes;         // empty: every scene of the split
  std::vector<int> objects;        // empty: every model of MODELS_DIR
  int first_images = 0;            // > 0: only the first N images of each scene (by im_id)
  bool sample_morphology = false;  // the sample's closing 6 / opening 10 instead of 12 / 6
  bool no_grabcut = false;         // the glass segmentation without its GrabCut refinement
  fs::path debug_dir;              // non-empty: each image's glass mask and initial poses there
};

constexpr const char* kUsage =
    "usage: bop_driver --dataset DATASET_ROOT [--split SPLIT] --models MODELS_DIR --out "
    "RESULTS.csv "
    "[--threads N]\n"
    "  --dataset  BOP dataset root (holds SPLIT/NNNNNN/scene_camera.json, rgb/, depth/)\n"
    "  --split    split folder (default: test)\n"
    "  --models   BOP models folder: models_info.json and obj_NNNNNN.ply in millimetres\n"
    "  --out      BOP19 results CSV to write\n"
    "  --threads  threads for the detector's OpenMP and OpenCV loops (default: the libraries')\n"
    "  --scenes   comma-separated scene ids to run (default: every scene of the split)\n"
    "  --objects  comma-separated obj_ids to train (default: every model of --models)\n"
    "  --first-images N  only the first N images (by id) of each scene (default: all)\n"
    "  --morphology defaults|sample  glass segmentation: the library's closing 12 / opening 6\n"
    "             (default) or the authors' sample's closing 6 / opening 10\n"
    "  --no-grabcut  the glass segmentation without its GrabCut refinement (an ablation)\n"
    "  --debug-dir DIR  per image, the detector's glass segmentation as "
    "DIR/SSSSSS_IIIIII_glass.png\n"
    "             (255 inside its segments) and the count of its initial poses on the log line\n";

int ParseInt(const std::string& text, const std::string& what) {
  try {
    size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return value;
  } catch (const std::exception&) {
    Fail(what + ": expected a whole number (got '" + text + "')");
  }
}

std::vector<int> ParseIds(const std::string& text, const std::string& what) {
  std::vector<int> ids;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const int id = ParseInt(item, what);
    if (id < 0) Fail(what + ": ids are 0 or more (got " + item + ")");
    ids.push_back(id);
  }
  if (ids.empty()) Fail(what + ": expected a comma-separated list of ids");
  return ids;
}

Options ParseOptions(int argc, char** argv) {
  Options options;
  bool have_dataset = false, have_models = false, have_out = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (arg == "--no-grabcut") {  // the one flag without a value
      options.no_grabcut = true;
      continue;
    }
    if (i + 1 >= argc) Fail("option " + arg + " needs a value (or is unknown)\n" + kUsage);
    const std::string value = argv[++i];
    if (arg == "--dataset") {
      options.dataset = value;
      have_dataset = true;
    } else if (arg == "--split") {
      options.split = value;
    } else if (arg == "--models") {
      options.models = value;
      have_models = true;
    } else if (arg == "--out") {
      options.out = value;
      have_out = true;
    } else if (arg == "--scenes") {
      options.scenes = ParseIds(value, "--scenes");
    } else if (arg == "--objects") {
      options.objects = ParseIds(value, "--objects");
    } else if (arg == "--morphology") {
      if (value != "defaults" && value != "sample")
        Fail("--morphology: expected defaults or sample (got '" + value + "')");
      options.sample_morphology = value == "sample";
    } else if (arg == "--debug-dir") {
      options.debug_dir = value;
    } else if (arg == "--first-images") {
      options.first_images = ParseInt(value, "--first-images");
      if (options.first_images < 1) Fail("--first-images: expected 1 or more (got " + value + ")");
    } else if (arg == "--threads") {
      options.threads = ParseInt(value, "--threads");
      if (options.threads < 0) Fail("--threads: expected 0 or more (got " + value + ")");
    } else {
      Fail("unknown option " + arg + "\n" + kUsage);
    }
  }
  if (!have_dataset || !have_models || !have_out) {
    Fail(std::string("missing required option(s):") + (have_dataset ? "" : " --dataset") +
         (have_models ? "" : " --models") + (have_out ? "" : " --out") + "\n" + kUsage);
  }
  if (options.split.empty() || options.split.find('/') != std::string::npos) {
    Fail("--split: expected a folder name (got '" + options.split + "')");
  }
  return options;
}

// ---------------------------------------------------------------------------------------------------
// JSON

json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) Fail(path.string() + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    Fail(path.string() + ": not valid JSON: " + e.what());
  }
}

// A JSON object key that is a BOP id: a non-negative whole number.
int ParseId(const std::string& key, const fs::path& file) {
  if (key.empty() || key.size() > 9 ||
      !std::all_of(key.begin(), key.end(), [](unsigned char c) { return std::isdigit(c); })) {
    Fail(file.string() + ": key '" + key + "': expected a non-negative whole number");
  }
  return std::stoi(key);
}

std::vector<double> NumberList(const json& value, size_t count, const std::string& where) {
  if (!value.is_array() || value.size() != count) {
    Fail(where + ": expected a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> numbers;
  for (const json& item : value) {
    if (!item.is_number()) Fail(where + ": expected a list of numbers");
    numbers.push_back(item.get<double>());
  }
  return numbers;
}

// ---------------------------------------------------------------------------------------------------
// PLY (vertices only, by PCL's reader: ascii and binary)

struct PointCloud {
  std::vector<cv::Point3f> points;   // metres
  std::vector<cv::Point3f> normals;  // unit vectors; empty when the file has none
};

// The vertices of a PLY file (and their normals when it has nx, ny, nz), positions divided by
// 1000 (mm -> m).
PointCloud ReadPlyVertices(const fs::path& path) {
  const std::string where = path.string();
  pcl::PCLPointCloud2 blob;
  if (pcl::io::loadPLYFile(where, blob) < 0) Fail(where + ": cannot read as a PLY file");
  const bool has_normals =
      std::any_of(blob.fields.begin(), blob.fields.end(),
                  [](const pcl::PCLPointField& f) { return f.name == "normal_x"; });
  pcl::PointCloud<pcl::PointNormal> vertices;
  pcl::fromPCLPointCloud2(blob, vertices);
  if (vertices.empty()) Fail(where + ": PLY file has no vertices");
  PointCloud cloud;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const pcl::PointNormal& p = vertices[v];
    const cv::Point3f point(p.x / 1000.0f, p.y / 1000.0f, p.z / 1000.0f);
    if (!std::isfinite(point.x) || !std::isfinite(point.y) || !std::isfinite(point.z)) {
      Fail(where + ": vertex " + std::to_string(v) + " is not finite");
    }
    cloud.points.push_back(point);
    if (has_normals) {
      const cv::Point3f normal(p.normal_x, p.normal_y, p.normal_z);
      const double length = cv::norm(normal);
      if (!(length > 0) || !std::isfinite(length)) {
        Fail(where + ": vertex " + std::to_string(v) + " has a zero or non-finite normal");
      }
      cloud.normals.push_back(normal * static_cast<float>(1.0 / length));
    }
  }
  return cloud;
}

// ---------------------------------------------------------------------------------------------------
// Models

struct Model {
  int obj_id = 0;
  std::string name;  // the detector's object name
  PointCloud cloud;
  // The detector centres each training object (EdgeModel's default `centralize`), so its poses map
  // the centred model to the camera; `offset` (metres, model frame) is the translation from the BOP
  // model to the centred one: p_centred = p_model - offset.
  cv::Vec3d offset{0, 0, 0};
};

std::string ObjectName(int obj_id) {
  std::ostringstream name;
  name << "obj_" << std::setw(6) << std::setfill('0') << obj_id;
  return name.str();
}

std::vector<Model> ReadModels(const fs::path& models_dir) {
  const fs::path info_path = models_dir / "models_info.json";
  const json info = ReadJson(info_path);
  if (!info.is_object() || info.empty()) Fail(info_path.string() + ": expected a non-empty object");
  std::vector<Model> models;
  for (const auto& [key, value] : info.items()) {
    Model model;
    model.obj_id = ParseId(key, info_path);
    model.name = ObjectName(model.obj_id);
    const fs::path ply = models_dir / (model.name + ".ply");
    if (!fs::is_regular_file(ply))
      Fail(ply.string() + ": missing (listed in " + info_path.string() + ")");
    model.cloud = ReadPlyVertices(ply);
    models.push_back(std::move(model));
  }
  std::sort(models.begin(), models.end(),
            [](const Model& a, const Model& b) { return a.obj_id < b.obj_id; });
  return models;
}

cv::Vec3d Mean(const std::vector<cv::Point3f>& points) {
  cv::Vec3d sum(0, 0, 0);
  for (const cv::Point3f& p : points) sum += cv::Vec3d(p.x, p.y, p.z);
  return sum / static_cast<double>(points.size());
}

// ---------------------------------------------------------------------------------------------------
// Detector

transpod::DetectorParams Params(const Options& options) {
  transpod::DetectorParams params;  // the library's defaults, or the morphology of sample.cpp
  if (options.sample_morphology) {
    params.glassSegmentationParams.closingIterations = 6;
    params.glassSegmentationParams.openingIterations = 10;
  }
  if (options.no_grabcut) params.glassSegmentationParams.useGrabCut = false;
  return params;
}

struct Camera {
  cv::Matx33d K;
  cv::Size size;
  bool operator==(const Camera& other) const {
    return size == other.size && cv::norm(K - other.K, cv::NORM_INF) == 0.0;
  }
};

// Trains a detector for `camera` on every model and fills each model's centring offset.
std::unique_ptr<transpod::Detector> Train(const Camera& camera, std::vector<Model>& models,
                                          const Options& options) {
  const PinholeCamera pinhole(cv::Mat(camera.K), cv::Mat(), PoseRT(), camera.size);
  auto detector = std::make_unique<transpod::Detector>(pinhole, Params(options));
  for (Model& model : models) {
    const auto start = std::chrono::steady_clock::now();
    try {
      if (model.cloud.normals.empty()) {
        detector->addTrainObject(model.name, model.cloud.points);
      } else {
        detector->addTrainObject(model.name, model.cloud.points, model.cloud.normals);
      }
    } catch (const std::exception& e) {
      throw std::runtime_error(
          "training on " + model.name + " (" + std::to_string(model.cloud.points.size()) +
          " vertices) failed: " + e.what() +
          "  (the detector needs a dense, evenly spaced point cloud of an object symmetric "
          "about its +z axis, like papers/000's trainObject_*.ply or glassbench's captured "
          "1080-point models; a mesh's vertices usually fail its symmetry check)");
    }
    // The trained model holds the training points moved by a pure translation; recover it.
    const EdgeModel trained = detector->getModel(model.name);
    if (trained.points.size() != model.cloud.points.size()) {
      throw std::runtime_error("training on " + model.name + ": the trained model has " +
                               std::to_string(trained.points.size()) + " points, the PLY " +
                               std::to_string(model.cloud.points.size()));
    }
    model.offset = Mean(model.cloud.points) - Mean(trained.points);
    double deviation = 0;
    for (size_t i = 0; i < trained.points.size(); ++i) {
      const cv::Point3f& p = model.cloud.points[i];
      const cv::Point3f& q = trained.points[i];
      deviation =
          std::max(deviation, cv::norm(cv::Vec3d(p.x - q.x, p.y - q.y, p.z - q.z) - model.offset));
    }
    if (deviation > 1e-5) {
      throw std::runtime_error("training on " + model.name +
                               ": the trained model is not a translation of the PLY (deviation " +
                               std::to_string(deviation) + " m)");
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "bop_driver: trained " << model.name << " (" << model.cloud.points.size()
              << " points" << (model.cloud.normals.empty() ? "" : " with normals")
              << ", centring offset " << cv::Vec3d(model.offset * 1000.0) << " mm) in "
              << std::fixed << std::setprecision(2) << seconds << " s" << std::defaultfloat << "\n";
  }
  return detector;
}

// ---------------------------------------------------------------------------------------------------
// Images

cv::Mat ReadImage(const fs::path& path, int flags, const std::string& what) {
  if (!fs::is_regular_file(path)) Fail(path.string() + ": missing " + what);
  cv::Mat image = cv::imread(path.string(), flags);
  if (image.empty()) Fail(path.string() + ": cannot read " + what);
  return image;
}

// The image file NNNNNN.png (or .jpg, as BOP allows for RGB) in `folder`.
fs::path ImageFile(const fs::path& folder, int im_id, bool allow_jpg) {
  std::ostringstream stem;
  stem << std::setw(6) << std::setfill('0') << im_id;
  const fs::path png = folder / (stem.str() + ".png");
  if (allow_jpg && !fs::exists(png)) {
    const fs::path jpg = folder / (stem.str() + ".jpg");
    if (fs::exists(jpg)) return jpg;
  }
  return png;
}

struct Observation {
  Camera camera;
  cv::Mat bgr;                // CV_8UC3
  cv::Mat depth;              // CV_32FC1, metres, NaN = no depth
  cv::Mat registration_mask;  // CV_8UC1, 255 = no depth because of the RGB-depth registration
};

Observation LoadObservation(const fs::path& scene_dir, int im_id, const json& camera_entry,
                            const std::string& where) {
  Observation obs;
  if (!camera_entry.is_object()) Fail(where + ": expected an object");
  if (!camera_entry.contains("cam_K")) Fail(where + ": missing cam_K");
  const std::vector<double> k = NumberList(camera_entry["cam_K"], 9, where + ", cam_K");
  obs.camera.K = cv::Matx33d(k.data());
  if (!(k[0] > 0) || !(k[4] > 0)) Fail(where + ", cam_K: focal lengths must be positive");
  double depth_scale = 1.0;  // BOP's default
  if (camera_entry.contains("depth_scale")) {
    if (!camera_entry["depth_scale"].is_number()) Fail(where + ", depth_scale: expected a number");
    depth_scale = camera_entry["depth_scale"].get<double>();
    if (!(depth_scale > 0)) Fail(where + ", depth_scale: must be positive");
  }

  obs.bgr = ReadImage(ImageFile(scene_dir / "rgb", im_id, true), cv::IMREAD_COLOR, "RGB image");
  const fs::path depth_path = ImageFile(scene_dir / "depth", im_id, false);
  const cv::Mat raw_depth = ReadImage(depth_path, cv::IMREAD_ANYDEPTH, "depth image");
  if (raw_depth.type() != CV_16UC1)
    Fail(depth_path.string() + ": expected a 16-bit single-channel PNG");
  if (raw_depth.size() != obs.bgr.size()) {
    Fail(depth_path.string() + ": size differs from the RGB image's");
  }
  obs.camera.size = obs.bgr.size();
  obs.depth.create(raw_depth.size(), CV_32FC1);
  const float metres_per_unit = static_cast<float>(depth_scale / 1000.0);
  for (int r = 0; r < raw_depth.rows; ++r) {
    const uint16_t* in = raw_depth.ptr<uint16_t>(r);
    float* out = obs.depth.ptr<float>(r);
    for (int c = 0; c < raw_depth.cols; ++c) {
      out[c] = in[c] == 0 ? std::numeric_limits<float>::quiet_NaN() : in[c] * metres_per_unit;
    }
  }

  const fs::path ignore_path = ImageFile(scene_dir / "depth_ignore", im_id, false);
  if (fs::exists(ignore_path)) {
    const cv::Mat ignore = ReadImage(ignore_path, cv::IMREAD_GRAYSCALE, "depth_ignore mask");
    if (ignore.size() != obs.bgr.size())
      Fail(ignore_path.string() + ": size differs from the RGB image's");
    obs.registration_mask = ignore != 0;
  } else {
    obs.registration_mask = cv::Mat::zeros(obs.bgr.size(), CV_8UC1);
  }
  return obs;
}

// ---------------------------------------------------------------------------------------------------
// Main loop

struct Scene {
  int scene_id;
  fs::path dir;
};

std::vector<Scene> ListScenes(const fs::path& split_dir) {
  if (!fs::is_directory(split_dir)) Fail(split_dir.string() + ": no such split folder");
  std::vector<Scene> scenes;
  for (const fs::directory_entry& entry : fs::directory_iterator(split_dir)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_directory() || name.empty() ||
        !std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c); })) {
      continue;
    }
    if (!fs::is_regular_file(entry.path() / "scene_camera.json")) {
      Fail(entry.path().string() + ": scene folder without scene_camera.json");
    }
    scenes.push_back({std::stoi(name), entry.path()});
  }
  if (scenes.empty()) Fail(split_dir.string() + ": no scene folders (NNNNNN/scene_camera.json)");
  std::sort(scenes.begin(), scenes.end(),
            [](const Scene& a, const Scene& b) { return a.scene_id < b.scene_id; });
  return scenes;
}

template <int Rows, int Cols>
cv::Matx<double, Rows, Cols> ToMatx(const cv::Mat& m) {
  if (m.rows * m.cols != Rows * Cols || m.channels() != 1) {
    throw std::runtime_error("detect returned a pose matrix of unexpected shape");
  }
  cv::Mat_<double> converted;
  m.reshape(1, Rows).convertTo(converted, CV_64F);
  cv::Matx<double, Rows, Cols> out;
  for (int r = 0; r < Rows; ++r)
    for (int c = 0; c < Cols; ++c) out(r, c) = converted(r, c);
  return out;
}

std::string FormatNumbers(const double* values, int count) {
  std::ostringstream out;
  out << std::setprecision(9);
  for (int i = 0; i < count; ++i) out << (i ? " " : "") << values[i];
  return out.str();
}

int Run(const Options& options) {
  if (options.threads > 0) {
    cv::setNumThreads(options.threads);
#ifdef _OPENMP
    omp_set_num_threads(options.threads);
#endif
  }
  std::vector<Model> models = ReadModels(options.models);
  const auto listed = [](const std::vector<int>& ids, int id) {
    return ids.empty() || std::find(ids.begin(), ids.end(), id) != ids.end();
  };
  for (const int id : options.objects) {
    if (std::none_of(models.begin(), models.end(), [&](const Model& m) { return m.obj_id == id; }))
      Fail("--objects: no model obj_" + std::to_string(id) + " in " + options.models.string());
  }
  models.erase(std::remove_if(models.begin(), models.end(),
                              [&](const Model& m) { return !listed(options.objects, m.obj_id); }),
               models.end());
  std::map<std::string, const Model*> by_name;
  for (const Model& model : models) by_name[model.name] = &model;
  std::vector<Scene> scenes = ListScenes(options.dataset / options.split);
  for (const int id : options.scenes) {
    if (std::none_of(scenes.begin(), scenes.end(),
                     [&](const Scene& sc) { return sc.scene_id == id; }))
      Fail("--scenes: no scene " + std::to_string(id) + " in " +
           (options.dataset / options.split).string());
  }
  scenes.erase(
      std::remove_if(scenes.begin(), scenes.end(),
                     [&](const Scene& sc) { return !listed(options.scenes, sc.scene_id); }),
      scenes.end());

  // Read every scene's camera list up front, so that a malformed file fails before the long work.
  std::vector<std::pair<Scene, json>> scene_cameras;
  size_t image_count = 0;
  for (const Scene& scene : scenes) {
    const fs::path path = scene.dir / "scene_camera.json";
    json cameras = ReadJson(path);
    if (!cameras.is_object()) Fail(path.string() + ": expected an object keyed by image id");
    for (const auto& item : cameras.items()) ParseId(item.key(), path);
    image_count += options.first_images > 0
                       ? std::min(cameras.size(), static_cast<size_t>(options.first_images))
                       : cameras.size();
    scene_cameras.emplace_back(scene, std::move(cameras));
  }

  if (options.out.has_parent_path()) fs::create_directories(options.out.parent_path());
  if (!options.debug_dir.empty()) fs::create_directories(options.debug_dir);
  std::ofstream csv(options.out);
  if (!csv) throw std::runtime_error(options.out.string() + ": cannot open for writing");
  csv << "scene_id,im_id,obj_id,score,R,t,time\n";

  std::unique_ptr<transpod::Detector> detector;
  std::optional<Camera> trained_camera;
  size_t done = 0, failed = 0, rows = 0;
  double detect_seconds = 0;
  for (const auto& [scene, cameras] : scene_cameras) {
    std::vector<int> im_ids;
    for (const auto& item : cameras.items()) im_ids.push_back(std::stoi(item.key()));
    std::sort(im_ids.begin(), im_ids.end());
    if (options.first_images > 0 && im_ids.size() > static_cast<size_t>(options.first_images))
      im_ids.resize(static_cast<size_t>(options.first_images));
    for (const int im_id : im_ids) {
      ++done;
      const std::string where =
          (scene.dir / "scene_camera.json").string() + ": image " + std::to_string(im_id);
      const Observation obs =
          LoadObservation(scene.dir, im_id, cameras[std::to_string(im_id)], where);
      if (!trained_camera || !(*trained_camera == obs.camera)) {
        std::cerr << "bop_driver: training " << models.size() << " object(s) for a "
                  << obs.camera.size.width << "x" << obs.camera.size.height << " camera\n";
        detector = Train(obs.camera, models, options);
        trained_camera = obs.camera;
      }

      std::vector<PoseRT> poses;
      std::vector<float> errors;
      std::vector<std::string> names;
      const auto start = std::chrono::steady_clock::now();
      std::string failure;
      transpod::Detector::DebugInfo debug;
      transpod::Detector::DebugInfo* debug_ptr = options.debug_dir.empty() ? nullptr : &debug;
      try {
        detector->detect(obs.bgr, obs.depth, obs.registration_mask, poses, errors, names,
                         debug_ptr);
      } catch (const std::exception& e) {
        failure = e.what();
      }
      if (debug_ptr != nullptr && !debug.glassMask.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "%06d_%06d_glass.png", scene.scene_id, im_id);
        cv::Mat mask = debug.glassMask != 0;
        if (!cv::imwrite((options.debug_dir / name).string(), mask))
          throw std::runtime_error((options.debug_dir / name).string() + ": write failed");
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      detect_seconds += seconds;

      std::ostringstream progress;
      progress << "bop_driver: [" << done << "/" << image_count << "] scene " << scene.scene_id
               << " image " << im_id << ": ";
      if (!failure.empty()) {
        ++failed;
        while (!failure.empty() && (failure.back() == '\n' || failure.back() == ' '))
          failure.pop_back();
        std::cerr << progress.str() << "detect failed after " << std::fixed << std::setprecision(2)
                  << seconds << " s, no rows: " << failure << std::defaultfloat << "\n";
        continue;
      }
      if (poses.size() != errors.size() || poses.size() != names.size()) {
        throw std::runtime_error("detect returned " + std::to_string(poses.size()) + " poses, " +
                                 std::to_string(errors.size()) + " errors and " +
                                 std::to_string(names.size()) + " names");
      }
      for (size_t i = 0; i < poses.size(); ++i) {
        const auto found = by_name.find(names[i]);
        if (found == by_name.end())
          throw std::runtime_error("detect returned unknown object '" + names[i] + "'");
        const Model& model = *found->second;
        const cv::Matx33d R = ToMatx<3, 3>(poses[i].getRotationMatrix());
        const cv::Matx31d t_col = ToMatx<3, 1>(poses[i].getTvec());
        const cv::Vec3d t(t_col(0), t_col(1), t_col(2));
        // p_cam = R (p_model - offset) + t, in metres -> BOP translation in millimetres
        const cv::Vec3d t_mm = (t - R * model.offset) * 1000.0;
        const double score = 1.0 / (1.0 + std::max(0.0, static_cast<double>(errors[i])));
        csv << scene.scene_id << "," << im_id << "," << model.obj_id << "," << std::setprecision(9)
            << score << "," << FormatNumbers(R.val, 9) << "," << FormatNumbers(t_mm.val, 3) << ","
            << std::setprecision(6) << seconds << "\n";
        ++rows;
      }
      std::cerr << progress.str() << poses.size() << " pose(s) in " << std::fixed
                << std::setprecision(2) << seconds << " s" << std::defaultfloat;
      if (debug_ptr != nullptr)
        std::cerr << " [" << debug.initialPoses.size() << " initial pose(s), glass mask "
                  << (debug.glassMask.empty() ? 0 : cv::countNonZero(debug.glassMask)) << " px]";
      for (size_t i = 0; i < poses.size(); ++i)
        std::cerr << (i ? ", " : " (") << names[i] << " error " << errors[i];
      std::cerr << (poses.empty() ? "" : ")") << "\n";
    }
  }
  csv.close();
  if (!csv) throw std::runtime_error(options.out.string() + ": write failed");
  std::cerr << "bop_driver: " << done << " image(s), " << failed << " failed, " << rows
            << " row(s) to " << options.out.string() << "; mean detect time " << std::fixed
            << std::setprecision(2) << (done ? detect_seconds / done : 0.0) << " s\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(ParseOptions(argc, argv));
  } catch (const InputError& e) {
    std::cerr << "bop_driver: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bop_driver: error: " << e.what() << "\n";
    return 1;
  }
}

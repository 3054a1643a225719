// `glassbench import`: real captures as BOP datasets (issue 22, "real data in, as users have it").
// One function per format, one row each in the table of ImportFormats.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <opencv2/core.hpp>
#include <opencv2/core/persistence.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/dataset_writer.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/exr.h"
#include "glassbench/datasets/model_file.h"
#include "glassbench/scenarios/commands.h"
#include "glassbench/scenarios/scene_yaml.h"

namespace glassbench::scenarios {
namespace {

namespace fs = std::filesystem;

// What an importer reads: one or more frames of one scene, the models, and what ground truth the
// capture has (per frame; no poses in the formats so far).
struct Capture {
  std::vector<datasets::Observation> frames;  // scene_id 1
  std::vector<datasets::GroundTruth> truths;  // empty, or one per frame
  std::vector<datasets::ObjectModel> models;  // ids 1, 2, ...
};

fs::path Require(const fs::path& source, const std::string& name) {
  const fs::path p = source / name;
  if (!fs::is_regular_file(p)) throw Error(p.string(), "missing (the wg format needs it)");
  return p;
}

// A FileStorage node as a matrix of `rows` x `cols` (OpenCV's own errors named with the file).
cv::Mat ReadMatrix(const cv::FileNode& node, const fs::path& file, const std::string& key, int rows,
                   int cols) {
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.rows != rows || m.cols != cols)
    throw Error(file.string(), "key '" + key + "': expected a " + std::to_string(rows) + "x" +
                                   std::to_string(cols) + " matrix");
  m.convertTo(m, CV_64F);
  return m;
}

cv::FileStorage OpenStorage(const fs::path& file) {
  datasets::ReadFileToString(file);  // regular, readable, within the size limit
  cv::FileStorage storage;
  try {
    storage.open(file.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error(file.string(), "not an OpenCV FileStorage file (" + e.msg + ")");
  }
  if (!storage.isOpened()) throw Error(file.string(), "not an OpenCV FileStorage file");
  return storage;
}

Capture ReadWg(const fs::path& source) {
  Capture capture;
  datasets::Observation obs;
  obs.scene_id = 1;
  obs.im_id = 0;

  const fs::path camera_file = Require(source, "camera.yml");
  cv::FileStorage camera = OpenStorage(camera_file);
  const cv::FileNode node = camera["camera"];
  if (node.empty()) throw Error(camera_file.string(), "key 'camera': missing");
  const cv::Mat k = ReadMatrix(node["K"], camera_file, "camera.K", 3, 3);
  const int width = static_cast<int>(node["width"]), height = static_cast<int>(node["height"]);
  obs.intrinsics = {k.at<double>(0, 0),
                    k.at<double>(1, 1),
                    k.at<double>(0, 2),
                    k.at<double>(1, 2),
                    width,
                    height};
  if (std::string why; !obs.intrinsics.IsValid(&why))
    throw Error(camera_file.string(), "key 'camera': " + why);
  if (!node["D"].empty()) {
    const cv::Mat d = ReadMatrix(node["D"], camera_file, "camera.D", 5, 1);
    if (cv::countNonZero(d != 0.0) > 0)
      throw Error(camera_file.string(),
                  "key 'camera.D': non-zero distortion, which a BOP dataset cannot carry "
                  "(undistort the images first)");
  }

  const fs::path depth_file = Require(source, "depth.xml.gz");
  cv::FileStorage depth = OpenStorage(depth_file);
  cv::Mat z;
  try {
    depth["depth_image"] >> z;
  } catch (const cv::Exception&) {
    z.release();
  }
  if (z.empty() || z.channels() != 1)
    throw Error(depth_file.string(), "key 'depth_image': expected a one-channel matrix of metres");
  z.convertTo(z, CV_32F);
  cv::patchNaNs(z, 0.0);
  z.setTo(0.0f, z < 0.0f);
  if (z.cols != width || z.rows != height)
    throw Error(depth_file.string(), "depth_image is " + std::to_string(z.cols) + "x" +
                                         std::to_string(z.rows) + ", camera.yml says " +
                                         std::to_string(width) + "x" + std::to_string(height));
  obs.depth = z;
  obs.rgb = datasets::ReadColorImage(Require(source, "image.png"), &obs.intrinsics);
  if (fs::exists(source / "registrationMask.png")) {
    obs.depth_ignore_mask =
        datasets::ReadGrayImage(source / "registrationMask.png", &obs.intrinsics);
  }
  capture.frames.push_back(std::move(obs));

  for (int id = 1;; ++id) {
    const fs::path model = source / ("trainObject_" + std::to_string(id) + ".ply");
    if (!fs::exists(model)) break;
    datasets::ModelFileOptions options;
    options.id = id;
    options.name = model.stem().string();
    // The format is the authors' recogniser's input: its models are glasses (transparent), of
    // revolution about +z.
    options.material = FileGlassMaterial();
    options.symmetry.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero()});
    capture.models.push_back(datasets::LoadModelFile(model, options));
  }
  return capture;
}

// ClearGrasp's real test sets (github.com/Shreeyak/cleargrasp, real-val / real-test): per frame
// N-transparent-rgb-img.jpg, N-transparent-depth-img.exr (the raw sensor depth, metres, 0 = none),
// N-opaque-depth-img.exr (the depth of spray-painted replicas in the same places: ground-truth
// depth), N-mask.png (the transparent objects); camera_intrinsics.yaml (xres, yres, fx, fy, cx,
// cy). im_id = N. The ground truth is the depth (depth_gt/) and the material map (material/:
// transparent on the mask, opaque where the replicas' depth exists, none elsewhere); no poses.
Capture ReadCleargrasp(const fs::path& source) {
  Capture capture;
  const fs::path intrinsics_file = Require(source, "camera_intrinsics.yaml");
  datasets::CameraIntrinsics k;
  try {
    const YAML::Node y = YAML::Load(datasets::ReadFileToString(intrinsics_file));
    k = {y["fx"].as<double>(), y["fy"].as<double>(), y["cx"].as<double>(),
         y["cy"].as<double>(), y["xres"].as<int>(),  y["yres"].as<int>()};
  } catch (const YAML::Exception& e) {
    throw Error(intrinsics_file.string(),
                "expected the keys xres, yres, fx, fy, cx, cy (" + e.msg + ")");
  }
  if (std::string why; !k.IsValid(&why)) throw Error(intrinsics_file.string(), why);
  std::vector<std::pair<int, std::string>> frames;  // im_id, file prefix
  const std::string suffix = "-transparent-rgb-img.jpg";
  for (const fs::directory_entry& entry : fs::directory_iterator(source)) {
    const std::string name = entry.path().filename().string();
    if (!name.ends_with(suffix)) continue;
    const std::string prefix = name.substr(0, name.size() - suffix.size());
    int id = 0;
    const auto [end, ec] = std::from_chars(prefix.data(), prefix.data() + prefix.size(), id);
    if (ec != std::errc() || end != prefix.data() + prefix.size() || id < 0)
      throw Error(entry.path().string(), "expected a frame number before '" + suffix + "'");
    frames.emplace_back(id, prefix);
  }
  std::sort(frames.begin(), frames.end());
  for (const auto& frame : frames) {
    const int id = frame.first;
    const std::string& prefix = frame.second;  // a plain name: clang 14 cannot capture a binding
    datasets::Observation obs;
    obs.scene_id = 1;
    obs.im_id = id;
    obs.intrinsics = k;
    obs.rgb = datasets::ReadColorImage(source / (prefix + suffix), &k);
    const auto depth = [&](const std::string& kind) {
      const fs::path file = Require(source, prefix + "-" + kind + "-depth-img.exr");
      cv::Mat z = datasets::ReadExr(file);
      if (z.channels() == 3) cv::extractChannel(z, z, 0);  // B = G = R
      if (z.cols != k.width || z.rows != k.height)
        throw Error(file.string(), "is " + std::to_string(z.cols) + "x" + std::to_string(z.rows) +
                                       ", camera_intrinsics.yaml says " + std::to_string(k.width) +
                                       "x" + std::to_string(k.height));
      cv::patchNaNs(z, 0.0);
      z.setTo(0.0f, z < 0.0f);
      return z;
    };
    obs.depth = depth("transparent");
    datasets::GroundTruth truth;
    truth.scene_id = 1;
    truth.im_id = id;
    truth.depth_ideal = depth("opaque");
    const cv::Mat mask = datasets::ReadGrayImage(Require(source, prefix + "-mask.png"), &k);
    truth.material_class = cv::Mat(k.height, k.width, CV_8UC1, cv::Scalar(255));
    truth.material_class.setTo(static_cast<int>(datasets::MaterialClass::kOpaque),
                               truth.depth_ideal > 0.0f);
    truth.material_class.setTo(static_cast<int>(datasets::MaterialClass::kTransparent), mask > 0);
    capture.frames.push_back(std::move(obs));
    capture.truths.push_back(std::move(truth));
  }
  return capture;
}

struct Format {
  std::string name;
  std::string help;
  std::function<Capture(const fs::path&)> read;
};

const std::vector<Format>& Formats() {
  static const std::vector<Format> formats = {
      {"wg",
       "wg-perception/transparent_objects sample (papers/000): image.png, depth.xml.gz, "
       "camera.yml, "
       "registrationMask.png (-> depth_ignore/), trainObject_N.ply (-> models)",
       ReadWg},
      {"cleargrasp",
       "ClearGrasp real test sets (real-val, real-test): N-transparent-rgb-img.jpg, "
       "N-transparent-depth-img.exr (raw depth), N-opaque-depth-img.exr (-> depth_gt/), N-mask.png "
       "(-> material/), camera_intrinsics.yaml; im_id = N",
       ReadCleargrasp},
  };
  return formats;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> ImportFormats() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Format& f : Formats()) out.emplace_back(f.name, f.help);
  return out;
}

int ImportCommand(const ImportCommandOptions& options, std::ostream& out) {
  const auto format = std::find_if(Formats().begin(), Formats().end(),
                                   [&](const Format& f) { return f.name == options.format; });
  if (format == Formats().end()) {
    std::string known;
    for (const Format& f : Formats()) known += (known.empty() ? "" : ", ") + f.name;
    throw Error("FORMAT", "unknown format '" + options.format + "' (known: " + known + ")");
  }
  if (!fs::is_directory(options.source))
    throw Error(options.source.string(), "not a folder (expected a " + format->name + " capture)");
  if (fs::exists(options.out / "camera.json"))
    throw Error((options.out / "camera.json").string(),
                "the output folder holds a dataset already; import into a new folder");
  // Everything is read before anything is written: a bad file leaves no partial dataset.
  const Capture capture = format->read(options.source);
  if (capture.frames.empty()) throw Error(options.source.string(), "no frames found");

  datasets::BopCamera camera;
  camera.intrinsics = capture.frames.front().intrinsics;
  double z_max = 0.0;
  for (const datasets::Observation& f : capture.frames) {
    double lo = 0.0, hi = 0.0;
    cv::minMaxLoc(f.depth, &lo, &hi);
    z_max = std::max(z_max, hi);
  }
  camera.depth_scale = DepthScaleFor(z_max);
  datasets::DatasetWriter writer(options.out, camera);
  for (std::size_t i = 0; i < capture.frames.size(); ++i) {
    datasets::Observation f = capture.frames[i];
    f.sensor = options.sensor;
    datasets::GroundTruth truth;
    if (!capture.truths.empty()) truth = capture.truths[i];
    truth.scene_id = f.scene_id;
    truth.im_id = f.im_id;
    writer.AddFrame(f, truth);
  }
  datasets::SceneMeta meta;
  meta.sensor = options.sensor;
  for (const datasets::ObjectModel& m : capture.models)
    meta.material_classes[m.id] = m.material_class;
  writer.SetSceneMeta(1, meta);
  if (!capture.models.empty()) datasets::WriteModels(options.out, capture.models);
  datasets::WriteTestTargetsOfSplit(options.out);
  out << "imported " << capture.frames.size() << " frames and " << capture.models.size()
      << " models (" << format->name << ") from " << options.source.string() << " to "
      << options.out.string() << "\n";
  return 0;
}

}  // namespace glassbench::scenarios

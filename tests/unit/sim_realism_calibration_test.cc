// Calibration of the sensor-realism knobs (issue 20 items 1 and 3, docs/realism.md "Sensor
// realism"): the statistics of datasets/frame_statistics.h measured on the real frames of
// ../shared/data/real (the WG Kinect v1 desk, the four ClearGrasp D435 frames) and on renders of
// the scene files that imitate them (scenarios/scenes/kinect_glasses.yaml,
// scenarios/scenes/d435_bottles.yaml) under the plain and the `_real` presets, printed side by
// side; the `_real` presets must fall inside the real ranges stated below, the plain ones show
// what the knobs change.
//
// The D435 frames are 1280x720 (the colour camera ClearGrasp registered them to); they are
// measured after resizing (cv::INTER_AREA) to the preset's 848x480, so that a pixel means the same
// on both sides. Depth statistics of the D435 frames count only pixels outside the transparent
// objects' masks (opaque surfaces, what the depth knobs model; the glass has its own model).
//
// With GLASSBENCH_WRITE_REALISM_TABLE=1 the test rewrites the table of docs/realism.md between the
// markers "<!-- sensor-realism-table:begin -->" and "<!-- sensor-realism-table:end -->".
// GLASSBENCH_REALISM_DEPTH_MODEL=b renders the simulated frames under depth model B and
// GLASSBENCH_REALISM_NO_DEPTH_STAGES=1 without the presets' depth stages: measurements (the ranges
// asserted are those of the default, model A with the stages).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/exr.h"
#include "glassbench/datasets/frame_statistics.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "test_support.h"
#include "wg_sample.h"

namespace glassbench::sim {
namespace {

namespace fs = std::filesystem;
using datasets::DepthHoleStatistics;
using datasets::RgbFrameStatistics;

fs::path ClearGraspDir() { return testing::RealDataDir() / "cleargrasp_real_val_d435"; }
const char* const kD435Frames[] = {"000000080", "000000123", "000000130", "000000153"};

cv::Mat FirstChannel(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat channel;
  cv::extractChannel(image, channel, 0);
  return channel;
}

cv::Mat ResizeTo(const cv::Mat& m, cv::Size size, int interpolation) {
  cv::Mat out;
  cv::resize(m, out, size, 0, 0, interpolation);
  return out;
}

// What one frame's statistics are, real or simulated.
struct FrameStatistics {
  RgbFrameStatistics rgb;
  DepthHoleStatistics holes;
  datasets::RegistrationMaskStatistics registration;  // Kinect only
  datasets::DepthEdgeRunStatistics edges;             // Kinect only
};

// The Kinect v1's registered depth: the projector 7.5 cm and the RGB camera 2.5 cm along +x of the
// IR camera, so the projector lies 5 cm and the IR camera -2.5 cm from the image's camera
// (datasets::MeasureDepthEdgeRuns' b_s and b_p).
constexpr double kKinectShadowBaseline = 0.05, kKinectParallaxBaseline = 0.025;

struct Range {
  double min = 1e300, max = -1e300;
  void Add(double v) {
    min = std::min(min, v);
    max = std::max(max, v);
  }
};

// ---- real frames

FrameStatistics RealKinect() {
  const datasets::Observation obs = testing::LoadWgObservation();
  FrameStatistics s;
  s.rgb = datasets::MeasureRgbFrame(obs.rgb);
  s.holes = datasets::MeasureDepthHoles(obs.depth, obs.depth_ignore_mask);
  s.registration = datasets::MeasureRegistrationMask(obs.depth_ignore_mask);
  s.edges = datasets::MeasureDepthEdgeRuns(obs.depth, obs.intrinsics.fx, kKinectShadowBaseline,
                                           kKinectParallaxBaseline, obs.depth_ignore_mask);
  return s;
}

const cv::Size kD435Size(848, 480);

FrameStatistics RealD435(const std::string& id) {
  const cv::Mat rgb = datasets::ReadColorImage(ClearGraspDir() / (id + "-transparent-rgb-img.jpg"));
  const cv::Mat depth =
      FirstChannel(datasets::ReadExr(ClearGraspDir() / (id + "-transparent-depth-img.exr")));
  const cv::Mat mask = datasets::ReadGrayImage(ClearGraspDir() / (id + "-mask.png"));
  FrameStatistics s;
  s.rgb = datasets::MeasureRgbFrame(ResizeTo(rgb, kD435Size, cv::INTER_AREA));
  // Nearest neighbour keeps the holes holes (an area average would blend them away).
  s.holes = datasets::MeasureDepthHoles(ResizeTo(depth, kD435Size, cv::INTER_NEAREST),
                                        ResizeTo(mask, kD435Size, cv::INTER_NEAREST));
  return s;
}

void PrintStatistics(const std::string& what, const FrameStatistics& s) {
  std::printf(
      "%-34s noise %.2f DN  edge %.2f / %.2f px, step %.3f (%d)  canny %.4f  invalid %.4f  "
      "holes %d [",
      what.c_str(), s.rgb.flat_noise_dn, s.rgb.edge_width_px, s.rgb.edge_core_width_px,
      s.rgb.edge_peak_step, s.rgb.edges, s.rgb.canny_density, s.holes.invalid_fraction,
      s.holes.holes);
  for (int b = 0; b < datasets::kHoleSizeBins; ++b) std::printf(" %.3f", s.holes.hole_share[b]);
  std::printf(" ]\n");
}

TEST(SensorRealismCalibration, RealFrameStatistics) {
  const FrameStatistics k = RealKinect();
  PrintStatistics("real Kinect (WG desk)", k);
  const auto& r = k.registration;
  std::printf(
      "real Kinect registration mask: %.4f of the frame, left %.0f (%.0f) right %.0f (%.0f) "
      "top %.0f (%.0f) bottom %.0f (%.0f) px\n",
      r.fraction, r.left, r.left_spread, r.right, r.right_spread, r.top, r.top_spread, r.bottom,
      r.bottom_spread);
  {
    const datasets::Observation obs = testing::LoadWgObservation();
    std::vector<float> z;
    for (int y = 0; y < obs.depth.rows; ++y)
      for (int x = 0; x < obs.depth.cols; ++x)
        if (obs.depth.at<float>(y, x) > 0.0f) z.push_back(obs.depth.at<float>(y, x));
    std::sort(z.begin(), z.end());
    std::printf("real Kinect depth: min %.3f, 0.1 %% %.3f, 1 %% %.3f, median %.3f, max %.3f m\n",
                z.front(), z[z.size() / 1000], z[z.size() / 100], z[z.size() / 2], z.back());
  }
  // The README's and SENSORS.md's whole-frame invalid fraction.
  EXPECT_NEAR(k.holes.invalid_fraction, 0.051, 0.001);
  for (const char* id : kD435Frames) PrintStatistics(std::string("real D435 ") + id, RealD435(id));
}

// ---- tables and assertions

// Two standard errors of the difference between a bin share measured over `n_real` and over `n_sim`
// holes (binomial sampling of both), the tolerance of the hole-size histogram.
double ShareTolerance(double p_real, int n_real, double p_sim, int n_sim) {
  const double var =
      p_real * (1.0 - p_real) / std::max(1, n_real) + p_sim * (1.0 - p_sim) / std::max(1, n_sim);
  return 2.0 * std::sqrt(var);
}

// One row of the Markdown table: statistic | real | plain preset | realistic preset | range | in.
struct Row {
  std::string statistic, real, plain, sim, range;
  bool asserted = true;
  bool inside = true;
};

std::string Fixed(double v, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

std::string RangeOf(const std::vector<double>& v, int digits) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return *lo == *hi ? Fixed(*lo, digits) : Fixed(*lo, digits) + "-" + Fixed(*hi, digits);
}

// Rewrites the block between <!-- NAME:begin --> and <!-- NAME:end --> of docs/realism.md when
// GLASSBENCH_WRITE_REALISM_TABLE is set.
void WriteBlock(const std::string& name, const std::string& markdown);

void WriteTable(const std::string& name, const std::string& title, const std::vector<Row>& rows) {
  std::ostringstream md;
  md << title
     << "\n\n| statistic | real | plain preset | `_real` preset | asserted range | inside |\n"
     << "|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    md << "| " << r.statistic << " | " << r.real << " | " << r.plain << " | " << r.sim << " | "
       << (r.asserted ? r.range : r.range + " (not asserted)") << " | "
       << (r.asserted ? (r.inside ? "yes" : "**no**") : (r.inside ? "yes" : "no")) << " |\n";
  }
  WriteBlock(name, md.str());
}

void WriteBlock(const std::string& name, const std::string& markdown) {
  std::printf("%s", markdown.c_str());
  if (std::getenv("GLASSBENCH_WRITE_REALISM_TABLE") == nullptr) return;
  // The documented tables are the default's; a measurement switch never overwrites them.
  if (std::getenv("GLASSBENCH_REALISM_DEPTH_MODEL") != nullptr ||
      std::getenv("GLASSBENCH_REALISM_NO_DEPTH_STAGES") != nullptr)
    return;
  const fs::path path = testing::SourceDir() / "docs" / "realism.md";
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string begin = "<!-- " + name + ":begin -->", end = "<!-- " + name + ":end -->";
  const std::size_t b = text.find(begin), e = text.find(end);
  ASSERT_TRUE(b != std::string::npos && e != std::string::npos && b < e) << "markers " << name;
  text = text.substr(0, b + begin.size()) + "\n" + markdown + text.substr(e);
  std::ofstream(path) << text;
  std::printf("wrote the table %s into %s\n", name.c_str(), path.string().c_str());
}

// ---- simulated frames

struct SimulatedScene {
  std::vector<FrameStatistics> frames;
  std::vector<cv::Mat> depth;                // per frame, metres, 0 = none
  std::vector<datasets::GroundTruth> truth;  // per frame
};

// The first `frames` frames of `scene_file` under sensor preset `preset` (RGB at the renderer's
// default 4 samples per pixel, 2 threads).
SimulatedScene RenderUnder(const std::string& scene_file, const std::string& preset, int frames) {
  SceneDescription description = scenarios::LoadSceneFile(testing::SourceDir() / scene_file);
  description.sensor = MakeSensorPreset(preset);
  // Measurement switches (docs/realism.md, "Depth model B on opaque surfaces"): the depth model
  // and the presets' depth stages off; the asserted ranges are model A's with the stages on.
  if (const char* model = std::getenv("GLASSBENCH_REALISM_DEPTH_MODEL"))
    description.sensor.depth.model = ParseDepthModelKind(model);
  if (std::getenv("GLASSBENCH_REALISM_NO_DEPTH_STAGES") != nullptr)
    description.sensor.depth_realism = {};
  std::vector<datasets::ObjectModel> models;
  for (const std::string& name : description.ModelNames()) {
    if (std::none_of(models.begin(), models.end(),
                     [&](const datasets::ObjectModel& m) { return m.name == name; }))
      models.push_back(datasets::MakeLibraryObject(name));
  }
  std::sort(models.begin(), models.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  const SceneSampler sampler(models, description);
  RenderOptions options;
  options.threads = 2;
  std::vector<datasets::ObjectModel> drawn = models;  // + the room and clutter (props.h)
  drawn.insert(drawn.end(), sampler.prop_models().begin(), sampler.prop_models().end());
  const Renderer renderer(drawn, options);
  SimulatedScene out;
  for (int f = 0; f < frames; ++f) {
    const RenderedFrame frame = renderer.Render(sampler.Sample(f), 1, f, description.seed);
    const datasets::Observation& obs = frame.observation;
    FrameStatistics s;
    s.rgb = datasets::MeasureRgbFrame(obs.rgb);
    // Opaque surfaces only on the D435 (as on the real frames); the whole frame on the Kinect.
    cv::Mat ignore = obs.depth_ignore_mask.empty() ? cv::Mat::zeros(obs.depth.size(), CV_8UC1)
                                                   : obs.depth_ignore_mask.clone();
    if (description.sensor.depth.kind == DepthSensorKind::kActiveStereo) {
      ignore |= frame.ground_truth.material_class ==
                static_cast<int>(datasets::MaterialClass::kTransparent);
    }
    s.holes = datasets::MeasureDepthHoles(obs.depth, ignore);
    if (!obs.depth_ignore_mask.empty())
      s.registration = datasets::MeasureRegistrationMask(obs.depth_ignore_mask);
    if (description.sensor.depth.kind == DepthSensorKind::kStructuredLight) {
      // The projector's and the depth camera's offsets from the image's camera along x: the IR
      // camera's own when the depth is registered, else the depth is computed in the RGB camera.
      const SensorRig& rig = description.sensor;
      const double ir_x = rig.registration.enabled ? rig.ir.rgb_from_ir.translation.x() : 0.0;
      s.edges = datasets::MeasureDepthEdgeRuns(
          obs.depth, obs.intrinsics.fx,
          rig.registration.enabled ? rig.ir.projector_x + ir_x : rig.depth.baseline, -ir_x, ignore);
    }
    PrintStatistics("sim " + preset + " " + std::to_string(f), s);
    {
      int counts[datasets::kNumDepthFailReasons] = {};
      int total = 0;
      const cv::Mat& reason = frame.ground_truth.fail_reason;
      for (int y = 0; y < reason.rows; ++y)
        for (int x = 0; x < reason.cols; ++x)
          if (!(obs.depth.at<float>(y, x) > 0.0f) && ignore.at<std::uint8_t>(y, x) == 0) {
            ++counts[reason.at<std::uint8_t>(y, x)];
            ++total;
          }
      std::printf("    invalid by reason:");
      for (int c = 0; c < datasets::kNumDepthFailReasons; ++c)
        if (counts[c] > 0)
          std::printf(
              " %s %.3f",
              std::string(datasets::ToString(static_cast<datasets::DepthFailReason>(c))).c_str(),
              static_cast<double>(counts[c]) / total);
      std::printf("\n");
    }
    out.frames.push_back(s);
    out.depth.push_back(obs.depth);
    out.truth.push_back(frame.ground_truth);
  }
  return out;
}

// The WG desk is one frame: each statistic's range is the real value with a stated tolerance.
constexpr double kKinectNoiseTolerance = 0.15;     // DN
constexpr double kKinectEdgeTolerance = 0.5;       // px, the 10-90 % rise
constexpr double kKinectCoreTolerance = 0.3;       // px, the 25-75 % rise
constexpr double kKinectPeakTolerance = 0.05;      // the largest step's fraction of the step
constexpr double kKinectInvalidTolerance = 0.3;    // relative
constexpr double kKinectBandTolerance = 3.0;       // px, each border of the registration mask
constexpr double kKinectMaskTolerance = 0.01;      // fraction of the frame
constexpr double kKinectHoleCountTolerance = 0.3;  // relative
// px, the median excess of the holes beside depth jumps: the real frame's foreground fattens into
// them by about a pixel, which the model does not do; half a correlation window lost is 3-7 px.
constexpr double kKinectEdgeRunTolerance = 1.5;

// The Kinect table's rows: `real` against the plain and the calibrated renders of one scene, each
// marked asserted or not; with assert_ranges the asserted rows are EXPECTed inside their ranges
// (without, every row is shown as not asserted).
std::vector<Row> KinectRows(const FrameStatistics& real, const SimulatedScene& plain,
                            const SimulatedScene& sim, bool assert_ranges) {
  std::vector<Row> rows;
  auto values = [](const SimulatedScene& s, auto get) {
    std::vector<double> v;
    for (const FrameStatistics& f : s.frames) v.push_back(get(f));
    return v;
  };
  auto add = [&](const std::string& name, double real_value, double lo, double hi, auto get,
                 int digits, bool asserted) {
    Row r;
    r.statistic = name;
    r.real = Fixed(real_value, digits);
    r.plain = RangeOf(values(plain, get), digits);
    const std::vector<double> v = values(sim, get);
    r.sim = RangeOf(v, digits);
    r.range = Fixed(lo, digits) + "-" + Fixed(hi, digits);
    r.asserted = asserted && assert_ranges;
    r.inside = std::all_of(v.begin(), v.end(), [&](double x) { return x >= lo && x <= hi; });
    if (r.asserted) {
      EXPECT_TRUE(r.inside) << name << ": " << r.sim << " outside " << r.range;
    }
    rows.push_back(r);
  };
  const RgbFrameStatistics& rr = real.rgb;
  add(
      "RGB flat-patch noise (DN)", rr.flat_noise_dn, rr.flat_noise_dn - kKinectNoiseTolerance,
      rr.flat_noise_dn + kKinectNoiseTolerance,
      [](const FrameStatistics& f) { return f.rgb.flat_noise_dn; }, 2, true);
  add(
      "RGB edge width, 10-90 % (px)", rr.edge_width_px, rr.edge_width_px - kKinectEdgeTolerance,
      rr.edge_width_px + kKinectEdgeTolerance,
      [](const FrameStatistics& f) { return f.rgb.edge_width_px; }, 2, true);
  add(
      "RGB edge core, 25-75 % rise (px)", rr.edge_core_width_px,
      rr.edge_core_width_px - kKinectCoreTolerance, rr.edge_core_width_px + kKinectCoreTolerance,
      [](const FrameStatistics& f) { return f.rgb.edge_core_width_px; }, 2, true);
  add(
      "RGB edge's largest one-pixel step, of the step", rr.edge_peak_step,
      rr.edge_peak_step - kKinectPeakTolerance, rr.edge_peak_step + kKinectPeakTolerance,
      [](const FrameStatistics& f) { return f.rgb.edge_peak_step; }, 3, true);
  add(
      "Canny edge density", rr.canny_density, 0.5 * rr.canny_density, 2.0 * rr.canny_density,
      [](const FrameStatistics& f) { return f.rgb.canny_density; }, 4, true);
  const auto& rm = real.registration;
  add(
      "registration mask, fraction of the frame", rm.fraction, rm.fraction - kKinectMaskTolerance,
      rm.fraction + kKinectMaskTolerance,
      [](const FrameStatistics& f) { return f.registration.fraction; }, 4, true);
  const struct {
    const char* name;
    double real;
    double datasets::RegistrationMaskStatistics::*field;
  } bands[] = {{"left", rm.left, &datasets::RegistrationMaskStatistics::left},
               {"right", rm.right, &datasets::RegistrationMaskStatistics::right},
               {"top", rm.top, &datasets::RegistrationMaskStatistics::top},
               {"bottom", rm.bottom, &datasets::RegistrationMaskStatistics::bottom}};
  for (const auto& b : bands) {
    add(
        std::string("registration band width, ") + b.name + " (px)", b.real,
        b.real - kKinectBandTolerance, b.real + kKinectBandTolerance,
        [&](const FrameStatistics& f) { return f.registration.*(b.field); }, 0, true);
  }
  add(
      "right band's spread along the border, max - min (px)", rm.right_spread, 0.0,
      rm.right_spread + kKinectBandTolerance,
      [](const FrameStatistics& f) { return f.registration.right_spread; }, 0, false);
  add(
      "whole-frame invalid fraction", real.holes.invalid_fraction,
      real.holes.invalid_fraction * (1.0 - kKinectInvalidTolerance),
      real.holes.invalid_fraction * (1.0 + kKinectInvalidTolerance),
      [](const FrameStatistics& f) { return f.holes.invalid_fraction; }, 4, true);
  add(
      "holes (connected components)", real.holes.holes,
      real.holes.holes * (1.0 - kKinectHoleCountTolerance),
      real.holes.holes * (1.0 + kKinectHoleCountTolerance),
      [](const FrameStatistics& f) { return f.holes.holes; }, 0, true);
  add(
      "holes beside depth jumps: width beyond the projector's shadow, median (px)",
      real.edges.shadow_excess_px, real.edges.shadow_excess_px - kKinectEdgeRunTolerance,
      real.edges.shadow_excess_px + kKinectEdgeRunTolerance,
      [](const FrameStatistics& f) { return f.edges.shadow_excess_px; }, 2, true);
  add(
      "holes beside depth jumps: width beyond the registration's disocclusion, median (px)",
      real.edges.parallax_excess_px, real.edges.parallax_excess_px - kKinectEdgeRunTolerance,
      real.edges.parallax_excess_px + kKinectEdgeRunTolerance,
      [](const FrameStatistics& f) { return f.edges.parallax_excess_px; }, 2, true);
  for (int b = 0; b < datasets::kHoleSizeBins; ++b) {
    // Asserted on the small holes (1-64 px: the sensor's own); the large ones are the scene's.
    const double p = real.holes.hole_share[b];
    double tolerance = 0.0;
    for (const FrameStatistics& f : sim.frames)
      tolerance = std::max(
          tolerance, ShareTolerance(p, real.holes.holes, f.holes.hole_share[b], f.holes.holes));
    add(
        std::string("share of holes of ") + datasets::HoleSizeBinName(b) + " px", p,
        std::max(0.0, p - tolerance), p + tolerance,
        [b](const FrameStatistics& f) { return f.holes.hole_share[b]; }, 3, b < 4);
  }
  return rows;
}

// The room scene (kinect_glasses_room.yaml): the real desk's things seen from random viewpoints
// around the glasses, on which the presets were set until session 16. Shown, not asserted: its
// views show the things where the real frame does not, so its whole-frame statistics mix the
// scene's content with the sensor's (docs/realism.md); the real view below is asserted.
TEST(SensorRealismCalibration, KinectV1RealOnTheRoomScene) {
  const FrameStatistics real = RealKinect();
  PrintStatistics("real Kinect (WG desk)", real);
  const SimulatedScene plain =
      RenderUnder("scenarios/scenes/kinect_glasses_room.yaml", "kinect_v1", 2);
  const SimulatedScene sim =
      RenderUnder("scenarios/scenes/kinect_glasses_room.yaml", "kinect_v1_real", 2);
  WriteTable("sensor-realism-kinect",
             "Kinect v1: the WG desk (`wg_transparent_objects_kinect_sample`) against "
             "`scenarios/scenes/kinect_glasses_room.yaml` frames 0-1, not asserted",
             KinectRows(real, plain, sim, false));
}

// The depth inside the glasses, real (the real frame's depth in the simulated glasses' masks, the
// glasses standing at the authors' estimated poses) or simulated: the share of the mask without
// depth, and of the pixels with depth the share within 1 cm of the glass's first surface (a
// surface return; the rest is the background seen through).
struct GlassDepth {
  double invalid = 0.0, on_surface = 0.0;
};
GlassDepth GlassDepthIn(const cv::Mat& depth, const cv::Mat& mask, const cv::Mat& ideal) {
  int pixels = 0, missing = 0, valid = 0, on_surface = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      if (mask.at<std::uint8_t>(y, x) == 0) continue;
      ++pixels;
      const float z = depth.at<float>(y, x);
      if (!(z > 0.0f)) {
        ++missing;
        continue;
      }
      ++valid;
      if (std::abs(z - ideal.at<float>(y, x)) < 0.01f) ++on_surface;
    }
  }
  return {pixels > 0 ? double(missing) / pixels : 0.0,
          valid > 0 ? double(on_surface) / valid : 0.0};
}

// scenarios/scenes/kinect_wg_desk.yaml is the real frame's own view (scripts/wg_desk_view.py: the
// desk plane, the camera and the things' places measured from the frame's depth): its depth agrees
// with the real frame's pixel by pixel where both have depth, and `kinect_v1_real` (set on this
// view since session 18) falls inside the real ranges of the rows marked asserted.
TEST(SensorRealismCalibration, KinectV1RealFallsInTheRealRangeOnTheRealView) {
  const FrameStatistics real = RealKinect();
  PrintStatistics("real Kinect (WG desk)", real);
  const datasets::Observation obs = testing::LoadWgObservation();
  const SimulatedScene plain = RenderUnder("scenarios/scenes/kinect_wg_desk.yaml", "kinect_v1", 2);
  const SimulatedScene sim =
      RenderUnder("scenarios/scenes/kinect_wg_desk.yaml", "kinect_v1_real", 2);
  for (std::size_t f = 0; f < sim.depth.size(); ++f) {
    std::vector<double> gap;
    int both = 0, real_only = 0;
    for (int y = 0; y < obs.depth.rows; ++y) {
      for (int x = 0; x < obs.depth.cols; ++x) {
        const float zr = obs.depth.at<float>(y, x), zs = sim.depth[f].at<float>(y, x);
        if (!(zr > 0.0f)) continue;
        if (!(zs > 0.0f)) {
          ++real_only;
          continue;
        }
        ++both;
        gap.push_back(std::abs(static_cast<double>(zs) - zr));
      }
    }
    ASSERT_GT(both, 0);
    std::sort(gap.begin(), gap.end());
    const double median = gap[gap.size() / 2];
    const double within_2cm =
        static_cast<double>(std::lower_bound(gap.begin(), gap.end(), 0.02) - gap.begin()) /
        gap.size();
    std::printf(
        "kinect_wg_desk frame %zu: %d pixels with depth in both, %d in the real frame only; "
        "|sim - real| median %.4f m, within 2 cm %.3f, 90 %% %.4f m\n",
        f, both, real_only, median, within_2cm, gap[gap.size() * 9 / 10]);
    // Measured: median 6.6 mm, 0.76 within 2 cm (most of the rest is the user's legs under the
    // desk's near edge, not modelled: the simulated floor lies 0.6 m beyond them). The camera 2 cm
    // higher gives 14 mm and 0.71, its target 1.5 cm further (0.9 deg) 10.2 mm and 0.70.
    EXPECT_LT(median, 0.01) << f;
    EXPECT_GT(within_2cm, 0.73) << f;
  }
  WriteTable("sensor-realism-kinect-desk",
             "Kinect v1: the WG desk against `scenarios/scenes/kinect_wg_desk.yaml` (its own view) "
             "frames 0-1",
             KinectRows(real, plain, sim, true));
  // The glasses among the scene's instances (the props are instances too).
  std::ostringstream md;
  md << "The glasses on the real view: the real frame's depth inside the simulated glasses' masks "
        "(the authors' estimated poses) against the simulated depth, frames 0-1\n\n"
     << "| glass | statistic | real | plain preset | `_real` preset | asserted |\n"
     << "|---|---|---|---|---|---|\n";
  const char* const glasses[] = {"tall_glass", "cup"};
  auto mask_of = [](const datasets::GroundTruth& t, int obj_id) {
    for (const datasets::GtInstance& g : t.instances)
      if (g.obj_id == obj_id) return g.mask_visib;
    ADD_FAILURE() << "no instance of object " << obj_id;
    return cv::Mat(t.depth_ideal.size(), CV_8UC1, cv::Scalar(0));
  };
  // One column's range of a statistic over the frames.
  auto range = [](const std::vector<GlassDepth>& v, double GlassDepth::*field) {
    std::vector<double> values;
    for (const GlassDepth& g : v) values.push_back(g.*field);
    return RangeOf(values, 3);
  };
  for (std::size_t i = 0; i < 2; ++i) {
    const int obj_id = datasets::MakeLibraryObject(glasses[i]).id;
    std::vector<GlassDepth> in_real, in_plain, in_sim;
    for (std::size_t f = 0; f < sim.truth.size(); ++f) {
      const datasets::GroundTruth& t = sim.truth[f];
      const cv::Mat mask = mask_of(t, obj_id);
      in_real.push_back(GlassDepthIn(obs.depth, mask, t.depth_ideal));
      in_plain.push_back(GlassDepthIn(plain.depth[f], mask_of(plain.truth[f], obj_id),
                                      plain.truth[f].depth_ideal));
      in_sim.push_back(GlassDepthIn(sim.depth[f], mask, t.depth_ideal));
      if (i == 0) {
        // The tall glass (the cup holds a yellow note whose paper returns depth: not asserted).
        // Measured: real 0.86 without depth, none of the rest on the surface; `_real` 0.80-0.81
        // and 0.01 (the scattering spots set on the D435 frames gave 0.59 and 0.55-0.60).
        EXPECT_NEAR(in_sim.back().invalid, in_real.back().invalid, 0.1) << f;
        EXPECT_LT(in_sim.back().on_surface, in_real.back().on_surface + 0.1) << f;
      }
    }
    for (const auto& [statistic, field, asserted] :
         {std::tuple{"share of the mask without depth", &GlassDepth::invalid,
                     i == 0 ? "yes, within 0.1" : "no (a paper note inside)"},
          std::tuple{"of the pixels with depth, within 1 cm of the glass surface",
                     &GlassDepth::on_surface, i == 0 ? "yes, at most real + 0.1" : "no"}}) {
      md << "| " << glasses[i] << " | " << statistic << " | " << range(in_real, field) << " | "
         << range(in_plain, field) << " | " << range(in_sim, field) << " | " << asserted << " |\n";
    }
  }
  WriteBlock("sensor-realism-kinect-glass", md.str());
}

// Acquisition realism (issue 20 item 2): the room and the 3-D clutter of
// scenarios/scenes/kinect_glasses_room.yaml against the bare desk of kinect_glasses.yaml, both
// under kinect_v1_real, on the whole-frame statistics the sensor knobs alone do not reach (the
// invalid fraction and the Canny density of the real WG frame). Printed and written to
// docs/realism.md; asserted: the room scene lies nearer the real frame on both (the mean over its
// frames), which is what the props are for.
TEST(SensorRealismCalibration, RoomAndClutterMoveTheKinectFrameTowardTheReal) {
  const FrameStatistics real = RealKinect();
  // One frame each (frame 0) keeps the test under 5 s; frames 1-3 spread as frame 0 (docs).
  const SimulatedScene bare =
      RenderUnder("scenarios/scenes/kinect_glasses.yaml", "kinect_v1_real", 1);
  const SimulatedScene room =
      RenderUnder("scenarios/scenes/kinect_glasses_room.yaml", "kinect_v1_real", 1);
  auto mean = [](const SimulatedScene& s, auto get) {
    double sum = 0.0;
    for (const FrameStatistics& f : s.frames) sum += get(f);
    return sum / static_cast<double>(s.frames.size());
  };
  auto values = [](const SimulatedScene& s, auto get) {
    std::vector<double> v;
    for (const FrameStatistics& f : s.frames) v.push_back(get(f));
    return v;
  };
  std::vector<Row> rows;
  auto add = [&](const std::string& name, double real_value, auto get, int digits, bool asserted) {
    Row r;
    r.statistic = name;
    r.real = Fixed(real_value, digits);
    r.plain = RangeOf(values(bare, get), digits);
    r.sim = RangeOf(values(room, get), digits);
    r.asserted = asserted;
    const double before = std::abs(mean(bare, get) - real_value);
    const double after = std::abs(mean(room, get) - real_value);
    r.inside = after < before;
    if (asserted) {
      EXPECT_LT(after, before) << name << ": the room scene is not nearer the real frame";
    }
    rows.push_back(r);
  };
  add(
      "whole-frame invalid fraction", real.holes.invalid_fraction,
      [](const FrameStatistics& f) { return f.holes.invalid_fraction; }, 4, true);
  add(
      "Canny edge density", real.rgb.canny_density,
      [](const FrameStatistics& f) { return f.rgb.canny_density; }, 4, true);
  add(
      "holes (connected components)", real.holes.holes,
      [](const FrameStatistics& f) { return static_cast<double>(f.holes.holes); }, 0, false);
  std::ostringstream md;
  md << "Kinect v1 under `kinect_v1_real`: the WG desk against `kinect_glasses.yaml` (bare desk) "
        "and `kinect_glasses_room.yaml` (room and clutter), frame 0 of each\n\n"
     << "| statistic | real | bare desk | room + clutter | room nearer the real | asserted |\n"
     << "|---|---|---|---|---|---|\n";
  for (const Row& r : rows)
    md << "| " << r.statistic << " | " << r.real << " | " << r.plain << " | " << r.sim << " | "
       << (r.inside ? "yes" : "**no**") << " | " << (r.asserted ? "yes" : "no") << " |\n";
  WriteBlock("kinect-room", md.str());
}

// The four ClearGrasp frames: each statistic's range is the four frames' [min, max]; the hole-size
// shares widened by two standard errors of the simulated share's binomial sampling.
TEST(SensorRealismCalibration, RealsenseD435RealFallsInTheRealRange) {
  std::vector<FrameStatistics> real;
  for (const char* id : kD435Frames) {
    real.push_back(RealD435(id));
    PrintStatistics(std::string("real D435 ") + id, real.back());
  }
  const SimulatedScene plain =
      RenderUnder("scenarios/scenes/d435_bottles.yaml", "realsense_d435", 2);
  const SimulatedScene sim =
      RenderUnder("scenarios/scenes/d435_bottles.yaml", "realsense_d435_real", 2);
  std::vector<Row> rows;
  auto add = [&](const std::string& name, auto get, int digits, bool asserted, bool share) {
    std::vector<double> r, p, v;
    for (const FrameStatistics& f : real) r.push_back(get(f));
    for (const FrameStatistics& f : plain.frames) p.push_back(get(f));
    for (const FrameStatistics& f : sim.frames) v.push_back(get(f));
    double lo = *std::min_element(r.begin(), r.end()), hi = *std::max_element(r.begin(), r.end());
    if (share) {
      double tolerance = 0.0;
      for (std::size_t i = 0; i < v.size(); ++i)
        tolerance = std::max(tolerance, 2.0 * std::sqrt(v[i] * (1.0 - v[i]) /
                                                        std::max(1, sim.frames[i].holes.holes)));
      lo = std::max(0.0, lo - tolerance);
      hi += tolerance;
    }
    Row row;
    row.statistic = name;
    row.real = RangeOf(r, digits);
    row.plain = RangeOf(p, digits);
    row.sim = RangeOf(v, digits);
    row.range = Fixed(lo, digits) + "-" + Fixed(hi, digits);
    row.asserted = asserted;
    row.inside = std::all_of(v.begin(), v.end(), [&](double x) { return x >= lo && x <= hi; });
    if (asserted) {
      EXPECT_TRUE(row.inside) << name << ": " << row.sim << " outside " << row.range;
    }
    rows.push_back(row);
  };
  add(
      "RGB flat-patch noise (DN)", [](const FrameStatistics& f) { return f.rgb.flat_noise_dn; }, 2,
      true, false);
  add(
      "RGB edge width, 10-90 % (px)", [](const FrameStatistics& f) { return f.rgb.edge_width_px; },
      2, true, false);
  add(
      "RGB edge core, 25-75 % rise (px)",
      [](const FrameStatistics& f) { return f.rgb.edge_core_width_px; }, 2, true, false);
  add(
      "RGB edge's largest one-pixel step, of the step",
      [](const FrameStatistics& f) { return f.rgb.edge_peak_step; }, 3, true, false);
  add(
      "Canny edge density", [](const FrameStatistics& f) { return f.rgb.canny_density; }, 4, false,
      false);
  add(
      "invalid fraction outside the transparent objects",
      [](const FrameStatistics& f) { return f.holes.invalid_fraction; }, 4, true, false);
  add(
      "holes outside the transparent objects",
      [](const FrameStatistics& f) { return static_cast<double>(f.holes.holes); }, 0, true, false);
  for (int b = 0; b < datasets::kHoleSizeBins; ++b) {
    add(
        std::string("share of holes of ") + datasets::HoleSizeBinName(b) + " px",
        [b](const FrameStatistics& f) { return f.holes.hole_share[b]; }, 3, true, true);
  }
  WriteTable("sensor-realism-d435",
             "RealSense D435: the four ClearGrasp frames (`cleargrasp_real_val_d435`, resized to "
             "848x480) against `scenarios/scenes/d435_bottles.yaml` frames 0-1",
             rows);
}

}  // namespace
}  // namespace glassbench::sim

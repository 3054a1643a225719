// Rendering cost of one 640x480 Kinect v1 frame: three glass objects (glass, wine_glass, bottle) on
// a wood-textured table. BM_RenderFullFrame: RGB (4 spp Whitted, every sample on every pixel or
// adaptively, RgbOptions::adaptive) + sensor depth (model A) + all ground truth through Renderer,
// on 1 and 2 threads, with the RGB samples per pixel taken and the adaptive image's difference to
// the image of every sample as counters; BM_AdaptiveThreshold the same for the RGB stage over
// RgbOptions::adaptive_threshold; BM_RenderSensorVariant: the same frame from a depth-only
// sensor, and with the IR camera's own image. BM_EmbreePrimaryRays16: the raw rtcIntersect16
// rate of the primary rays of the same scene (SENSORS.md quotes about 30 Mrays/s on one core),
// with Embree's default (incoherent, /0) and its coherent (/1) intersect context, 2-3x faster for
// camera rays; BM_EmbreePrimaryRays1 the same rays one by one (rtcIntersect1).
// BM_RealismFullFrame / BM_RealismStage: the sensor-realism stages' cost (kinect_v1 against
// kinect_v1_real in the same run, and each stage alone).
// BM_DepthModel: the sensor-depth stage under depth model A and model B (issue 21), both sensors.
// BM_PrimaryPass16: the same rays through RayScene::Intersect16, the primary pass of the RGB image
// (packets in the default context plus the double-precision hits the integrator shades), to
// compare with the raw rates (the target of issue 3: at least half; docs/simulator.md says why
// the renderer does not use the coherent context). "hits" counts the rays of a pass that hit
// something: the same in all four.

#include <embree3/rtcore.h>

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <tbb/task_arena.h>
#include <opencv2/core.hpp>

#include "glassbench/datasets/object_library.h"
#include "glassbench/simulator/renderer.h"
#include "glassbench/simulator/sampler.h"
#include "glassbench/simulator/sensor_realism.h"

namespace {

namespace sim = glassbench::sim;

const std::vector<glassbench::datasets::ObjectModel>& Models() {
  static const std::vector<glassbench::datasets::ObjectModel> models = {
      glassbench::datasets::MakeLibraryObject("glass"),
      glassbench::datasets::MakeLibraryObject("wine_glass"),
      glassbench::datasets::MakeLibraryObject("bottle")};
  return models;
}

// Three glasses on a wooden table, 0.85 m from the camera, seen by `preset`.
sim::SceneDescription BenchDescription(const std::string& preset = "kinect_v1") {
  sim::SceneDescription d;
  d.objects = {"glass", "wine_glass", "bottle"};
  d.seed = 2012;
  d.table.texture.kind = sim::TextureKind::kWood;
  d.table.texture.color = Eigen::Vector3d(0.55, 0.38, 0.20);
  d.camera.distance = Eigen::Vector2d(0.85, 0.85);
  d.sensor = sim::MakeSensorPreset(preset);
  return d;
}

sim::Scene BenchScene() { return sim::SceneSampler(Models(), BenchDescription()).Sample(0); }

// The frame of the 4 spp renderer with every sample on every pixel (RgbOptions::adaptive false),
// rendered once: the reference of the adaptive images' error counters; its material map tells
// the glass pixels (GroundTruth::material_class 1).
const sim::RenderedFrame& FullSamplingFrame() {
  static const sim::RenderedFrame frame = [] {
    sim::RenderOptions options;
    options.rgb.adaptive = false;
    return sim::Renderer(Models(), options).Render(BenchScene(), 1, 0, 7);
  }();
  return frame;
}

// Counters of `rgb` against FullSamplingFrame's: the RGB samples per pixel taken (`spp`) and, per
// channel (B, G, R as stored), the mean and the 99th percentile of the absolute difference in
// 8-bit levels over all pixels and over the glass pixels (`glass_...`), and the root mean square
// difference over the three channels (`rmse`, `glass_rmse`).
void ErrorCounters(const cv::Mat& rgb, const sim::RgbStats& stats, benchmark::State& state) {
  const sim::RenderedFrame& full = FullSamplingFrame();
  const cv::Mat& reference = full.observation.rgb;
  const cv::Mat& material = full.ground_truth.material_class;
  state.counters["spp"] = stats.SamplesPerPixel();
  for (const bool glass_only : {false, true}) {
    std::array<std::array<std::int64_t, 256>, 3> histogram{};
    std::array<double, 3> sum{};
    double sum_squares = 0.0;
    std::int64_t n = 0;
    for (int y = 0; y < rgb.rows; ++y) {
      for (int x = 0; x < rgb.cols; ++x) {
        if (glass_only && material.at<std::uint8_t>(y, x) != 1) continue;
        ++n;
        const cv::Vec3b a = rgb.at<cv::Vec3b>(y, x), b = reference.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c) {
          const int d = std::abs(static_cast<int>(a[c]) - static_cast<int>(b[c]));
          ++histogram[c][d];
          sum[c] += d;
          sum_squares += d * d;
        }
      }
    }
    static const char* const kChannel[] = {"B", "G", "R"};
    const std::string prefix = glass_only ? "glass_" : "";
    state.counters[prefix + "rmse"] = n > 0 ? std::sqrt(sum_squares / (3.0 * n)) : 0.0;
    for (int c = 0; c < 3; ++c) {
      std::int64_t below = 0;
      int p99 = 0;
      while (p99 < 255 && (below += histogram[c][p99]) < (99 * n + 99) / 100) ++p99;
      state.counters[prefix + "mean_" + kChannel[c]] = n > 0 ? sum[c] / n : 0.0;
      state.counters[prefix + "p99_" + kChannel[c]] = p99;
    }
  }
}

// range(0): threads; range(1): 1 adaptive sampling (the default), 0 every sample on every pixel
// (RgbOptions::adaptive false, the image of issue 3).
void BM_RenderFullFrame(benchmark::State& state) {
  sim::RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.rgb.adaptive = state.range(1) != 0;
  FullSamplingFrame();  // rendered before the timing
  const sim::Renderer renderer(Models(), options);
  const sim::Scene scene = BenchScene();
  sim::RenderedFrame frame;
  for (auto _ : state) {
    frame = renderer.Render(scene, 1, 0, 7);
    benchmark::DoNotOptimize(frame.observation.rgb.data);
  }
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  ErrorCounters(frame.observation.rgb, frame.rgb_stats, state);
}
BENCHMARK(BM_RenderFullFrame)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "adaptive"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The RGB stage alone with adaptive sampling at range(1) tenths of a level of
// RgbOptions::adaptive_threshold (1 thread): the speed/error trade-off behind the default.
void BM_AdaptiveThreshold(benchmark::State& state) {
  sim::RenderOptions options;
  options.threads = 1;
  options.render_depth = options.render_ground_truth = false;
  options.rgb.adaptive = true;
  options.rgb.adaptive_threshold = static_cast<double>(state.range(0)) / 10.0;
  FullSamplingFrame();
  const sim::Renderer renderer(Models(), options);
  const sim::Scene scene = BenchScene();
  sim::RenderedFrame frame;
  for (auto _ : state) {
    frame = renderer.Render(scene, 1, 0, 7);
    benchmark::DoNotOptimize(frame.observation.rgb.data);
  }
  ErrorCounters(frame.observation.rgb, frame.rgb_stats, state);
}
BENCHMARK(BM_AdaptiveThreshold)
    ->Arg(0)
    ->Arg(20)
    ->Arg(40)
    ->Arg(60)
    ->Arg(80)
    ->Arg(120)
    ->Arg(2550)
    ->ArgName("threshold_x10")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same frame from other sensors (range(1)): 0 a depth-only sensor (the scene's sensor.rgb
// false: no RGB integrator; depth and ground truth as in BM_RenderFullFrame), 1 the full frame plus
// the IR camera's own image (sensor.ir_camera.image true: dots, ambient, noise). Against
// BM_RenderFullFrame in the same run: the depth-only speed-up and the IR image's cost.
void BM_RenderSensorVariant(benchmark::State& state) {
  sim::RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  const int variant = static_cast<int>(state.range(1));
  const sim::Renderer renderer(Models(), options);
  sim::Scene scene = BenchScene();
  if (variant == 0) scene.sensor.rgb = false;
  if (variant == 1) scene.sensor.ir.render = true;
  for (auto _ : state) {
    sim::RenderedFrame frame = renderer.Render(scene, 1, 0, 7);
    benchmark::DoNotOptimize(frame.observation.depth.data);
  }
  state.SetLabel(variant == 0 ? "depth_only" : "full_with_ir_image");
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderSensorVariant)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "variant"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// One stage of the frame alone (range(0): threads, range(1): 0 RGB with every sample on every
// pixel, 1 ground truth, 2 sensor depth, 3 RGB with every area-light stratum on every pixel
// sample, RgbOptions::primary_area_light_samples = 0, against the default 1, 4 RGB with adaptive
// sampling, 5 the same with coherent camera packets, 6 RGB with the straight shadow rays of before
// issue 21, RgbOptions::refracted_shadow_rays = false, against 0's refracted ones, 7 RGB with
// RenderOptions::max_bounces 8, the default before issue 21, against 0's 16), each including
// the per-frame
// SetScene (instance BVH commit), to see where the time goes.
void BM_RenderStage(benchmark::State& state) {
  sim::RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  const int stage = static_cast<int>(state.range(1));
  options.render_rgb = stage == 0 || stage >= 3;
  options.render_ground_truth = stage == 1;
  options.render_depth = stage == 2;
  if (stage == 3) options.rgb.primary_area_light_samples = 0;
  options.rgb.adaptive = stage == 4 || stage == 5;
  options.rgb.coherent_camera_packets = stage == 5;
  options.rgb.refracted_shadow_rays = stage != 6;
  if (stage == 7) options.max_bounces = 8;
  const sim::Renderer renderer(Models(), options);
  const sim::Scene scene = BenchScene();
  for (auto _ : state) {
    sim::RenderedFrame frame = renderer.Render(scene, 1, 0, 7);
    benchmark::DoNotOptimize(frame.observation.rgb.data);
  }
  static const char* const kNames[] = {"rgb",
                                       "ground_truth",
                                       "depth",
                                       "rgb_all_area_rays",
                                       "rgb_adaptive",
                                       "rgb_adaptive_coherent",
                                       "rgb_straight_shadows",
                                       "rgb_8_bounces"};
  state.SetLabel(kNames[stage]);
}
BENCHMARK(BM_RenderStage)
    ->ArgsProduct({{1, 2}, {0, 1, 2, 3, 4, 5, 6, 7}})
    ->ArgNames({"threads", "stage"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Depth model B (depth_model_b.h, issue 21) against model A in the same run: the depth stage
// alone through the Renderer (SetScene included), range(0) threads, range(1) 0 model A, 1 model B,
// range(2) 0 kinect_v1 (640x480), 1 realsense_d435 (848x480). Model B renders the IR image (two
// for the D435) and matches it: its ratio to model A is the cost of matching as the sensor does
// (issue 21's target: within 3x).
void BM_DepthModel(benchmark::State& state) {
  sim::RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  options.render_rgb = false;
  options.render_ground_truth = false;
  options.render_depth = true;
  const sim::Renderer renderer(Models(), options);
  sim::SceneDescription d = BenchDescription(state.range(2) == 0 ? "kinect_v1" : "realsense_d435");
  d.sensor.depth.model =
      state.range(1) == 0 ? sim::DepthModelKind::kAnalytic : sim::DepthModelKind::kMatched;
  const sim::Scene scene = sim::SceneSampler(Models(), d).Sample(0);
  for (auto _ : state) {
    sim::RenderedFrame frame = renderer.Render(scene, 1, 0, 7);
    benchmark::DoNotOptimize(frame.observation.depth.data);
  }
  state.SetLabel(std::string(state.range(2) == 0 ? "kinect_v1" : "realsense_d435") + " model " +
                 (state.range(1) == 0 ? "a" : "b"));
}
BENCHMARK(BM_DepthModel)
    ->ArgsProduct({{1, 2}, {0, 1}, {0, 1}})
    ->ArgNames({"threads", "model", "sensor"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Sensor realism (sensor_realism.h, issue 20): the whole frame under the plain kinect_v1 preset
// (range(1) 0) and under kinect_v1_real (1: RGB chain, depth stages, depth in the IR camera
// registered into the RGB camera), on 1 and 2 threads; their ratio is the realism's cost per frame.
void BM_RealismFullFrame(benchmark::State& state) {
  sim::RenderOptions options;
  options.threads = static_cast<int>(state.range(0));
  const bool real = state.range(1) == 1;
  const sim::Renderer renderer(Models(), options);
  sim::Scene scene = BenchScene();
  if (real) scene.sensor = sim::MakeSensorPreset("kinect_v1_real");
  for (auto _ : state) {
    sim::RenderedFrame frame = renderer.Render(scene, 1, 0, 7);
    benchmark::DoNotOptimize(frame.observation.depth.data);
  }
  state.SetLabel(real ? "kinect_v1_real" : "kinect_v1");
}
BENCHMARK(BM_RealismFullFrame)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "real"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Each realism stage alone on the images of the plain frame (kinect_v1_real's values, the stages
// it leaves off at a study's values below), on the
// calling thread plus the stages' own parallel loops (datasets::ParallelFor, 2 threads here): 0
// gains + blur, 1 Bayer mosaic + shot/read noise + demosaicing, 2 JPEG round trip (quality 95), 3
// the whole RGB chain, 4 lateral noise, 5 window-correlated noise, 6 edge holes, 7 speckle holes, 8
// low-albedo dropouts, 9 registration (RegisterDepth of a 640x480 depth image), 10 residual lens
// distortion (ApplyLensDistortion of the linear image, k1 -0.12, k2 0.03).
void BM_RealismStage(benchmark::State& state) {
  static const sim::RenderedFrame plain = [] {
    sim::RenderOptions options;
    options.threads = 2;
    return sim::Renderer(Models(), options).Render(BenchScene(), 1, 0, 7);
  }();
  const int stage = static_cast<int>(state.range(0));
  sim::SensorRig rig = sim::MakeSensorPreset("kinect_v1_real");
  sim::RgbRealismOptions rgb = rig.rgb_realism;
  rgb.exposure_jitter = 0.1;
  rgb.white_balance_jitter = 0.05;
  rgb.jpeg_quality = 95;
  sim::DepthRealismOptions depth = rig.depth_realism;
  // The stages the preset leaves off are measured at a study's values: window-correlated noise and
  // dropouts, and (off since session 18) edge holes and speckles at session 16's preset values.
  depth.correlated_noise_px = 0.1;
  depth.dropout_ir_signal = 0.05;
  depth.edge_hole_px = 1.0;
  depth.speckle_density = 0.00016;
  depth.speckle_exponent = 1.6;
  depth.speckle_max_px = 1000;
  const cv::Mat& image = plain.observation.rgb;
  const cv::Mat& z = plain.observation.depth;
  const sim::CameraIntrinsics k = plain.observation.intrinsics;
  const double fb = k.fx * rig.depth.baseline;
  const cv::Mat linear = sim::SrgbToLinearDn(image);
  tbb::task_arena arena(2);
  for (auto _ : state) {
    arena.execute([&] {
      cv::Mat lost;
      switch (stage) {
        case 0: {
          cv::Mat m;
          cv::multiply(linear, cv::Scalar(1.05, 1.0, 0.97), m);
          benchmark::DoNotOptimize(
              sim::BlurOptics(m, rgb.blur_sigma_px, rgb.blur_halo_sigma_px, rgb.blur_halo_weight)
                  .data);
          break;
        }
        case 1: {
          cv::Mat mosaic = sim::BayerMosaicRggb(linear);
          sim::AddShotReadNoise(mosaic, rgb.shot_gain_e_per_dn, rgb.read_noise_dn, 3);
          benchmark::DoNotOptimize(sim::DemosaicRggb(mosaic).data);
          break;
        }
        case 2:
          benchmark::DoNotOptimize(sim::JpegRoundTrip(image, 95).data);
          break;
        case 3:
          benchmark::DoNotOptimize(sim::ApplyRgbRealism(image, k, rgb, 3).data);
          break;
        case 4:
          benchmark::DoNotOptimize(
              sim::LateralNoise(z, k, 1.0, 3, nullptr, depth.lateral_noise_correlation_px).data);
          break;
        case 5:
          benchmark::DoNotOptimize(sim::CorrelatedDisparityNoise(z, fb, 0.1, 9, 0.125, 3).data);
          break;
        case 6:
          benchmark::DoNotOptimize(sim::EdgeHoles(z, fb, depth, 3, &lost).data);
          break;
        case 7:
          benchmark::DoNotOptimize(sim::SpeckleHoles(z, depth, 3, &lost).data);
          break;
        case 8:
          benchmark::DoNotOptimize(
              sim::LowAlbedoDropouts(z, plain.observation.ir, 0.05, 3, &lost).data);
          break;
        case 9:
          benchmark::DoNotOptimize(sim::RegisterDepth(z, cv::Mat(), cv::Mat(), rig.ir.intrinsics,
                                                      rig.camera, rig.ir.rgb_from_ir)
                                       .depth.data);
          break;
        case 10:
          benchmark::DoNotOptimize(
              sim::ApplyLensDistortion(linear, k, {-0.12, 0.03, 0.0, 0.0, 0.0}).data);
          break;
      }
    });
  }
  static const char* const kNames[] = {"gains_blur",   "bayer_noise_demosaic", "jpeg",
                                       "rgb_chain",    "lateral_noise",        "correlated_noise",
                                       "edge_holes",   "speckle_holes",        "dropouts",
                                       "registration", "lens_distortion"};
  state.SetLabel(kNames[stage]);
}
BENCHMARK(BM_RealismStage)->DenseRange(0, 10)->Unit(benchmark::kMillisecond)->UseRealTime();

// The benchmark scene set in a Renderer (nothing rendered) and its camera rays, row by row.
struct PrimaryRays {
  static sim::RenderOptions NothingToRender() {
    sim::RenderOptions options;
    options.threads = 1;
    options.render_rgb = options.render_depth = options.render_ground_truth = false;
    return options;
  }
  const sim::Renderer renderer{Models(), NothingToRender()};
  const sim::Scene scene = BenchScene();
  std::vector<Eigen::Vector3d> directions;

  RTCScene EmbreeScene() const {
    return static_cast<RTCScene>(renderer.ray_scene().RawEmbreeScene());
  }
  std::vector<Eigen::Vector3f> FloatDirections() const {
    std::vector<Eigen::Vector3f> out;
    for (const Eigen::Vector3d& d : directions) out.push_back(d.cast<float>());
    return out;
  }

  PrimaryRays() {
    renderer.Render(scene, 1, 0, 7);  // sets the Embree scene
    const sim::CameraIntrinsics& k = scene.sensor.camera;
    const Eigen::Matrix3d& r = scene.world_from_cam.rotation;
    for (int y = 0; y < k.height; ++y) {
      for (int x = 0; x < k.width; ++x)
        directions.push_back(
            r * Eigen::Vector3d((x - k.cx) / k.fx, (y - k.cy) / k.fy, 1.0).normalized());
    }
  }
};

void BM_EmbreePrimaryRays16(benchmark::State& state) {
  const bool coherent = state.range(0) != 0;
  const PrimaryRays primary;
  const RTCScene embree_scene = primary.EmbreeScene();
  const sim::CameraIntrinsics& k = primary.scene.sensor.camera;
  const Eigen::Vector3d& c = primary.scene.world_from_cam.translation;
  const std::vector<Eigen::Vector3f> dirs = primary.FloatDirections();
  std::int64_t rays = 0;
  std::int64_t hits = 0;
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    if (coherent) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int py = 0; py < k.height; py += 4) {
      for (int px = 0; px < k.width; px += 4) {
        alignas(64) int valid[16];
        alignas(64) RTCRayHit16 rh;
        for (int i = 0; i < 16; ++i) {
          const int x = px + i % 4, y = py + i / 4;
          valid[i] = -1;
          const Eigen::Vector3f& d = dirs[static_cast<std::size_t>(y * k.width + x)];
          rh.ray.org_x[i] = static_cast<float>(c.x());
          rh.ray.org_y[i] = static_cast<float>(c.y());
          rh.ray.org_z[i] = static_cast<float>(c.z());
          rh.ray.dir_x[i] = d.x();
          rh.ray.dir_y[i] = d.y();
          rh.ray.dir_z[i] = d.z();
          rh.ray.tnear[i] = 0.0f;
          rh.ray.tfar[i] = 1e30f;
          rh.ray.time[i] = 0.0f;
          rh.ray.mask[i] = ~0u;
          rh.ray.id[i] = 0;
          rh.ray.flags[i] = 0;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect16(valid, embree_scene, &context, &rh);
        for (int i = 0; i < 16; ++i) hits += rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        rays += 16;
      }
    }
  }
  benchmark::DoNotOptimize(hits);
  state.counters["Mrays/s"] =
      benchmark::Counter(static_cast<double>(rays) * 1e-6, benchmark::Counter::kIsRate);
  state.counters["hits"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_EmbreePrimaryRays16)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same rays one at a time (rtcIntersect1), as the depth model and the glass paths of the RGB
// image trace theirs: what packets would gain there.
void BM_EmbreePrimaryRays1(benchmark::State& state) {
  const PrimaryRays primary;
  const RTCScene embree_scene = primary.EmbreeScene();
  const Eigen::Vector3d& c = primary.scene.world_from_cam.translation;
  const std::vector<Eigen::Vector3f> dirs = primary.FloatDirections();
  std::int64_t rays = 0;
  std::int64_t hits = 0;
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (const Eigen::Vector3f& d : dirs) {
      RTCRayHit rh;
      rh.ray.org_x = static_cast<float>(c.x());
      rh.ray.org_y = static_cast<float>(c.y());
      rh.ray.org_z = static_cast<float>(c.z());
      rh.ray.dir_x = d.x();
      rh.ray.dir_y = d.y();
      rh.ray.dir_z = d.z();
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = 1e30f;
      rh.ray.time = 0.0f;
      rh.ray.mask = ~0u;
      rh.ray.id = 0;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(embree_scene, &context, &rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      ++rays;
    }
  }
  benchmark::DoNotOptimize(hits);
  state.counters["Mrays/s"] =
      benchmark::Counter(static_cast<double>(rays) * 1e-6, benchmark::Counter::kIsRate);
  state.counters["hits"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_EmbreePrimaryRays1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PrimaryPass16(benchmark::State& state) {
  const PrimaryRays primary;
  const sim::RayScene& rays = primary.renderer.ray_scene();
  const sim::CameraIntrinsics& k = primary.scene.sensor.camera;
  const Eigen::Vector3d& c = primary.scene.world_from_cam.translation;
  const std::vector<Eigen::Vector3d>& dirs = primary.directions;
  Eigen::Vector3d origins[16], directions[16];
  bool valid[16];
  sim::SurfaceHit hits[16];
  for (int i = 0; i < 16; ++i) origins[i] = c, valid[i] = true;
  std::int64_t rays_traced = 0;
  std::int64_t hit_count = 0;
  for (auto _ : state) {
    for (int py = 0; py < k.height; py += 4) {
      for (int px = 0; px < k.width; px += 4) {
        for (int i = 0; i < 16; ++i) {
          directions[i] = dirs[static_cast<std::size_t>((py + i / 4) * k.width + px + i % 4)];
        }
        rays.Intersect16(origins, directions, valid, hits);
        for (int i = 0; i < 16; ++i) hit_count += hits[i].hit();
        rays_traced += 16;
      }
    }
  }
  benchmark::DoNotOptimize(hit_count);
  state.counters["Mrays/s"] =
      benchmark::Counter(static_cast<double>(rays_traced) * 1e-6, benchmark::Counter::kIsRate);
  state.counters["hits"] = static_cast<double>(hit_count) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PrimaryPass16)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

#include "glassbench/simulator/renderer.h"
#include "glassbench/datasets/ground_truth.h"

#include <tbb/task_arena.h>
#include <opencv2/core.hpp>

#include <string>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/parallel.h"
#include "glassbench/simulator/depth_model_b.h"
#include "glassbench/simulator/ir_camera.h"
#include "glassbench/simulator/random.h"
#include "glassbench/simulator/sensor_realism.h"

namespace glassbench::sim {

struct Renderer::Arena {
  tbb::task_arena arena;
};

bool RenderOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (samples_per_pixel < 1) {
    return fail("samples_per_pixel must be >= 1 (got " + std::to_string(samples_per_pixel) + ")");
  }
  if (max_bounces < 0) {
    return fail("max_bounces must be >= 0 (got " + std::to_string(max_bounces) + ")");
  }
  if (threads < 0) return fail("threads must be >= 0 (got " + std::to_string(threads) + ")");
  if (ground_truth.canvas_margin < 0.0) {
    return fail("ground_truth.canvas_margin must be >= 0 (got " +
                std::to_string(ground_truth.canvas_margin) + ")");
  }
  RgbOptions r = rgb;
  r.samples_per_pixel = samples_per_pixel;
  r.max_bounces = max_bounces;
  std::string rgb_error;
  if (!r.IsValid(&rgb_error)) return fail("rgb: " + rgb_error);
  std::string depth_error;
  if (!depth.IsValid(&depth_error)) return fail("depth: " + depth_error);
  return true;
}

Renderer::Renderer(const std::vector<datasets::ObjectModel>& models, RenderOptions options)
    : options_(std::move(options)) {
  std::string error;
  if (!options_.IsValid(&error)) throw Error("RenderOptions", error);
  options_.rgb.samples_per_pixel = options_.samples_per_pixel;
  options_.rgb.max_bounces = options_.max_bounces;
  arena_ = std::make_unique<Arena>();
  if (options_.threads > 0) arena_->arena.initialize(options_.threads);
  RayOptions ray_options;
  ray_options.isa = options_.isa;
  ray_options.threads = options_.threads;
  arena_->arena.execute([&] { rays_ = std::make_unique<RayScene>(models, ray_options); });
}

Renderer::~Renderer() = default;

SensorDepthImages Renderer::RenderRealisticDepth(const Scene& scene, std::uint64_t frame_seed,
                                                 cv::Mat* registration_mask) const {
  const SensorRig& rig = scene.sensor;
  const std::uint64_t depth_seed = HashValues({frame_seed, HashTag("depth")});
  if (!rig.registration.enabled && !rig.depth_realism.Enabled()) {
    return RenderDepthOfModel(RaySceneTracer(*rays_), scene, depth_seed, options_.depth,
                              &depth_workspace_);
  }
  std::string error;
  if (!rig.registration.IsValid(&error)) throw Error("sensor.registration", error);
  // With registration the depth is the IR camera's: the same world seen from its own pose with its
  // own intrinsics (the projector then sits at the baseline beside the IR camera, as on the
  // device).
  Scene ir_scene;
  const Scene* depth_scene = &scene;
  if (rig.registration.enabled) {
    ir_scene = scene;
    ir_scene.world_from_cam = scene.world_from_cam * rig.ir.rgb_from_ir;
    ir_scene.sensor.camera = rig.ir.intrinsics;
    depth_scene = &ir_scene;
  }
  SensorDepthImages depth = RenderDepthOfModel(RaySceneTracer(*rays_), *depth_scene, depth_seed,
                                               options_.depth, &depth_workspace_);
  const CameraIntrinsics& k = depth_scene->sensor.camera;
  // With registration the scattered speckle holes are cut into the registered image, where their
  // size distribution is measured on the real frame (docs/realism.md): cut into the IR image,
  // holes of a few pixels are closed by the reprojection's splatting at 525 / 609 px.
  DepthRealismOptions before = rig.depth_realism;
  if (rig.registration.enabled) before.speckle_density = 0.0;
  const std::uint64_t realism_seed = HashValues({frame_seed, HashTag("depth_realism")});
  const DepthRealismResult real =
      ApplyDepthRealism(depth.depth, depth.ir, k, k.fx * rig.depth.baseline, rig.depth.window_px,
                        rig.depth.subpixel, before, realism_seed);
  if (rig.depth_realism.Enabled()) {
    using datasets::DepthFailReason;
    depth.depth = real.depth;
    if (!real.lateral_source.empty()) {
      // A pixel that took a neighbour's depth takes its fail reason (and its IR) with it.
      cv::Mat reason = depth.fail_reason.clone();
      cv::Mat ir = depth.ir.empty() ? cv::Mat() : depth.ir.clone();
      const int w = reason.cols;
      for (int y = 0; y < reason.rows; ++y) {
        for (int x = 0; x < w; ++x) {
          const int i = real.lateral_source.at<int>(y, x);
          reason.at<std::uint8_t>(y, x) = depth.fail_reason.at<std::uint8_t>(i / w, i % w);
          if (!ir.empty()) ir.at<float>(y, x) = depth.ir.at<float>(i / w, i % w);
        }
      }
      depth.fail_reason = reason;
      if (!ir.empty()) depth.ir = ir;
    }
    auto mark = [&](const cv::Mat& lost, DepthFailReason reason) {
      if (!lost.empty()) depth.fail_reason.setTo(static_cast<int>(reason), lost);
    };
    mark(real.lost_edge, DepthFailReason::kOcclusionBand);
    mark(real.lost_speckle, DepthFailReason::kDecorrelation);
    mark(real.lost_dark, DepthFailReason::kWeakSignal);
  }
  if (!rig.registration.enabled) return depth;
  // The believed extrinsics: the true ones composed with the calibration error.
  const Eigen::Vector3d r = rig.registration.rotation_error;
  const Rigid3d error_pose(
      r.norm() > 0.0 ? datasets::AxisAngle(r.normalized(), r.norm()) : Eigen::Matrix3d::Identity(),
      rig.registration.translation_error);
  const RegisteredDepth registered =
      RegisterDepth(depth.depth, depth.fail_reason, depth.ir, rig.ir.intrinsics, rig.camera,
                    rig.ir.rgb_from_ir * error_pose);
  SensorDepthImages out;
  out.depth = registered.depth;
  out.ir = registered.ir;
  out.fail_reason = registered.fail_reason;
  // Holes of the reprojection where the IR camera measured something: occlusion shadows (the
  // half-window band's code, a depth discontinuity's loss); outside the IR field: no surface.
  const cv::Mat shadow =
      registered.shadow & (out.fail_reason == static_cast<int>(datasets::DepthFailReason::kValid));
  out.fail_reason.setTo(static_cast<int>(datasets::DepthFailReason::kOcclusionBand), shadow);
  out.fail_reason.setTo(static_cast<int>(datasets::DepthFailReason::kNoSurface),
                        registered.outside);
  *registration_mask = registered.outside;
  if (rig.depth_realism.speckle_density > 0.0) {
    cv::Mat lost;
    out.depth = SpeckleHoles(out.depth, rig.depth_realism, HashValues({realism_seed, 6}), &lost);
    out.fail_reason.setTo(static_cast<int>(datasets::DepthFailReason::kDecorrelation), lost);
  }
  return out;
}

RenderedFrame Renderer::Render(const Scene& scene, int scene_id, int im_id,
                               std::uint64_t seed) const {
  std::string error;
  if (!scene.sensor.camera.IsValid(&error)) throw Error("scene.sensor.camera", error);
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t frame_seed =
      HashValues({seed, static_cast<std::uint64_t>(scene_id), static_cast<std::uint64_t>(im_id)});
  RenderedFrame frame;
  datasets::Observation& obs = frame.observation;
  obs.scene_id = scene_id;
  obs.im_id = im_id;
  obs.intrinsics = scene.sensor.camera;
  obs.world_from_cam = scene.world_from_cam;
  obs.sensor = scene.sensor.name;
  arena_->arena.execute([&] {
    rays_->SetScene(scene);
    // The three stages read the scene only and write their own images: run them side by side, so
    // that one stage's serial parts and the tail of its last parallel loop overlap the others'
    // work (each image is the same whatever runs where: its numbers are pure functions of the
    // pixel).
    datasets::GroundTruth ground_truth;
    SensorDepthImages depth;
    IrCameraImages ir_camera;
    const bool ir_image = options_.render_depth && scene.sensor.ir.render;
    // The oracle sensor (DepthSensorOptions::ideal_depth) reads the ground truth's ideal depth.
    const bool ideal_depth = options_.render_depth && scene.sensor.depth.ideal_depth;
    cv::Mat ideal;  // its depth when the ground truth has none
    datasets::ParallelInvoke(
        [&] {
          if (options_.render_rgb && scene.sensor.rgb) {
            obs.rgb = RenderRgb(*rays_, options_.rgb, HashValues({frame_seed, HashTag("rgb")}),
                                &frame.rgb_stats);
            obs.rgb = ApplyRgbRealism(obs.rgb, scene.sensor.camera, scene.sensor.rgb_realism,
                                      HashValues({frame_seed, HashTag("rgb_realism")}));
          }
        },
        [&] {
          if (options_.render_ground_truth) {
            ground_truth = ComputeGroundTruth(*rays_, scene_id, im_id, options_.ground_truth);
          }
          if (ideal_depth && ground_truth.depth_ideal.empty()) {
            GroundTruthOptions depth_only;  // per-pixel images only
            depth_only.instances = false;
            ideal = ComputeGroundTruth(*rays_, scene_id, im_id, depth_only).depth_ideal;
          }
        },
        [&] {
          if (options_.render_depth) {
            depth = RenderRealisticDepth(scene, frame_seed, &obs.depth_ignore_mask);
          }
        },
        [&] {
          if (ir_image) {
            ir_camera = RenderIrCameraImage(*rays_, HashValues({frame_seed, HashTag("ir_camera")}),
                                            options_.depth);
          }
        });
    if (ideal_depth) {
      depth.depth = ideal.empty() ? ground_truth.depth_ideal.clone() : ideal;
      depth.fail_reason = cv::Mat(depth.depth.size(), CV_8UC1,
                                  cv::Scalar(static_cast<int>(datasets::DepthFailReason::kValid)));
      depth.fail_reason.setTo(static_cast<int>(datasets::DepthFailReason::kNoSurface),
                              depth.depth <= 0.0f);
      // Even the oracle measures only up to the sensor's far limit (the depth PNGs' range is
      // chosen from it).
      const cv::Mat far = depth.depth > static_cast<float>(scene.sensor.depth.z_max);
      depth.fail_reason.setTo(static_cast<int>(datasets::DepthFailReason::kOutOfRange), far);
      depth.depth.setTo(0.0f, far);
    }
    if (options_.render_ground_truth) frame.ground_truth = std::move(ground_truth);
    if (options_.render_depth) {
      obs.depth = std::move(depth.depth);
      obs.ir = std::move(depth.ir);
      frame.ground_truth.fail_reason = std::move(depth.fail_reason);
    }
    if (ir_image) {
      obs.ir_pattern = std::move(ir_camera.pattern);
      obs.ir_intrinsics = scene.sensor.ir.intrinsics;
      obs.rgb_from_ir = scene.sensor.ir.rgb_from_ir;
    }
  });
  datasets::GroundTruth& gt = frame.ground_truth;
  gt.scene_id = scene_id;
  gt.im_id = im_id;
  if (!options_.render_ground_truth) {
    const Rigid3d cam_from_world = scene.world_from_cam.Inverse();
    for (const PlacedObject& o : scene.objects) {
      datasets::GtInstance inst;
      inst.obj_id = o.obj_id;
      inst.cam_from_obj = cam_from_world * o.world_from_obj;
      gt.instances.push_back(inst);
    }
  }
  if (!obs.depth.empty()) CountValidDepth(obs.depth, &gt);
  return frame;
}

}  // namespace glassbench::sim

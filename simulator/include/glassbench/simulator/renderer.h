#pragma once
// The rendering entry point: one frame of a concrete Scene (scene.h) as a sensor Observation (RGB
// by rgb_integrator.h, sensor depth and IR by depth model A of depth_model.h, the IR camera's own
// image by ir_camera.h) and its exact
// GroundTruth (ground_truth.h), all from one Embree scene whose model BVHs are built once, in the
// constructor, and instanced per frame.
//
// Determinism (DESIGN.md): every random number is a pure function of (seed, scene_id, im_id, pixel,
// sample, dimension), work is split into tiles with datasets::ParallelFor into pre-sized buffers,
// and every rendering thread runs with flush-to-zero / denormals-are-zero; the same scene and seed
// give the same bytes with any number of threads.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/ground_truth.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/rgb_integrator.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

struct RenderOptions {
  // Sub-pixel samples of the RGB image (stratified, rgb_integrator.h); 4 (2x2) smooths edges at a
  // quarter of the cost of 16. Replaces rgb.samples_per_pixel.
  int samples_per_pixel = 4;
  // Longest chain of reflections/refractions after the camera ray; 8 crosses two glasses (four
  // walls, two interfaces each), but near a silhouette the light runs along a thin wall by total
  // internal reflection: 8 cut those paths and left the rims too dark (the edge gradient
  // correlation with a 1024-spp Cycles reference 0.84, with 16 0.95, Cycles at 16 spp 0.94;
  // docs/pathtrace.md, bias (d)). 24 gives what 16 gives. Replaces rgb.max_bounces.
  int max_bounces = 16;
  // Threads of the rendering arena and of Embree's BVH builds; 0 = all cores. Results never depend
  // on it.
  int threads = 0;
  // false: Observation::rgb stays empty (so it does too when the scene's sensor has no RGB
  // camera, SensorRig::rgb false).
  bool render_rgb = true;
  // false: Observation::depth, ir, ir_pattern and GroundTruth::fail_reason stay empty. The IR
  // camera's image (ir_pattern, ir_camera.h) is rendered when the scene's sensor asks for it
  // (IrCameraOptions::render).
  bool render_depth = true;
  bool render_ground_truth = true;  // false: GroundTruth holds only ids and poses
  std::string isa;                  // Embree ISA ("" = default, "avx2", ...; see RayOptions)
  RgbOptions rgb;                   // the other RGB integrator settings (exposure, noise, ...)
  DepthModelOptions depth;          // sensor depth model A (depth_model.h)
  GroundTruthOptions ground_truth;  // canvas margin, which GT parts

  // False with a message naming the field, its value and the rule broken.
  bool IsValid(std::string* error) const;
};

struct RenderedFrame {
  datasets::Observation observation;   // what the estimator may see
  datasets::GroundTruth ground_truth;  // what only reports and tests may see
  RgbStats rgb_stats;  // the RGB samples taken (RgbOptions::adaptive); zeros without RGB
};

class Renderer {
 public:
  // Builds one BVH per model; `models` must outlive the renderer. Throws Error for invalid options.
  Renderer(const std::vector<datasets::ObjectModel>& models, RenderOptions options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders `scene` as image (scene_id, im_id) from root `seed`; the per-frame seed is a hash of
  // (seed, scene_id, im_id). Calls from several threads are serialised (one Embree scene). Throws
  // Error for an object without a model or invalid intrinsics.
  RenderedFrame Render(const Scene& scene, int scene_id, int im_id, std::uint64_t seed) const;

  const RenderOptions& options() const { return options_; }
  // The Embree scene of the last Render (benchmarks time raw rays on it).
  const RayScene& ray_scene() const { return *rays_; }

 private:
  // The sensor depth of `scene` with its sensor-realism stages (SensorRig::depth_realism) and,
  // with SensorRig::registration, computed in the IR camera and registered into the RGB camera;
  // `registration_mask` gets the registration border then (Observation::depth_ignore_mask).
  SensorDepthImages RenderRealisticDepth(const Scene& scene, std::uint64_t frame_seed,
                                         cv::Mat* registration_mask) const;

  RenderOptions options_;
  std::unique_ptr<RayScene> rays_;
  struct Arena;  // the tbb::task_arena of `threads` (TBB stays out of this header)
  std::unique_ptr<Arena> arena_;
  mutable std::mutex mutex_;
  // Scratch of the sensor depth kept from frame to frame (guarded by mutex_).
  mutable DepthWorkspace depth_workspace_;
};

}  // namespace glassbench::sim

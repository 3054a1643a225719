#pragma once
// The RGB image of a scene by Whitted ray tracing (Whitted 1980): at a dielectric surface the ray
// splits into a Fresnel-weighted reflected and refracted ray (total internal reflection sends all
// of it back), with Beer-Lambert absorption over the path inside the glass; diffuse and
// Phong-specular surfaces are shaded by the point lights and stratified samples of the area lights,
// with shadow rays that pass through glass, multiplied by its Fresnel transmittance and absorption,
// refracted at each interface (RgbOptions::refracted_shadow_rays: the light arrives where the bent
// path still reaches it; no caustics). Rays that leave the scene see the sky
// colour; area lights are visible in reflections and through glass (they are the highlights of
// glass), point lights give a Blinn-Phong highlight weighted by the Fresnel reflectance on glass.
// Beyond the first glass hits the tree is pruned deterministically to its stronger branches
// (RgbOptions::split_depth), and surfaces seen through glass get one shadow ray to an area light
// per pixel sample, the samples of a pixel taking turns over its strata
// (RgbOptions::secondary_area_light_samples; primary_area_light_samples does the same for the
// surfaces the camera sees).
//
// Every random number (sub-pixel jitter, area-light samples, sensor noise) is a pure function of
// (seed, pixel, sample, dimension): the same seed gives the same image whatever the number of
// threads. Rows (RayTracer) or 16x16 tiles (RayScene) are rendered with
// datasets::ParallelFor(Ranges), with flush-to-zero and denormals-are-zero on every thread.

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "glassbench/simulator/optics.h"
#include "glassbench/simulator/ray_scene.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::sim {

struct RgbOptions {
  // Sub-pixel samples per pixel, stratified on a jittered ceil(sqrt(n))^2 grid. 4 (2x2) smooths
  // edges at a quarter of 16's cost.
  int samples_per_pixel = 4;
  // Longest chain of reflections and refractions after the camera ray. 8 lets a ray cross the four
  // walls of a glass in front of a glass and come out (each wall is two interfaces); 16 also
  // follows the light that total internal reflection guides along a thin wall near a silhouette
  // (RenderOptions::max_bounces, docs/pathtrace.md bias (d)).
  int max_bounces = 16;
  // A branch whose weight (product of Fresnel factors and absorption, max over RGB) falls below
  // this is not traced; 1e-3 is below the 8-bit quantisation of a white surface after gamma.
  double min_weight = 1e-3;
  // Phong exponent of the point-light highlight on glass (glass is much smoother than the default
  // Material::shininess of 30; 400 gives a highlight of a few pixels).
  double dielectric_highlight_exponent = 400.0;
  // Linear radiance that maps to white before the sRGB encoding.
  double exposure = 1.0;
  // Additive Gaussian sensor noise on the encoded values, standard deviation in units of the 8-bit
  // range (0.01 = 2.55 levels; off by default, so that images compare exactly).
  bool noise = false;
  double noise_sigma = 0.01;
  // Metres a secondary ray starts off its surface (Embree's float precision is about 1e-7 m at 1
  // m).
  double ray_epsilon = 1e-5;
  // Glass interfaces a shadow ray passes before it counts as blocked.
  int max_shadow_interfaces = 16;
  // Shadow rays through glass (docs/pathtrace.md, bias (a)). true: refracted at each interface as
  // the light's path traced backwards, with the Fresnel and Beer factors of that path; the light
  // arrives only where the bent path still reaches it: an area light's parallelogram, or a point
  // light within shadow_refraction_tolerance_deg of its direction (weight 1 up to the tolerance,
  // falling linearly to 0 at twice it). Glass that bends the light away (stems, bases, thick
  // walls, rims the light grazes) then casts a dark shadow, thin walls a light one. The straight
  // rays of false (Whitted's usual shadow rays: not refracted, Fresnel and Beer only)
  // met the inner surface at the outer angle: false total internal reflection beyond 41.8 deg, a
  // black shadow with a bright hole where the light met the walls steeply (docs/pathtrace.md: the
  // glass shadow of its point-light scene 0.08 of the lit surround straight, 0.26 refracted, Cycles
  // 0.42 with caustics). Neither makes the caustics: the light that glass focuses elsewhere.
  bool refracted_shadow_rays = true;
  // Degrees: how far a refracted shadow ray may point off a point light and still count as
  // reaching it. A point light has no size; this stands for the spread a real lamp and the
  // surface's roughness give the light through glass. 1 deg: a 3 mm glass pane or a 0.5 mm PET
  // wall of 32 mm radius deflect by far less, a wine glass's stem by tens of degrees.
  double shadow_refraction_tolerance_deg = 1.0;
  // The ray tree of glass (Whitted's full tree made the glass pixels 87 % of a frame's cost).
  // Dielectric hits at a depth below `split_depth` (the camera ray's hit is depth 0) trace both the
  // Fresnel-weighted reflected and refracted ray, and so do deeper ones whose weaker branch keeps a
  // path weight of at least `split_min_weight`; other deep hits trace on only the stronger branch
  // (the reflection under total internal reflection), while the weaker one looks one ray far: the
  // sky or an area light it sees unblocked is added exactly (the highlights of glass), and when it
  // would end on a surface the stronger branch carries its share instead (a deterministic stand-in
  // for Russian roulette). The defaults keep what makes glass look like glass: the reflections on
  // its outside, the background refracted through it, the reflections of the bright lights off
  // its inner walls (even the 4 % ones of the first two hits), the dark rims of total internal
  // reflection. On the benchmark frame of render_benchmark.cc they cut the secondary ray queries
  // from 2.15 M to 1.30 M and leave 92 of 307200 pixels more than 10 (at most 27) of 255 levels
  // off the full tree's image; split_min_weight 0.05 instead made 2400 pixels, up to 94 levels,
  // darker (lost reflections of the area light). split_depth = max_bounces or split_min_weight = 0
  // trace the full tree.
  int split_depth = 2;
  double split_min_weight = 0.02;
  // Area-light shadow rays of a shading point after the first bounce (a surface seen through
  // glass or in a mirror), instead of AreaLight::samples; 0 = AreaLight::samples. The samples of a
  // pixel take turns over the light's strata (sample s takes the strata s * n, ..., s * n + n - 1
  // modulo AreaLight::samples), so that 4 samples per pixel with 1 ray each still see all 4
  // strata of a 4-sample light: the soft shadows seen through glass keep their mean and get a
  // little noisier (at most 14 levels on the benchmark frame), at a quarter of the shadow rays.
  int secondary_area_light_samples = 1;
  // The same for the surfaces the camera rays hit (depth 0). 1 (the default) sends one ray per
  // pixel sample, the 4 samples of a pixel on the 4 strata of a 4-sample light: the usual one light
  // sample per camera sample of path tracers; 0 = AreaLight::samples rays per pixel sample. One ray
  // keeps the soft shadows' mean and makes them noisier (4 rays a pixel instead of 16: on the
  // benchmark frame of render_benchmark.cc 3221 of 921600 channel values differ from 0's by more
  // than 5 levels, at most 22, all in the penumbrae) for less RGB time (BM_RenderStage rgb against
  // rgb_all_area_rays in the same run: 0.70-0.87 of 0's time over four runs, 1 and 2 threads).
  int primary_area_light_samples = 1;

  // Adaptive sampling (the Embree path, RenderRgb(RayScene); the RayTracer reference path always
  // takes every sample). After Mitchell's contrast-driven refinement ("Generating antialiased
  // images at low sampling densities", SIGGRAPH 1987), the idea behind Cycles' adaptive sampling
  // and PBRT's variance-driven samplers: every pixel first takes sample 0 only; a pixel takes the
  // remaining samples 1 .. samples_per_pixel - 1 (the very samples and random numbers of the
  // non-adaptive image, summed in the same order) when the first pass shows, in its 3x3
  // neighbourhood, a change of surface (an edge: nothing, table, wall or another object instance,
  // glass silhouettes included) or a contrast: some neighbour's sample-0 value differs from its
  // own by at least `adaptive_threshold` 8-bit levels in some channel, after exposure and sRGB
  // encoding (texture gradients, the refracted background of glass, the noise of the one-ray soft
  // shadows, the highlights). A refined pixel is the non-adaptive pixel (bit for bit on the test
  // frames; Embree may resolve a ray on a shared edge differently in a packet with fewer active
  // rays); the others keep their sample 0, a jittered point of the first cell of the sample grid.
  // false (the library's default, so that the images of code calling the Renderer directly stay
  // those of every sample; `glassbench render` and suites turn it on): every pixel takes every
  // sample.
  bool adaptive = false;
  // 8-bit levels (of 255) of neighbour contrast from which a pixel takes all its samples; 0
  // refines every pixel (the image is then byte-identical to the non-adaptive one), 255 only the
  // edges. 6: on the benchmark frame of render_benchmark.cc the difference to the image with
  // every sample stays within the bound docs/simulator.md (Speed) accepts, mean < 1 level and
  // 99th percentile <= 8 levels per channel, overall and on glass, with a margin (0.65 and 6).
  double adaptive_threshold = 6.0;
  // The camera-ray packets of the Embree path in Embree's coherent intersect context
  // (RayScene::Intersect16's `coherent`; the shadow packets stay incoherent: the coherent
  // rtcOccluded16 of Embree 3.13.5 once looped forever, docs/simulator.md).
  bool coherent_camera_packets = false;

  // False with a message naming the field, its value and the rule when an option is unusable.
  bool IsValid(std::string* error) const;
};

// What an Embree-path render did (RgbOptions::adaptive): the samples it took.
struct RgbStats {
  std::int64_t pixels = 0;
  std::int64_t samples = 0;         // camera samples traced, all pixels together
  std::int64_t refined_pixels = 0;  // pixels that took more than sample 0 (all when !adaptive)
  cv::Mat refined;  // adaptive only: CV_8UC1, 1 where the pixel took all its samples, else 0
  double SamplesPerPixel() const { return pixels > 0 ? static_cast<double>(samples) / pixels : 0; }
};

// Linear RGB radiance along one ray, the Whitted recursion. `pixel_key` and `sample` key the random
// numbers (area-light samples); the camera ray is depth 0.
Eigen::Vector3d TraceRadiance(const RayTracer& tracer, const Scene& scene,
                              const RgbOptions& options, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction, std::uint64_t seed,
                              std::uint64_t pixel_key = 0, int sample = 0);

// The linear radiance image, CV_32FC3 in BGR channel order, averaged over the samples of each
// pixel, of scene.sensor.camera at scene.world_from_cam. Throws Error for invalid options or
// intrinsics.
cv::Mat RenderRgbLinear(const RayTracer& tracer, const Scene& scene, const RgbOptions& options,
                        std::uint64_t seed);

// Linear CV_32FC3 radiance -> CV_8UC3 BGR: times exposure, clamped, sRGB-encoded, plus the optional
// sensor noise keyed by (seed, pixel, channel), rounded.
cv::Mat EncodeRgb(const cv::Mat& linear_bgr, const RgbOptions& options, std::uint64_t seed);

// The RGB image, CV_8UC3 BGR (Observation::rgb): EncodeRgb(RenderRgbLinear(...)).
cv::Mat RenderRgb(const RayTracer& tracer, const Scene& scene, const RgbOptions& options,
                  std::uint64_t seed);

// The same linear image of rays.scene() (its camera, pose, lights and environment) traced on the
// Embree scene directly, without the virtual RayTracer: the camera rays of each 4x4 pixel block
// and sample go out as one rtcIntersect16 packet, and the shadow rays of their opaque hits as one
// rtcOccluded16 packet per light sample; a shadow ray through glass collects all its glass
// surfaces in one traversal (RayScene::VisitDielectricHits) where the RayTracer version walks
// through them hit by hit; glass paths and everything after the first bounce are traced ray by
// ray. Same random numbers and the same arithmetic as RenderRgbLinear(RaySceneTracer(rays), ...):
// the images agree except where a packet and a single ray resolve an edge differently or a shadow
// ray's hit-by-hit walk, restarting just off each surface, sees a surface differently.
cv::Mat RenderRgbLinear(const RayScene& rays, const RgbOptions& options, std::uint64_t seed,
                        RgbStats* stats = nullptr);

// What the Renderer calls: EncodeRgb(RenderRgbLinear(rays, ...)). `stats`, when given, receives
// the samples taken.
cv::Mat RenderRgb(const RayScene& rays, const RgbOptions& options, std::uint64_t seed,
                  RgbStats* stats = nullptr);

}  // namespace glassbench::sim

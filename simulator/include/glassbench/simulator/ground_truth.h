#pragma once
// Exact ground truth of one frame from the same Embree scene the images are rendered from: primary
// rays through pixel centres (camera.h: the centre of pixel (u, v) is at (u, v)), traced 16 at a
// time with RayScene::Intersect16.
//
//  - depth_ideal: Z along the optical axis (not the ray length), metres, 0 where no surface;
//  - normals: the visible surface's shading normal (out of the solid) in the camera frame, 0 where
//    no surface;
//  - material_class: 1 where the visible surface has a dielectric material, 0 where it is an opaque
//    material of an object (also the label of a partly transparent one), 255 on the table, the wall
//    and the background (no object);
//  - per instance (Scene::objects order): cam_from_obj; mask = the whole silhouette (rays against
//    that instance alone), mask_visib = pixels whose first hit is that instance; px_count_all
//    counts the silhouette on a canvas enlarged by `canvas_margin` on every side, as BOP's
//    calc_gt_info does, so that visib_fract counts the part cut off by the image border as not
//    visible; bbox_obj is the silhouette's box on that canvas (it may start at negative x, y or
//    reach past the image), bbox_visib the visible mask's box.
// fail_reason is left empty (the depth model fills it); px_count_valid needs the sensor depth:
// CountValidDepth sets it afterwards.
//
// Runs datasets::ParallelForRanges over tiles into pre-sized buffers: the result does not depend on
// the number of threads. Call it inside a tbb::task_arena to bound the threads.

#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/ground_truth.h"
#include "glassbench/simulator/ray_scene.h"

namespace glassbench::sim {

struct GroundTruthOptions {
  bool instances = true;  // masks, boxes and pixel counts per instance
  bool per_pixel = true;  // depth_ideal, normals, material_class
  // The silhouette canvas extends the image by this fraction of its width (height) on the left and
  // right (top and bottom). 1.0 = a canvas of 3x3 images, as BOP renders for calc_gt_info; a
  // silhouette beyond it is clipped (an object that large is behind or around the camera).
  double canvas_margin = 1.0;
};

// The primary ray through image point (u, v) in the world frame: origin at the camera centre,
// unit direction.
void PrimaryRay(const Scene& scene, double u, double v, Eigen::Vector3d* origin,
                Eigen::Vector3d* direction);

// The ground truth of the scene last given to rays.SetScene. Material class codes as above.
datasets::GroundTruth ComputeGroundTruth(const RayScene& rays, int scene_id, int im_id,
                                         const GroundTruthOptions& options = {});

// Sets px_count_valid of every instance: silhouette pixels inside the image whose `sensor_depth`
// (CV_32FC1 metres) is > 0. Needs the instances' masks.
void CountValidDepth(const cv::Mat& sensor_depth, datasets::GroundTruth* gt);

constexpr std::uint8_t kMaterialBackground = 255;  // material_class of table, wall, nothing

}  // namespace glassbench::sim

#pragma once
// The depth image of one model alone at a pose: what the BOP toolkit's renderer.render_object gives
// VSD (bop_toolkit_lib/pose_error.py `vsd`), rendered with Embree.

#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/simulator/ray_scene.h"

namespace glassbench::sim {

// Z (camera frame, metres) of the first surface of the model of obj_id in `rays` (built over the
// models to render, their meshes as they are) at cam_from_obj, per pixel: the ray through the pixel
// centre (u, v) = (column, row), whose direction is ((u - cx) / fx, (v - cy) / fy, 1) (BOP's and
// glassbench's convention); 0 where the ray misses. CV_64FC1, k.height x k.width. Serial and
// deterministic; safe to call from several threads on one RayScene. Throws Error for an obj_id
// without a model.
// `box_in_obj`, when given, bounds the model (its vertices): only the pixels inside the projection
// of its corners are traced (the rest misses anyway), unless a corner lies behind the camera.
cv::Mat RenderModelDepth(const RayScene& rays, int obj_id, const datasets::Rigid3d& cam_from_obj,
                         const datasets::CameraIntrinsics& k,
                         const datasets::Aabb* box_in_obj = nullptr);

}  // namespace glassbench::sim

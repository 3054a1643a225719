#pragma once
// How well a model at a pose agrees with an observed depth image: the model's surface samples that
// face the camera are projected into the image and compared with the measured depth there (the
// free-space test of hypothesis verification, e.g. Aldoma et al., "A Global Hypotheses
// Verification Method for 3D Object Recognition", ECCV 2012, reduced to a per-sample count). A
// sample is an inlier when the measurement lies within the tolerance of its depth, a violation
// when the measurement lies farther (the camera sees through where the model claims a surface),
// occluded when it lies nearer (something in front, or the model's own other side), and unknown
// where there is no measurement (glass, shadows) or it projects outside the image. Depth-based
// methods score their hypotheses with it, so that a model larger than the observed object, which
// explains every observed point, still loses.
//
// Frames: the samples are in the object frame, cam_from_obj maps them into the camera frame of
// `depth` (OpenCV camera, metres).

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/camera.h"
#include "glassbench/datasets/rigid.h"
#include "glassbench/engine/point_cloud.h"

namespace glassbench::engine {

struct DepthAgreement {
  int inliers = 0;
  int violations = 0;
  int occluded = 0;
  int unknown = 0;  // no measurement, or outside the image
  // inliers / (inliers + violations): the fraction of the model's checkable visible surface that
  // the depth confirms, in [0, 1]; 0 when nothing could be checked.
  double Support() const {
    const int checked = inliers + violations;
    return checked > 0 ? static_cast<double>(inliers) / checked : 0.0;
  }
  // inliers / (inliers + violations + occluded): the fraction of the model's camera-facing
  // surface with a measurement that the depth confirms (occlusion counts against it), in [0, 1].
  double Confirmed() const {
    const int measured = inliers + violations + occluded;
    return measured > 0 ? static_cast<double>(inliers) / measured : 0.0;
  }
};

// Counts the samples of `model_in_obj` (points with unit normals, obj frame) that face the camera
// at `cam_from_obj` (n . (c - p) > 0 in the camera frame, c the origin), rounded to their nearest
// pixel of `depth` (CV_32FC1 metres, 0 = no measurement, of camera.width x camera.height), against
// the depth there with `tolerance_m` (metres, > 0). The model must have normals.
DepthAgreement MeasureDepthAgreement(const PointCloud& model_in_obj,
                                     const datasets::Rigid3d& cam_from_obj, const cv::Mat& depth,
                                     const datasets::CameraIntrinsics& camera, double tolerance_m);

}  // namespace glassbench::engine

#pragma once
// papers/002's S2 from a user-supplied network (specs/002.md section 4): an ONNX model read by
// OpenCV dnn (cv::dnn::readNetFromONNX) that maps an RGB image to per-pixel surface normals, the
// place of ClearGrasp's normal net. No model ships with glassbench and no default suite uses it.
//
// The model's contract: one input, the image as a 1 x 3 x H x W float blob, RGB order, values
// scaled to [0, 1] (times input_scale), at the observation's size or (input_width, input_height);
// one output with 3 channels, 1 x 3 x H' x W', the camera-frame normal (OpenCV axes: x right, y
// down, z forward) up to its length. The output is resized (bilinear) to the image and each pixel
// normalised; a pixel whose output is shorter than 1e-6 gets the zero normal (no surface).

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace glassbench::engine::xu2020 {

struct OnnxNormalOptions {
  std::string model_path;    // the .onnx file
  int input_width = 0;       // 0: the image's width
  int input_height = 0;      // 0: the image's height
  double input_scale = 1.0;  // the blob is RGB / 255 times this
};

class OnnxNormalEstimator {
 public:
  // Reads the model; throws Error naming the path for a missing, unreadable or invalid file.
  explicit OnnxNormalEstimator(const OnnxNormalOptions& options);
  ~OnnxNormalEstimator();
  OnnxNormalEstimator(const OnnxNormalEstimator&) = delete;
  OnnxNormalEstimator& operator=(const OnnxNormalEstimator&) = delete;

  // CV_32FC3 unit normals (or zero) of `bgr` (CV_8UC3, OpenCV order), its size. Throws Error when
  // the forward pass fails or the output is not 1 x 3 x H' x W'. Thread safe (one forward at a
  // time).
  cv::Mat Estimate(const cv::Mat& bgr) const;

 private:
  struct Impl;
  OnnxNormalOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassbench::engine::xu2020

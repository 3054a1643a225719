#include "methods/xu2020/onnx_normals.h"

#include <cmath>
#include <filesystem>
#include <mutex>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"

namespace glassbench::engine::xu2020 {

struct OnnxNormalEstimator::Impl {
  mutable std::mutex mutex;  // cv::dnn::Net::forward is not re-entrant
  mutable cv::dnn::Net net;
};

OnnxNormalEstimator::OnnxNormalEstimator(const OnnxNormalOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  const std::string where = "normal_model " + options.model_path;
  if (options.model_path.empty())
    throw Error("xu2020", "normals: onnx needs normal_model: PATH (an .onnx file)");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options.model_path, ec))
    throw Error(where, "no such file (expected an ONNX model: normals: onnx)");
  if (options.input_width < 0 || options.input_height < 0 ||
      (options.input_width == 0) != (options.input_height == 0))
    throw Error(where, "normal_model_width and normal_model_height must both be 0 or both > 0");
  try {
    impl_->net = cv::dnn::readNetFromONNX(options.model_path);
  } catch (const cv::Exception& e) {
    throw Error(where, "not a model OpenCV dnn can read (expected ONNX): " + std::string(e.what()));
  }
  if (impl_->net.empty()) throw Error(where, "OpenCV dnn read an empty network (expected ONNX)");
  impl_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  impl_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

OnnxNormalEstimator::~OnnxNormalEstimator() = default;

cv::Mat OnnxNormalEstimator::Estimate(const cv::Mat& bgr) const {
  const std::string where = "normal_model " + options_.model_path;
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw Error(where, "the image must be CV_8UC3 (got an empty or other image)");
  const cv::Size size =
      options_.input_width > 0 ? cv::Size(options_.input_width, options_.input_height) : bgr.size();
  const cv::Mat blob = cv::dnn::blobFromImage(bgr, options_.input_scale / 255.0, size, cv::Scalar(),
                                              /*swapRB=*/true, /*crop=*/false, CV_32F);
  cv::Mat out;
  {
    const std::lock_guard<std::mutex> lock(impl_->mutex);
    try {
      impl_->net.setInput(blob);
      out = impl_->net.forward().clone();
    } catch (const cv::Exception& e) {
      throw Error(where, "the forward pass failed: " + std::string(e.what()));
    }
  }
  if (out.dims != 4 || out.size[0] != 1 || out.size[1] != 3)
    throw Error(where, "the output must be 1 x 3 x H x W (got " + std::to_string(out.dims) +
                           " dimensions, " + std::to_string(out.dims >= 2 ? out.size[1] : 0) +
                           " channels)");
  const int h = out.size[2], w = out.size[3];
  std::vector<cv::Mat> planes;
  for (int c = 0; c < 3; ++c) planes.emplace_back(h, w, CV_32FC1, out.ptr<float>(0, c));
  cv::Mat normals;
  cv::merge(planes, normals);
  if (normals.size() != bgr.size())
    cv::resize(normals, normals, bgr.size(), 0.0, 0.0, cv::INTER_LINEAR);
  for (int y = 0; y < normals.rows; ++y) {
    cv::Vec3f* row = normals.ptr<cv::Vec3f>(y);
    for (int x = 0; x < normals.cols; ++x) {
      const double length = cv::norm(row[x]);
      row[x] = std::isfinite(length) && length > 1e-6 ? row[x] / static_cast<float>(length)
                                                      : cv::Vec3f(0.0f, 0.0f, 0.0f);
    }
  }
  return normals;
}

}  // namespace glassbench::engine::xu2020

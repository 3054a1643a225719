// xu2020's optional user-supplied normal network (engine/methods/xu2020/onnx_normals.h,
// specs/002.md section 4) on a tiny ONNX model the test writes itself (the protobuf wire format by
// hand: no model ships and no onnx package is installed): one 1x1 Conv from RGB to 3 channels with
// a known weight matrix and bias, so every pixel's normal has an analytic answer. Also: a missing,
// an empty and a malformed model file are clear errors, and the estimator's `normals: onnx` reads
// it.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "glassbench/datasets/object_library.h"
#include "glassbench/engine/registry.h"
#include "methods/xu2020/onnx_normals.h"
#include "methods/xu2020/xu2020.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

// ---- protobuf wire format (varints and length-delimited fields) --------------------------------

std::string Varint(std::uint64_t v) {
  std::string out;
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
  return out;
}
std::string IntField(int field, std::uint64_t v) { return Varint(field << 3 | 0) + Varint(v); }
std::string BytesField(int field, const std::string& bytes) {
  return Varint(field << 3 | 2) + Varint(bytes.size()) + bytes;
}

// onnx.proto: TensorProto {dims 1, data_type 2, name 8, raw_data 9}, FLOAT = 1.
std::string FloatTensor(const std::string& name, const std::vector<std::int64_t>& dims,
                        const std::vector<float>& values) {
  std::string t;
  for (std::int64_t d : dims) t += IntField(1, static_cast<std::uint64_t>(d));
  t += IntField(2, 1);
  t += BytesField(8, name);
  std::string raw(values.size() * sizeof(float), '\0');
  std::memcpy(raw.data(), values.data(), raw.size());  // little-endian, as ONNX stores it
  return t + BytesField(9, raw);
}

// ValueInfoProto {name 1, type 2: TypeProto {tensor_type 1: {elem_type 1, shape 2: {dim 1:
// {dim_value 1 | dim_param 2}}}}}; a dimension < 0 is symbolic.
std::string ValueInfo(const std::string& name, const std::vector<std::int64_t>& dims) {
  std::string shape;
  for (std::size_t i = 0; i < dims.size(); ++i) {
    shape += BytesField(1, dims[i] >= 0 ? IntField(1, static_cast<std::uint64_t>(dims[i]))
                                        : BytesField(2, "d" + std::to_string(i)));
  }
  const std::string tensor = IntField(1, 1) + BytesField(2, shape);
  return BytesField(1, name) + BytesField(2, BytesField(1, tensor));
}

// A model with one Conv (1x1 kernel): out[c] = sum_k W[c][k] in[k] + b[c], input "rgb" 1x3xHxW.
std::string ConvModel(const float (&w)[3][3], const float (&b)[3]) {
  // NodeProto {input 1, output 2, op_type 4, attribute 5}; AttributeProto {name 1, ints 8, type 20
  // (INTS = 7)}.
  const std::string kernel_shape =
      BytesField(1, "kernel_shape") + IntField(8, 1) + IntField(8, 1) + IntField(20, 7);
  const std::string node = BytesField(1, "rgb") + BytesField(1, "W") + BytesField(1, "B") +
                           BytesField(2, "normals") + BytesField(4, "Conv") +
                           BytesField(5, kernel_shape);
  std::vector<float> weights;
  for (const auto& row : w)
    for (float v : row) weights.push_back(v);
  // GraphProto {node 1, name 2, initializer 5, input 11, output 12}.
  const std::string graph = BytesField(1, node) + BytesField(2, "normals_from_rgb") +
                            BytesField(5, FloatTensor("W", {3, 3, 1, 1}, weights)) +
                            BytesField(5, FloatTensor("B", {3}, {b[0], b[1], b[2]})) +
                            BytesField(11, ValueInfo("rgb", {1, 3, -1, -1})) +
                            BytesField(12, ValueInfo("normals", {1, 3, -1, -1}));
  // ModelProto {ir_version 1, producer_name 2, graph 7, opset_import 8: {domain 1, version 2}}.
  return IntField(1, 7) + BytesField(2, "glassbench-test") + BytesField(7, graph) +
         BytesField(8, BytesField(1, "") + IntField(2, 11));
}

// The mapping of the test model: a rotation-like mix of the channels and a bias toward -z.
constexpr float kW[3][3] = {{0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, {0.5f, 0.0f, 0.0f}};
constexpr float kB[3] = {-0.2f, 0.1f, -1.0f};

Eigen::Vector3d Expected(const cv::Vec3b& bgr) {
  const Eigen::Vector3d rgb(bgr[2] / 255.0, bgr[1] / 255.0, bgr[0] / 255.0);
  Eigen::Vector3d n;
  for (int c = 0; c < 3; ++c)
    n[c] = kW[c][0] * rgb[0] + kW[c][1] * rgb[1] + kW[c][2] * rgb[2] + kB[c];
  return n.normalized();
}

cv::Mat TestImage() {
  cv::Mat bgr(24, 32, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  return bgr;
}

TEST(Xu2020OnnxNormals, AOneByOneConvGivesItsAnalyticNormalsAtEveryPixel) {
  const testing::ScratchDir dir("xu2020_onnx");
  testing::WriteText(dir / "conv.onnx", ConvModel(kW, kB));
  const xu2020::OnnxNormalEstimator net({(dir / "conv.onnx").string()});
  const cv::Mat bgr = TestImage();
  const cv::Mat normals = net.Estimate(bgr);
  ASSERT_EQ(normals.type(), CV_32FC3);
  ASSERT_EQ(normals.size(), bgr.size());
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3f n = normals.at<cv::Vec3f>(y, x);
      const Eigen::Vector3d want = Expected(bgr.at<cv::Vec3b>(y, x));
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(n[c], want[c], 1e-5) << x << "," << y << " c" << c;
    }
  }
  // A fixed input size: the output is resized back to the image (a uniform image stays uniform).
  xu2020::OnnxNormalOptions fixed{(dir / "conv.onnx").string(), 16, 12};
  const cv::Mat uniform(24, 32, CV_8UC3, cv::Scalar(40, 200, 90));
  const cv::Mat resized = xu2020::OnnxNormalEstimator(fixed).Estimate(uniform);
  ASSERT_EQ(resized.size(), uniform.size());
  const Eigen::Vector3d want = Expected(uniform.at<cv::Vec3b>(0, 0));
  const cv::Vec3f corner = resized.at<cv::Vec3f>(23, 31);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(corner[c], want[c], 1e-5);
}

TEST(Xu2020OnnxNormals, MissingEmptyAndMalformedModelsAreClearErrors) {
  const testing::ScratchDir dir("xu2020_onnx");
  GB_EXPECT_ERROR(xu2020::OnnxNormalEstimator({""}), "normal_model");
  const std::string missing = (dir / "missing.onnx").string();
  GB_EXPECT_ERROR(xu2020::OnnxNormalEstimator({missing}), missing, "no such file");
  GB_EXPECT_ERROR(xu2020::OnnxNormalEstimator({dir.path().string()}), "no such file");
  testing::WriteText(dir / "garbage.onnx", "this is not a protobuf \x01\x02\xff");
  GB_EXPECT_ERROR(xu2020::OnnxNormalEstimator({(dir / "garbage.onnx").string()}), "garbage.onnx",
                  "ONNX");
  const std::string good = ConvModel(kW, kB);
  testing::WriteText(dir / "truncated.onnx", good.substr(0, good.size() / 2));
  GB_EXPECT_ERROR(xu2020::OnnxNormalEstimator({(dir / "truncated.onnx").string()}),
                  "truncated.onnx");
  GB_EXPECT_ERROR(xu2020::OnnxNormalEstimator({(dir / "missing.onnx").string(), 16, 0}),
                  "missing.onnx");
}

TEST(Xu2020OnnxNormals, TheEstimatorReadsTheModelAtTrainAndNeedsNoOracle) {
  const testing::ScratchDir dir("xu2020_onnx");
  const Registry& registry = Registry::Default();
  datasets::ObjectModel model = datasets::MakeLibraryObject("heart");
  model.id = 1;
  datasets::CameraIntrinsics camera{600, 600, 16, 12, 32, 24};
  // No model file named: Train says which option is missing; a missing file names its path.
  GB_EXPECT_ERROR(registry.Create("xu2020/onnx-normals")->Train({{model}, camera, {}}),
                  "normal_model");
  auto with_model = [&](const std::string& path) {
    MethodOptions o = registry.DefaultOptions("xu2020/onnx-normals");
    o.Set("normal_model", OptionValue(path));
    return registry.Create("xu2020/onnx-normals", o);
  };
  const std::string missing = (dir / "none.onnx").string();
  GB_EXPECT_ERROR(with_model(missing)->Train({{model}, camera, {}}), missing);
  testing::WriteText(dir / "conv.onnx", ConvModel(kW, kB));
  std::unique_ptr<PoseEstimator> e = with_model((dir / "conv.onnx").string());
  e->Train({{model}, camera, {}});
  datasets::Observation obs;
  obs.intrinsics = camera;
  obs.rgb = TestImage();
  obs.depth = cv::Mat(24, 32, CV_32FC1, cv::Scalar(0.6f));
  obs.depth_ignore_mask = cv::Mat::zeros(24, 32, CV_8UC1);
  // No oracle inputs: the run completes and times its normals stage.
  const EstimationResult r = e->Estimate(obs);
  bool timed = false;
  for (const datasets::StageTime& s : r.stage_times) timed = timed || s.stage == "normals";
  EXPECT_TRUE(timed);
}

}  // namespace
}  // namespace glassbench::engine

// The IR camera's own image (ir_camera.h) against analytic answers: on a fronto-parallel white
// plane the dot pattern has the configured density (dot_count / (width height) per pixel) and
// contrast, each dot lies where the projector at projector_x along +x of the IR camera puts it (u =
// cx + fx (a + projector_x / Z)), the IR camera's offset from the RGB camera shows as the disparity
// fx b_rgb_ir / Z of a textured plane between the registered ir/ image and the IR camera's, the
// noise has the configured shot and read variance, and the image is the same with any thread count.

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/simulator/depth_model.h"
#include "glassbench/simulator/ir_camera.h"
#include "glassbench/simulator/ray_scene.h"
#include "sim_meshes.h"
#include "test_support.h"

namespace glassbench::sim {
namespace {

using datasets::ObjectModel;

// The Kinect preset cropped to width x rows, `height` metres above a white table, looking straight
// down (camera x = world x: the projector and the RGB camera lie toward +x of the IR camera).
Scene WhitePlaneScene(double height, int width, int rows) {
  Scene scene;
  scene.sensor = MakeSensorPreset("kinect_v1");
  scene.sensor.depth.noise = false;
  for (CameraIntrinsics* k : {&scene.sensor.camera, &scene.sensor.ir.intrinsics}) {
    k->width = width;
    k->height = rows;
    k->cx = 0.5 * (width - 1);
    k->cy = 0.5 * (rows - 1);
  }
  scene.sensor.ir.render = true;
  scene.sensor.ir.noise = false;
  scene.table.size = Eigen::Vector2d(20.0, 20.0);
  scene.table.texture.ir_albedo = 1.0;
  scene.world_from_cam = Rigid3d(datasets::AxisAngle(Eigen::Vector3d::UnitX(), std::numbers::pi),
                                 Eigen::Vector3d(0, 0, height));
  return scene;
}

// The white-card signal without the pattern at IR pixel (x, y) of WhitePlaneScene: cos / r^2 from
// the projector.
double Envelope(const Scene& scene, double height, int x, int y) {
  const IrCameraOptions& ir = scene.sensor.ir;
  const CameraIntrinsics& k = ir.intrinsics;
  const Eigen::Vector3d c_ir = scene.world_from_cam * ir.rgb_from_ir.translation;
  const Eigen::Vector3d p =
      c_ir + height * Eigen::Vector3d((x - k.cx) / k.fx, -(y - k.cy) / k.fy, -1.0);
  const Eigen::Vector3d c_projector = c_ir + Eigen::Vector3d(ir.projector_x, 0, 0);
  const double r = (p - c_projector).norm();
  return (height / r) / (r * r);
}

TEST(DotPattern, HasTheConfiguredDensityInProjectorAngles) {
  DotPatternOptions options;
  options.dot_count = 30000;
  const CameraIntrinsics k{580.0, 580.0, 319.5, 239.5, 640, 480};
  const DotPattern pattern(options, k);
  // 30000 dots over (640 / 580) x (480 / 580) tangent units: per square tangent unit ...
  const double density = 30000.0 / ((640.0 / 580.0) * (480.0 / 580.0));
  const std::vector<Eigen::Vector2d> dots = pattern.Dots(-0.6, -0.45, 0.6, 0.45);
  EXPECT_NEAR(dots.size() / (1.2 * 0.9), density, 0.01 * density);
  // ... and neighbours at least (1 - jitter) cells apart.
  double nearest = 1e9;
  for (std::size_t i = 0; i < 2000; ++i) {
    for (std::size_t j = i + 1; j < dots.size(); ++j)
      nearest = std::min(nearest, (dots[i] - dots[j]).norm());
  }
  EXPECT_GE(nearest, (1.0 - options.jitter) * pattern.cell() - 1e-12);
  EXPECT_LT(nearest, 0.7 * pattern.cell());
  // A dot's core is at full intensity, the space between dots at floor = (1 - C) / (1 + C).
  EXPECT_DOUBLE_EQ(pattern.Intensity(dots[10].x(), dots[10].y()), 1.0);
  EXPECT_NEAR(pattern.floor(), 0.2 / 1.8, 1e-12);
  // The pattern is a device constant: the same seed gives the same dots, another seed others.
  const DotPattern same(options, k);
  EXPECT_EQ(same.Dots(-0.1, -0.1, 0.1, 0.1), pattern.Dots(-0.1, -0.1, 0.1, 0.1));
  options.seed = 1;
  EXPECT_NE(DotPattern(options, k).Dots(-0.1, -0.1, 0.1, 0.1), pattern.Dots(-0.1, -0.1, 0.1, 0.1));
}

TEST(RenderIrCameraImage, DotsOnAWhitePlaneHaveTheConfiguredPatternAndContrast) {
  const double height = 0.9;
  const int width = 200, rows = 150;
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = WhitePlaneScene(height, width, rows);
  IrCameraOptions& ir = scene.sensor.ir;
  ir.pattern.dot_count = 3000;  // 0.1 dots per pixel
  ir.pattern.contrast = 0.8;
  rays.SetScene(scene);
  const IrCameraImages images = RenderIrCameraImage(rays, 3);
  ASSERT_EQ(images.pattern.type(), CV_16UC1);
  ASSERT_EQ(images.signal.type(), CV_32FC1);
  const DotPattern pattern(ir.pattern, ir.intrinsics);
  const CameraIntrinsics& k = ir.intrinsics;

  // The signal over the pattern-free envelope is the pattern at the projector's angles.
  cv::Mat ratio(rows, width, CV_64FC1);
  cv::Mat dn_ratio(rows, width, CV_64FC1);
  const double dn_per_unit = ir.electrons_per_unit / ir.full_well_electrons * ((1 << ir.bits) - 1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < width; ++x) {
      const double envelope = Envelope(scene, height, x, y);
      ratio.at<double>(y, x) = images.signal.at<float>(y, x) / envelope;
      dn_ratio.at<double>(y, x) = images.pattern.at<std::uint16_t>(y, x) / (dn_per_unit * envelope);
      const double a = (x - k.cx) / k.fx - ir.projector_x / height;
      const double b = (y - k.cy) / k.fy;
      ASSERT_NEAR(ratio.at<double>(y, x), pattern.Intensity(a, b), 1e-4) << x << "," << y;
    }
  }
  // Contrast of the 16-bit image: the brightest pixel of a dot against the darkest between dots.
  double lo = 1e9, hi = 0.0;
  cv::minMaxLoc(dn_ratio, &lo, &hi);
  EXPECT_NEAR((hi - lo) / (hi + lo), ir.pattern.contrast, 0.01);
}

// The dots counted and located in the image: sparser and less jittered than the Kinect's so that
// no two dots' blobs touch (neighbours at least 0.7 x 5 px apart), each blob is one dot.
TEST(RenderIrCameraImage, DotsLieWhereTheProjectorBaselinePutsThem) {
  const double height = 0.9;
  const int width = 200, rows = 150;
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = WhitePlaneScene(height, width, rows);
  IrCameraOptions& ir = scene.sensor.ir;
  ir.pattern.dot_count = 1200;  // 0.04 dots per pixel: a cell of 5 px
  ir.pattern.jitter = 0.3;
  rays.SetScene(scene);
  const IrCameraImages images = RenderIrCameraImage(rays, 3);
  const DotPattern pattern(ir.pattern, ir.intrinsics);
  const CameraIntrinsics& k = ir.intrinsics;
  cv::Mat excess(rows, width, CV_64FC1);  // the pattern above the between-dot level
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < width; ++x)
      excess.at<double>(y, x) =
          images.signal.at<float>(y, x) / Envelope(scene, height, x, y) - pattern.floor();
  }
  // Density: bright blobs (above the level midway between a dot and the space between) per pixel.
  const cv::Rect inner(10, 10, width - 20, rows - 20);
  cv::Mat bright = excess(inner) > 0.5 * (1.0 - pattern.floor());
  cv::Mat labels;
  const int blobs = cv::connectedComponents(bright, labels, 8) - 1;
  const double expected_density = 1200.0 / (width * rows);
  EXPECT_NEAR(blobs / static_cast<double>(inner.area()), expected_density, 0.05 * expected_density);
  // Positions: a dot at projector angles (a, b) lies at u = cx + fx (a + projector_x / Z),
  // v = cy + fy b (48.3 px of disparity for the Kinect's 7.5 cm at 0.9 m). Its weighted centroid
  // over the 5x5 pixels around it, against that.
  const double du = k.fx * ir.projector_x / height;
  double sum_error = 0.0;
  int dots = 0;
  for (const Eigen::Vector2d& dot : pattern.Dots(
           (inner.x - k.cx) / k.fx - ir.projector_x / height, (inner.y - k.cy) / k.fy,
           (inner.br().x - k.cx) / k.fx - ir.projector_x / height, (inner.br().y - k.cy) / k.fy)) {
    const double u = k.cx + k.fx * dot.x() + du, v = k.cy + k.fy * dot.y();
    const int x0 = static_cast<int>(std::lround(u)), y0 = static_cast<int>(std::lround(v));
    double w = 0.0, wx = 0.0, wy = 0.0;
    for (int y = y0 - 2; y <= y0 + 2; ++y) {
      for (int x = x0 - 2; x <= x0 + 2; ++x) {
        const double e = excess.at<double>(y, x);
        w += e, wx += e * x, wy += e * y;
      }
    }
    ASSERT_GT(w, 0.0);
    // The pixel nearest the centre lies in the core: full intensity.
    EXPECT_NEAR(excess.at<double>(y0, x0), 1.0 - pattern.floor(), 1e-4);
    const double error = std::hypot(wx / w - u, wy / w - v);
    EXPECT_LT(error, 0.35) << u << "," << v;
    sum_error += error;
    ++dots;
  }
  EXPECT_GT(dots, 0.95 * blobs);
  EXPECT_LT(sum_error / dots, 0.2);  // the sampling of a flat-top disc at pixel centres
  // With the projector moved to the other side, the same dots shift by 2 x 48.3 px: the image
  // changes.
  ir.projector_x = -ir.projector_x;
  rays.SetScene(scene);
  EXPECT_GT(cv::norm(RenderIrCameraImage(rays, 3).signal, images.signal, cv::NORM_INF), 0.5);
}

TEST(RenderIrCameraImage, AmbientLowersTheContrastAsPredicted) {
  const double height = 0.9;
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = WhitePlaneScene(height, 120, 90);
  scene.sensor.ir.pattern.dot_count = 1000;
  scene.sensor.ir.ambient = 0.5;
  rays.SetScene(scene);
  const IrCameraImages images = RenderIrCameraImage(rays, 3);
  const double floor = DotPattern(scene.sensor.ir.pattern, scene.sensor.ir.intrinsics).floor();
  // Near the centre the envelope is about 1 / Z^2 = 1.23: the dots at e + A, between at
  // e floor + A.
  double lo = 1e9, hi = 0.0;
  cv::minMaxLoc(images.signal(cv::Rect(50, 35, 20, 20)), &lo, &hi);
  const double e = Envelope(scene, height, 60, 45);
  EXPECT_NEAR(hi, e + 0.5, 0.01 * e);
  EXPECT_NEAR(lo, e * floor + 0.5, 0.01 * e);
}

TEST(RenderIrCameraImage, RgbToIrBaselineIsTheDisparityOfAKnownPlane) {
  const double height = 1.0;
  const int width = 160, rows = 80;
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = WhitePlaneScene(height, width, rows);
  scene.table.texture.kind = TextureKind::kPainting;
  scene.table.texture.feature_size = 0.02;
  scene.table.texture.ir_albedo = 0.6;
  scene.sensor.ir.pattern.dot_count = 0;  // a flood: the texture alone
  rays.SetScene(scene);
  // The registered ir/ image (depth model, RGB camera's pose) against the IR camera's.
  const cv::Mat registered = RenderSensorDepth(rays, 1).ir;
  const cv::Mat own = RenderIrCameraImage(rays, 1).signal;
  // A point at X (RGB frame) is at u_rgb = cx + f X / Z and u_ir = cx + f (X - t_x) / Z.
  const double expected = -scene.sensor.ir.intrinsics.fx *
                          scene.sensor.ir.rgb_from_ir.translation.x() / height;  // 14.5 px
  // Normalised cross-correlation of the two images over integer shifts, refined by a parabola.
  auto score = [&](int shift) {
    double sum = 0.0;
    for (int y = 5; y < rows - 5; ++y) {
      cv::Mat a = registered.row(y).colRange(20, width - 40).clone();
      cv::Mat b = own.row(y).colRange(20 + shift, width - 40 + shift).clone();
      cv::Mat am, as, bm, bs;
      cv::meanStdDev(a, am, as);
      cv::meanStdDev(b, bm, bs);
      sum += (a - am.at<double>(0)).dot(b - bm.at<double>(0)) /
             (as.at<double>(0) * bs.at<double>(0) * a.cols);
    }
    return sum;
  };
  int best = 0;
  double best_score = -1e9;
  for (int shift = 0; shift <= 30; ++shift) {
    const double s = score(shift);
    if (s > best_score) best_score = s, best = shift;
  }
  const double left = score(best - 1), right = score(best + 1);
  const double refined = best + 0.5 * (left - right) / (left - 2.0 * best_score + right);
  EXPECT_NEAR(refined, expected, 0.15);
  EXPECT_GT(best_score / (rows - 10), 0.9);
}

TEST(RenderIrCameraImage, NoiseHasTheConfiguredShotAndReadVariance) {
  const double height = 1.0;
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = WhitePlaneScene(height, 120, 100);
  IrCameraOptions& ir = scene.sensor.ir;
  ir.pattern.dot_count = 0;
  ir.noise = true;
  ir.bits = 16;  // fine steps, so that the quantisation adds nothing measurable
  rays.SetScene(scene);
  const IrCameraImages images = RenderIrCameraImage(rays, 5);
  const double dn_per_e = ((1 << ir.bits) - 1) / ir.full_well_electrons;
  double sum = 0.0, sum2 = 0.0, expected_var = 0.0;
  int n = 0;
  for (int y = 0; y < 100; ++y) {
    for (int x = 0; x < 120; ++x) {
      const double e = images.signal.at<float>(y, x) * ir.electrons_per_unit;
      const double residual = images.pattern.at<std::uint16_t>(y, x) / dn_per_e - e;
      sum += residual;
      sum2 += residual * residual;
      expected_var += e + ir.read_noise_electrons * ir.read_noise_electrons;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 4.0 * std::sqrt(expected_var / n) / std::sqrt(n));
  EXPECT_NEAR(sum2 / n, expected_var / n, 0.05 * expected_var / n);
  // Noise off: the noise-free electrons, rounded.
  ir.noise = false;
  rays.SetScene(scene);
  const IrCameraImages clean = RenderIrCameraImage(rays, 5);
  EXPECT_NEAR(clean.pattern.at<std::uint16_t>(50, 60),
              clean.signal.at<float>(50, 60) * ir.electrons_per_unit * dn_per_e, 0.5);
}

TEST(RenderIrCameraImage, IsIndependentOfThreadCountAndFollowsTheSeed) {
  const std::vector<ObjectModel> models = {testing::Model(1, testing::SphereMesh(0.05), [] {
    datasets::Material glass;
    glass.kind = datasets::SurfaceKind::kDielectric;
    return glass;
  }())};
  RayScene rays(models);
  Scene scene = WhitePlaneScene(1.0, 96, 72);
  scene.sensor.ir.noise = true;
  scene.sensor.ir.ambient = 0.05;
  scene.objects = {
      PlacedObject{1, Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.25))}};
  rays.SetScene(scene);
  IrCameraImages one, two;
  tbb::task_arena(1).execute([&] { one = RenderIrCameraImage(rays, 11); });
  tbb::task_arena(2).execute([&] { two = RenderIrCameraImage(rays, 11); });
  EXPECT_EQ(cv::norm(one.pattern, two.pattern, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.signal, two.signal, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(one.pattern, RenderIrCameraImage(rays, 12).pattern, cv::NORM_INF), 0.0);
}

TEST(RenderIrCameraImage, RejectsInvalidOptions) {
  const std::vector<ObjectModel> models;
  RayScene rays(models);
  Scene scene = WhitePlaneScene(1.0, 32, 24);
  scene.sensor.ir.pattern.contrast = 1.5;
  rays.SetScene(scene);
  GB_EXPECT_ERROR(RenderIrCameraImage(rays, 1), "IrCameraOptions", "pattern.contrast", "1.5");
  scene.sensor.ir.pattern.contrast = 0.5;
  scene.sensor.ir.bits = 20;
  rays.SetScene(scene);
  GB_EXPECT_ERROR(RenderIrCameraImage(rays, 1), "IrCameraOptions", "bits", "20");
}

}  // namespace
}  // namespace glassbench::sim

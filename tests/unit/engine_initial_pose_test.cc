// Initial pose estimation of papers/000 section V-B: Procrustes (eq. 1-2), 2D-2D ICP, the
// weak-perspective pose (eq. 3-5), the Chamfer score, and the whole per-segment search.
#include "methods/lysenkov2012/initial_pose.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/model_file.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/datasets/random.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

constexpr double kDeg = M_PI / 180.0;

datasets::CameraIntrinsics Kinect() { return {525.0, 525.0, 319.5, 239.5, 640, 480}; }

// A closed, non-symmetric curve: r(theta) = 60 (1 + 0.25 cos theta + 0.15 sin 2 theta + 0.08 cos 3
// theta) px, sampled at n points starting at `phase` (a fraction of one step).
std::vector<Eigen::Vector2d> Blob(int n, double phase, const Eigen::Vector2d& centre) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + phase) / n;
    const double r =
        60 * (1 + 0.25 * std::cos(a) + 0.15 * std::sin(2 * a) + 0.08 * std::cos(3 * a));
    points.push_back(centre + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return points;
}

double AngleDifference(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

TEST(Similarity2d, MatrixCompositionAndInverseAgree) {
  Similarity2d a;
  a.scale = 1.3;
  a.angle = 0.4;
  a.translation = {10, -5};
  Similarity2d b;
  b.scale = 0.7;
  b.angle = -1.1;
  b.translation = {-3, 8};
  const Eigen::Vector2d p(4.5, -2.0);
  const Eigen::Vector3d ph(p.x(), p.y(), 1.0);
  EXPECT_LT(((a.Matrix() * ph).head<2>() - a * p).norm(), 1e-12);
  EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-12);
  EXPECT_LT(((a * b).Matrix() - a.Matrix() * b.Matrix()).norm(), 1e-12);
  EXPECT_LT((a.Inverse() * (a * p) - p).norm(), 1e-12);
  EXPECT_LT((a * a.Inverse()).Matrix().isIdentity(1e-12) ? 0.0 : 1.0, 0.5);
}

// Eq. 1-2: dst = s src + t for a scaled and shifted copy.
TEST(ProcrustesInit, RecoversScaleAndTranslationOfACopy) {
  const std::vector<Eigen::Vector2d> src = Blob(200, 0.0, {0, 0});
  std::vector<Eigen::Vector2d> dst;
  for (const Eigen::Vector2d& p : src) dst.push_back(1.7 * p + Eigen::Vector2d(30, -12));
  const Similarity2d s = ProcrustesInit(src, dst);
  EXPECT_NEAR(s.scale, 1.7, 1e-12);
  EXPECT_EQ(s.angle, 0.0);
  EXPECT_LT((s.translation - Eigen::Vector2d(30, -12)).norm(), 1e-9);
}

// A contour moved by a known similarity, sampled differently (other count, other phase), is
// recovered by ProcrustesInit + Icp2d.
TEST(Icp2d, RecoversAKnownSimilarityFromProcrustes) {
  struct Case {
    double scale, angle_deg;
    Eigen::Vector2d translation;
  };
  for (const Case& c :
       {Case{1.0, 0.0, {0, 0}}, Case{0.8, 30.0, {40, -25}}, Case{1.3, -30.0, {-15, 60}},
        Case{1.1, 12.0, {300, 200}}, Case{0.9, -20.0, {5.5, 3.25}}}) {
    SCOPED_TRACE(::testing::Message() << "scale " << c.scale << " angle " << c.angle_deg);
    Similarity2d truth;
    truth.scale = c.scale;
    truth.angle = c.angle_deg * kDeg;
    truth.translation = c.translation;
    const std::vector<Eigen::Vector2d> src = Blob(350, 0.0, {320, 240});
    std::vector<Eigen::Vector2d> dst;
    for (const Eigen::Vector2d& p : Blob(900, 0.37, {320, 240})) dst.push_back(truth * p);
    const Similarity2d init = ProcrustesInit(src, dst);
    const Icp2dResult result = Icp2d(src, dst, init);
    EXPECT_TRUE(result.converged);
    EXPECT_NEAR(result.dst_from_src.scale, c.scale, 0.01 * c.scale);
    EXPECT_LT(AngleDifference(result.dst_from_src.angle, truth.angle), 1.0 * kDeg);
    EXPECT_LT((result.dst_from_src.translation - truth.translation).norm(), 0.5);
    EXPECT_LT(result.rms_px, 0.2);
  }
}

// Pixel contours (integer chains from cv::findContours) of two renderings of the same ellipse-like
// shape at different scales: ICP aligns them to sub-pixel RMS.
TEST(Icp2d, AlignsPixelContours) {
  const auto contour_of = [](double scale, double angle, const Eigen::Vector2d& centre) {
    cv::Mat image = cv::Mat::zeros(480, 640, CV_8UC1);
    std::vector<cv::Point> polygon;
    for (const Eigen::Vector2d& p : Blob(720, 0.0, {0, 0})) {
      const Eigen::Vector2d q = centre + scale * Eigen::Rotation2Dd(angle).toRotationMatrix() * p;
      polygon.emplace_back(static_cast<int>(std::lround(q.x() * 16)),
                           static_cast<int>(std::lround(q.y() * 16)));
    }
    cv::fillPoly(image, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255), cv::LINE_8,
                 4);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(image, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    std::vector<Eigen::Vector2d> out;
    for (const cv::Point& p : contours.at(0)) out.emplace_back(p.x, p.y);
    return out;
  };
  const std::vector<Eigen::Vector2d> src = contour_of(1.0, 0.0, {320, 240});
  const std::vector<Eigen::Vector2d> dst = contour_of(1.25, 20 * kDeg, {300, 250});
  const Icp2dResult result = Icp2d(src, dst, ProcrustesInit(src, dst));
  EXPECT_NEAR(result.dst_from_src.scale, 1.25, 0.0125);
  EXPECT_LT(AngleDifference(result.dst_from_src.angle, 20 * kDeg), 1.0 * kDeg);
  // The centre (320, 240) of src maps to (300, 250).
  EXPECT_LT((result.dst_from_src * Eigen::Vector2d(320, 240) - Eigen::Vector2d(300, 250)).norm(),
            0.5);
  EXPECT_LT(result.rms_px, 0.5);
}

TEST(Icp2d, InvalidOptionsThrow) {
  Icp2dOptions options;
  options.trim_fraction = 0.0;
  const std::vector<Eigen::Vector2d> points = Blob(50, 0.0, {0, 0});
  GB_EXPECT_ERROR(Icp2d(points, points, {}, options), "Icp2d", "trim_fraction", "got 0");
  GB_EXPECT_ERROR(Icp2d({}, points, {}), "Icp2d", "empty");
  Similarity2d collapsed;
  collapsed.scale = 0.0;
  GB_EXPECT_ERROR(Icp2d(points, points, collapsed), "Icp2d", "initial.scale", "got 0");
}

SilhouetteTemplate TestTemplate(double tilt_deg, double yaw_deg) {
  SilhouetteTemplate t;
  t.cam_from_obj_rotation =
      TemplateRotation(tilt_deg * kDeg, yaw_deg * kDeg, Eigen::Vector3d::UnitZ());
  t.distance = 0.8;
  t.center_in_obj = {0.001, -0.002, 0.05};
  return t;
}

// Eq. 5 inverts eq. 3: the similarity induced by (R_z, t) gives back (R_z, t).
TEST(PoseFromSimilarity, InvertsSimilarityFromPose) {
  const datasets::CameraIntrinsics camera = Kinect();
  const datasets::RandomStream rng(7, "eq5");
  for (int i = 0; i < 50; ++i) {
    const SilhouetteTemplate templ =
        TestTemplate(rng.Uniform(6 * i, 0, 90), rng.Uniform(6 * i + 1, 0, 360));
    const double rz = rng.Uniform(6 * i + 2, -M_PI, M_PI);
    const Eigen::Vector3d t(rng.Uniform(6 * i + 3, -0.3, 0.3), rng.Uniform(6 * i + 4, -0.2, 0.2),
                            rng.Uniform(6 * i + 5, -0.4, 0.8));
    const datasets::Rigid3d motion(datasets::AxisAngle(Eigen::Vector3d::UnitZ(), rz), t);
    const datasets::Rigid3d cam_from_obj = motion * templ.CamFromObj();
    const Similarity2d s = SimilarityFromPose(cam_from_obj, templ, camera);
    const datasets::Rigid3d back = PoseFromSimilarity(s, templ, camera);
    EXPECT_LT(testing::RotationDistance(back, cam_from_obj), 1e-9) << i;
    EXPECT_LT(testing::TranslationDistance(back, cam_from_obj), 1e-9) << i;
    // The other way round, too.
    const Similarity2d again = SimilarityFromPose(back, templ, camera);
    EXPECT_NEAR(again.scale, s.scale, 1e-9);
    EXPECT_LT(AngleDifference(again.angle, s.angle), 1e-9);
    EXPECT_LT((again.translation - s.translation).norm(), 1e-6);
  }
}

// Analytic values of eq. 5: the identity similarity leaves the template pose; a pure scale 2 halves
// the depth of the centre; a translation by (f dx/z̄, 0) px moves the object by dx.
TEST(PoseFromSimilarity, KnownAnswers) {
  const datasets::CameraIntrinsics camera = Kinect();
  const SilhouetteTemplate templ = TestTemplate(30, 0);
  const datasets::Rigid3d identity = PoseFromSimilarity({}, templ, camera);
  EXPECT_LT(testing::RotationDistance(identity, templ.CamFromObj()), 1e-12);
  EXPECT_LT(testing::TranslationDistance(identity, templ.CamFromObj()), 1e-12);

  Similarity2d twice;  // about the principal point
  twice.scale = 2.0;
  twice.translation = Eigen::Vector2d(319.5, 239.5) - 2.0 * Eigen::Vector2d(319.5, 239.5);
  const datasets::Rigid3d near = PoseFromSimilarity(twice, templ, camera);
  EXPECT_LT((near * templ.center_in_obj - Eigen::Vector3d(0, 0, 0.4)).norm(), 1e-12);

  Similarity2d shift;
  shift.translation = {525.0 * 0.1 / 0.8, 0.0};
  const datasets::Rigid3d moved = PoseFromSimilarity(shift, templ, camera);
  EXPECT_LT((moved * templ.center_in_obj - Eigen::Vector3d(0.1, 0, 0.8)).norm(), 1e-12);

  Similarity2d turn;  // 90 deg about the principal point: R_z by 90 deg
  turn.angle = M_PI / 2;
  const Eigen::Vector2d pp(319.5, 239.5);
  turn.translation = pp - Eigen::Rotation2Dd(turn.angle).toRotationMatrix() * pp;
  const datasets::Rigid3d turned = PoseFromSimilarity(turn, templ, camera);
  const Eigen::Matrix3d expected =
      datasets::AxisAngle(Eigen::Vector3d::UnitZ(), M_PI / 2) * templ.cam_from_obj_rotation;
  EXPECT_LT((turned.rotation - expected).cwiseAbs().maxCoeff(), 1e-12);
}

// The viewing-ray correction keeps the centre, leaves an object on the optical axis alone, and
// turns an off-axis one by the angle between the axis and its ray, about the axis perpendicular to
// both.
TEST(InitialPoseAlignToViewingRay, RotatesByTheRayAngleAboutTheCentre) {
  const SilhouetteTemplate templ = TestTemplate(30, 0);
  const datasets::Rigid3d on_axis = templ.CamFromObj();
  const datasets::Rigid3d same = AlignToViewingRay(on_axis, templ.center_in_obj);
  EXPECT_LT(testing::RotationDistance(same, on_axis), 1e-12);
  EXPECT_LT(testing::TranslationDistance(same, on_axis), 1e-12);

  const datasets::Rigid3d off_axis(on_axis.rotation,
                                   on_axis.translation + Eigen::Vector3d(0, 0.1, 0.05));
  const datasets::Rigid3d aligned = AlignToViewingRay(off_axis, templ.center_in_obj);
  const Eigen::Vector3d centre = off_axis * templ.center_in_obj;
  EXPECT_LT((aligned * templ.center_in_obj - centre).norm(), 1e-12);
  const Eigen::Matrix3d turn = aligned.rotation * off_axis.rotation.transpose();
  EXPECT_LT((turn * Eigen::Vector3d::UnitZ() - centre.normalized()).norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(turn).angle(), std::atan2(0.1, 0.85), 1e-12);
  EXPECT_NEAR(std::abs(Eigen::AngleAxisd(turn).axis().dot(Eigen::Vector3d::UnitX())), 1.0, 1e-12);
}

cv::Mat DistanceToContour(const std::vector<cv::Point>& contour, cv::Size size) {
  cv::Mat image(size, CV_8UC1, cv::Scalar(255));
  cv::polylines(image, std::vector<std::vector<cv::Point>>{contour}, true, cv::Scalar(0), 1,
                cv::LINE_8);
  cv::Mat distance;
  cv::distanceTransform(image, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return distance;
}

TEST(ChamferDistance, ZeroOnTheContourAndTheOffsetBesideIt) {
  // An axis-aligned rectangle: points d px outside its long sides are d px from it.
  const std::vector<cv::Point> rectangle = {{100, 100}, {500, 100}, {500, 300}, {100, 300}};
  const cv::Mat distance = DistanceToContour(rectangle, {640, 480});
  std::vector<Eigen::Vector2d> on;
  for (int x = 150; x <= 450; ++x) {
    on.emplace_back(x, 100);
    on.emplace_back(x, 300);
  }
  for (int y = 150; y <= 250; ++y) {
    on.emplace_back(100, y);
    on.emplace_back(500, y);
  }
  EXPECT_NEAR(ChamferDistance(on, distance), 0.0, 1e-6);
  for (double d : {0.5, 1.0, 2.5, 7.25}) {
    std::vector<Eigen::Vector2d> shifted;
    for (int x = 150; x <= 450; ++x) {
      shifted.emplace_back(x, 100 - d);
      shifted.emplace_back(x + 0.3, 300 + d);
    }
    for (int y = 150; y <= 250; ++y) shifted.emplace_back(500 + d, y);
    EXPECT_NEAR(ChamferDistance(shifted, distance), d, 0.1) << d;
  }
  EXPECT_EQ(ChamferDistance({}, distance), std::numeric_limits<double>::infinity());
  GB_EXPECT_ERROR(ChamferDistance(on, cv::Mat(10, 10, CV_8UC1)), "ChamferDistance", "CV_32FC1");
}

TEST(ChamferDistance, PointsOutsideTheImageArePenalisedByTheirDistanceToIt) {
  const std::vector<cv::Point> rectangle = {{0, 0}, {639, 0}, {639, 479}, {0, 479}};
  const cv::Mat distance = DistanceToContour(rectangle, {640, 480});
  // 5 px left of the image border, next to the contour along x = 0: 5 px.
  EXPECT_NEAR(ChamferDistance({{-5.0, 200.0}}, distance), 5.0, 1e-6);
  EXPECT_NEAR(ChamferDistance({{650.0, 490.0}}, distance), std::hypot(11.0, 11.0), 1e-6);
}

// --- The whole V-B search on rendered silhouettes ---

struct RenderedSegment {
  std::vector<cv::Point> contour;
  cv::Mat distance;
};

RenderedSegment Render(const EdgeModel& model, const datasets::Rigid3d& cam_from_obj,
                       const datasets::CameraIntrinsics& camera) {
  const Silhouette s = RenderSilhouette(model, cam_from_obj, camera);
  RenderedSegment segment;
  segment.contour = s.contour;
  segment.distance = DistanceToContour(s.contour, {camera.width, camera.height});
  return segment;
}

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Rotation angle of a^-1 b.
double RotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const double c = std::clamp(((a.transpose() * b).trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

struct PoseCase {
  double tilt_deg, yaw_deg, rz_deg;
  Eigen::Vector3d centre_in_cam;  // where the bounding-box centre goes
};

datasets::Rigid3d TruePose(const TrainedObject& trained, const PoseCase& c) {
  SilhouetteTemplate t = trained.templates.front();
  t.cam_from_obj_rotation =
      TemplateRotation(c.tilt_deg * kDeg, c.yaw_deg * kDeg, trained.model.up_axis_in_obj);
  const Eigen::Matrix3d r =
      datasets::AxisAngle(Eigen::Vector3d::UnitZ(), c.rz_deg * kDeg) * t.cam_from_obj_rotation;
  return {r, c.centre_in_cam - r * t.center_in_obj};
}

// Renders the segment of `trained` at the pose of `c`, estimates the initial poses and checks the
// best one of a model symmetric about its up axis: small Chamfer, the up axis within 6 deg and the
// centre within 3 cm (what the pose determines for such a model). Returns the hypotheses.
std::vector<PoseHypothesis> ExpectSymmetricPoseFound(const TrainedObject& trained,
                                                     const PoseCase& c) {
  const datasets::Rigid3d truth = TruePose(trained, c);
  const RenderedSegment segment = Render(trained.model, truth, trained.camera);
  const std::vector<PoseHypothesis> hypotheses =
      EstimateInitialPoses(trained, segment.contour, segment.distance);
  EXPECT_FALSE(hypotheses.empty());
  if (hypotheses.empty()) return hypotheses;
  const PoseHypothesis& best = hypotheses.front();
  EXPECT_LT(best.chamfer_px, 1.5);
  const Eigen::Vector3d up = trained.model.up_axis_in_obj;
  EXPECT_LT(AngleBetween(best.cam_from_obj.rotation * up, truth.rotation * up), 6 * kDeg);
  const Eigen::Vector3d centre = trained.templates.front().center_in_obj;
  EXPECT_LT((best.cam_from_obj * centre - truth * centre).norm(), 0.03);
  return hypotheses;
}

// A symmetric glass rendered at true poses (a template's tilt or one between two, a rotation about
// the optical axis, 0.7-1.0 m away, off the optical axis): the best hypothesis lies within a few cm
// and degrees (weak perspective and the 10 deg tilt steps bound the error) and matches well.
TEST(EstimateInitialPoses, FindsTheGlassPoseUnderWeakPerspective) {
  const TrainedObject trained = TrainObject(datasets::MakeLibraryObject("glass"), Kinect());
  ASSERT_EQ(trained.templates.size(), 10u);
  for (const PoseCase& c :
       {PoseCase{30, 0, 0, {0, 0, 0.8}}, PoseCase{40, 0, 8, {0.05, -0.03, 0.9}},
        PoseCase{60, 0, -15, {-0.08, 0.05, 0.7}}, PoseCase{35, 0, 5, {0.02, 0.06, 1.0}},
        PoseCase{10, 0, 20, {0.0, 0.1, 0.85}}}) {
    SCOPED_TRACE(::testing::Message() << "tilt " << c.tilt_deg << " rz " << c.rz_deg);
    const std::vector<PoseHypothesis> hypotheses = ExpectSymmetricPoseFound(trained, c);
    EXPECT_LE(hypotheses.size(), 3u);
    for (std::size_t i = 1; i < hypotheses.size(); ++i)
      EXPECT_LE(hypotheses[i - 1].chamfer_px, hypotheses[i].chamfer_px);
  }
}

// The captured WG glass (a point cloud drawn as splats) at a pose like that of the real frame.
TEST(EstimateInitialPoses, FindsTheCapturedGlassPose) {
  datasets::ModelFileOptions file;
  file.name = "wg_glass";
  const TrainedObject trained = TrainObject(
      datasets::LoadModelFile(
          testing::RealDataDir() / "wg_transparent_objects_kinect_sample" / "trainObject_1.ply",
          file),
      Kinect());
  ASSERT_EQ(trained.templates.size(), 10u);
  for (const PoseCase& c :
       {PoseCase{40, 0, 3, {0.007, -0.03, 0.87}}, PoseCase{25, 0, -6, {-0.05, 0.04, 0.8}}}) {
    SCOPED_TRACE(::testing::Message() << "tilt " << c.tilt_deg << " rz " << c.rz_deg);
    ExpectSymmetricPoseFound(trained, c);
  }
}

// A segmentation error (the silhouette grown by 1 px, a 7 px bump glued to one side) costs little:
// trimmed ICP and the rejection thresholds keep the right template.
TEST(EstimateInitialPoses, ToleratesSegmentationErrors) {
  const TrainedObject trained = TrainObject(datasets::MakeLibraryObject("glass"), Kinect());
  const PoseCase c{40, 0, 8, {0.05, -0.03, 0.9}};
  const datasets::Rigid3d truth = TruePose(trained, c);
  const Silhouette s = RenderSilhouette(trained.model, truth, trained.camera);
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  s.mask.copyTo(mask(s.roi));
  cv::dilate(mask, mask, cv::Mat());
  const auto rightmost =
      std::max_element(s.contour.begin(), s.contour.end(),
                       [](const cv::Point& a, const cv::Point& b) { return a.x < b.x; });
  cv::circle(mask, *rightmost, 7, cv::Scalar(255), cv::FILLED);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(contours.size(), 1u);
  const cv::Mat distance = DistanceToContour(contours[0], {640, 480});
  const std::vector<PoseHypothesis> hypotheses =
      EstimateInitialPoses(trained, contours[0], distance);
  ASSERT_FALSE(hypotheses.empty());
  const PoseHypothesis& best = hypotheses.front();
  EXPECT_LT(best.chamfer_px, 3.0);
  const Eigen::Vector3d up = trained.model.up_axis_in_obj;
  EXPECT_LT(AngleBetween(best.cam_from_obj.rotation * up, truth.rotation * up), 8 * kDeg);
  // The grown silhouette (1 px on a ~35 px half-height, and the bump) reads as a nearer object: the
  // depth comes out 4.5 % short (eq. 5: depth = z̄ / scale), the position across the view is 3 mm
  // off.
  const Eigen::Vector3d centre = trained.templates.front().center_in_obj;
  const Eigen::Vector3d error = best.cam_from_obj * centre - truth * centre;
  EXPECT_LT(error.head<2>().norm(), 0.01);
  EXPECT_LT(std::abs(error.z()), 0.06 * truth.translation.z());
}

// A non-symmetric model (100 templates): the best hypothesis has the full rotation within a few
// degrees when the true pose is a template's rotation turned about the optical axis.
TEST(EstimateInitialPoses, FindsTheHeartPoseAmongAHundredTemplates) {
  const TrainedObject trained = TrainObject(datasets::MakeLibraryObject("heart"), Kinect());
  ASSERT_EQ(trained.templates.size(), 100u);
  for (const PoseCase& c :
       {PoseCase{40, 72, 0, {0, 0, 0.8}}, PoseCase{50, 144, 10, {0.04, -0.02, 0.9}},
        PoseCase{70, 252, -12, {-0.05, 0.04, 0.75}}}) {
    SCOPED_TRACE(::testing::Message() << "tilt " << c.tilt_deg << " yaw " << c.yaw_deg);
    const datasets::Rigid3d truth = TruePose(trained, c);
    const RenderedSegment segment = Render(trained.model, truth, trained.camera);
    const std::vector<PoseHypothesis> hypotheses =
        EstimateInitialPoses(trained, segment.contour, segment.distance);
    ASSERT_FALSE(hypotheses.empty());
    const PoseHypothesis& best = hypotheses.front();
    EXPECT_LT(best.chamfer_px, 1.5);
    EXPECT_LT(RotationError(best.cam_from_obj.rotation, truth.rotation), 6 * kDeg);
    const Eigen::Vector3d centre = trained.templates.front().center_in_obj;
    EXPECT_LT((best.cam_from_obj * centre - truth * centre).norm(), 0.03);
  }
}

// A segment that no template explains (a disc far bigger than the glass would look, distorted into
// a long bar) gives no hypothesis; an empty contour gives none either.
TEST(EstimateInitialPoses, RejectsSegmentsThatMatchBadly) {
  const TrainedObject trained = TrainObject(datasets::MakeLibraryObject("wine_glass"), Kinect());
  const std::vector<cv::Point> bar = {{100, 200}, {540, 200}, {540, 215}, {100, 215}};
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{bar}, cv::Scalar(255));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const cv::Mat distance = DistanceToContour(contours.at(0), {640, 480});
  EXPECT_TRUE(EstimateInitialPoses(trained, contours.at(0), distance).empty());
  EXPECT_TRUE(EstimateInitialPoses(trained, {}, distance).empty());
  EXPECT_TRUE(EstimateInitialPoses(trained, {{320, 240}, {320, 240}}, distance).empty());
}

TEST(EstimateInitialPoses, ChecksOptionsAndInputs) {
  const TrainedObject trained = TrainObject(datasets::MakeLibraryObject("glass"), Kinect());
  InitialPoseOptions options;
  options.max_ratio_to_best = 0.5;
  const cv::Mat distance(480, 640, CV_32FC1, cv::Scalar(1.0f));
  GB_EXPECT_ERROR(EstimateInitialPoses(trained, {{1, 1}}, distance, options),
                  "EstimateInitialPoses", "max_ratio_to_best", "got 0.5");
  options = {};
  options.icp.max_iterations = 0;
  GB_EXPECT_ERROR(EstimateInitialPoses(trained, {{1, 1}}, distance, options), "icp.max_iterations");
  GB_EXPECT_ERROR(EstimateInitialPoses(trained, {{1, 1}}, cv::Mat(240, 320, CV_32FC1)),
                  "test_contour_distance", "640x480");
}

}  // namespace
}  // namespace glassbench::engine

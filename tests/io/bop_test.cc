// BOP format: the real LM-O sample read exactly, every file round-tripped, and malformed input
// rejected with a message that names the file and the field.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/bop_gt_format.h"
#include "glassbench/datasets/bop_results.h"
#include "glassbench/datasets/dataset_writer.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"
#include "test_support.h"

namespace glassbench::datasets {
namespace {

namespace fs = std::filesystem;
using testing::RealDataDir;
using testing::ScratchDir;
using testing::WriteText;

fs::path LmoRoot() { return RealDataDir() / "lmo_bop_scene2_im3"; }

nlohmann::json ParseJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// ---- The real LM-O frame
// ---------------------------------------------------------------------------------

TEST(BopDatasetLmo, ReadsImage3Exactly) {
  const AnnotatedDataset annotated = AnnotatedDataset::Open(LmoRoot());
  const BopDataset& ds = annotated.dataset();
  ASSERT_EQ(ds.scenes().size(), 1u);
  const BopScene& scene = ds.scene(2);
  EXPECT_EQ(scene.image_ids.size(), 200u);

  const GroundTruth gt = datasets::LoadGroundTruth(annotated, 2, 3);
  ASSERT_EQ(gt.instances.size(), 8u);
  // Independent parse of the same file with nlohmann, mm -> m by division.
  const nlohmann::json raw = ParseJson(LmoRoot() / "test/000002/scene_gt.json")["3"];
  const nlohmann::json raw_info = ParseJson(LmoRoot() / "test/000002/scene_gt_info.json")["3"];
  const std::vector<int> expected_ids = {1, 5, 6, 8, 9, 10, 11, 12};
  for (std::size_t i = 0; i < 8; ++i) {
    const GtInstance& inst = gt.instances[i];
    EXPECT_EQ(inst.obj_id, expected_ids[i]);
    EXPECT_EQ(inst.obj_id, raw[i]["obj_id"].get<int>());
    for (int k = 0; k < 9; ++k)
      EXPECT_EQ(inst.cam_from_obj.rotation(k / 3, k % 3), raw[i]["cam_R_m2c"][k].get<double>());
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(inst.cam_from_obj.translation[k], raw[i]["cam_t_m2c"][k].get<double>() / 1000.0);
    EXPECT_EQ(inst.visib_fract, raw_info[i]["visib_fract"].get<double>());
    EXPECT_EQ(inst.px_count_all, raw_info[i]["px_count_all"].get<int>());
    EXPECT_EQ(inst.bbox_visib.w, raw_info[i]["bbox_visib"][2].get<int>());
  }
  // The first instance, spelled out: the values printed in the file.
  EXPECT_EQ(gt.instances[0].cam_from_obj.rotation(0, 0), 0.87547542);
  EXPECT_EQ(gt.instances[0].cam_from_obj.translation.z(), 1112.83112737 / 1000.0);

  const Observation obs = ds.LoadObservation(2, 3);
  EXPECT_EQ(obs.intrinsics.fx, 572.4114);
  EXPECT_EQ(obs.intrinsics.fy, 573.57043);
  EXPECT_EQ(obs.intrinsics.cx, 325.2611);
  EXPECT_EQ(obs.intrinsics.cy, 242.04899);
  EXPECT_EQ(obs.intrinsics.width, 640);
  EXPECT_EQ(obs.intrinsics.height, 480);
  ASSERT_EQ(obs.rgb.type(), CV_8UC3);
  ASSERT_EQ(obs.depth.type(), CV_32FC1);
  const cv::Mat raw_depth =
      cv::imread((LmoRoot() / "test/000002/depth/000003.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw_depth.type(), CV_16UC1);
  int valid = 0;
  for (int y = 0; y < raw_depth.rows; ++y) {
    for (int x = 0; x < raw_depth.cols; ++x) {
      const float expected =
          static_cast<float>(raw_depth.at<std::uint16_t>(y, x) * 1.0 / 1000.0);  // depth_scale 1
      ASSERT_EQ(obs.depth.at<float>(y, x), expected) << "pixel " << x << "," << y;
      valid += raw_depth.at<std::uint16_t>(y, x) > 0;
    }
  }
  EXPECT_NEAR(valid / (640.0 * 480.0), 0.95, 0.03);  // the README: about 95 % valid

  // models_info with the eggbox and glue symmetries; the models themselves load (PLY, mm -> m).
  ASSERT_EQ(ds.models_info().size(), 8u);
  EXPECT_NEAR(ds.models_info().at(1).diameter, 0.102099, 1e-12);
  ASSERT_EQ(ds.models_info().at(10).symmetry.discrete.size(), 1u);
  EXPECT_NEAR(ds.models_info().at(10).symmetry.discrete[0].translation.x(), 0.232611e-3, 1e-15);
  const ObjectModel ape = ds.LoadModel(1);
  EXPECT_EQ(ape.mesh.vertices.size(), 5841u);
  EXPECT_EQ(ape.eval_points_in_obj.size(), 2825u);  // models_eval
  EXPECT_NEAR(ape.mesh.vertices[0].x(), -23.0565e-3, 1e-9);
  ASSERT_TRUE(ds.test_targets().has_value());
  EXPECT_EQ(ds.test_targets()->front().obj_id, 1);
}

// Shipped datasets name their camera files by sensor (camera_primesense.json) and their splits
// after them (test_primesense): the split's own type, else the only camera_TYPE.json, is read.
TEST(BopDatasetLmo, ReadsCameraTypeFilesAsShippedDatasetsNameThem) {
  ScratchDir dir("bop-camera-type");
  fs::copy(LmoRoot(), dir.path() / "lmo", fs::copy_options::recursive);
  const fs::path root = dir.path() / "lmo";
  const BopCamera original = ReadBopCamera(root / "camera.json");
  fs::rename(root / "camera.json", root / "camera_primesense.json");
  EXPECT_EQ(BopDataset::Open(root, "test").camera().intrinsics, original.intrinsics);
  // A second type: the split must say which.
  BopCamera other = original;
  other.intrinsics.fx += 10.0;
  WriteBopCamera(root / "camera_kinect.json", other);
  GB_EXPECT_ERROR(BopDataset::Open(root, "test"), "camera.json",
                  "camera_kinect.json, camera_primesense.json", "test_kinect");
  fs::rename(root / "test", root / "test_kinect");
  EXPECT_EQ(BopDataset::Open(root, "test_kinect").camera().intrinsics, other.intrinsics);
  fs::remove(root / "camera_kinect.json");
  fs::remove(root / "camera_primesense.json");
  GB_EXPECT_ERROR(BopDataset::Open(root, "test_kinect"), "camera.json", "no camera_TYPE.json");
}

TEST(BopDatasetLmo, WriteBackRoundTripsExactly) {
  const AnnotatedDataset annotated = AnnotatedDataset::Open(LmoRoot());
  const BopDataset& ds = annotated.dataset();
  const Observation obs = ds.LoadObservation(2, 3);
  const GroundTruth gt = datasets::LoadGroundTruth(annotated, 2, 3);
  const std::vector<ObjectModel> models = ds.LoadModels();

  ScratchDir dir("bop-roundtrip");
  {
    DatasetWriter writer(dir.path(), ds.camera());
    writer.AddFrame(obs, gt);
    WriteModels(dir.path(), models);
  }
  const AnnotatedDataset annotated_back = AnnotatedDataset::Open(dir.path());
  const BopDataset& back = annotated_back.dataset();
  const Observation obs2 = back.LoadObservation(2, 3);
  const GroundTruth gt2 = datasets::LoadGroundTruth(annotated_back, 2, 3);
  EXPECT_EQ(obs2.intrinsics, obs.intrinsics);
  EXPECT_EQ(cv::norm(obs2.rgb, obs.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(obs2.depth, obs.depth, cv::NORM_INF), 0.0);
  ASSERT_EQ(gt2.instances.size(), gt.instances.size());
  for (std::size_t i = 0; i < gt.instances.size(); ++i) {
    EXPECT_EQ(gt2.instances[i].obj_id, gt.instances[i].obj_id);
    EXPECT_EQ(gt2.instances[i].cam_from_obj.rotation, gt.instances[i].cam_from_obj.rotation);
    EXPECT_EQ(gt2.instances[i].cam_from_obj.translation, gt.instances[i].cam_from_obj.translation);
    EXPECT_EQ(gt2.instances[i].bbox_obj, gt.instances[i].bbox_obj);
    EXPECT_EQ(gt2.instances[i].visib_fract, gt.instances[i].visib_fract);
  }
  // models_info.json round-trips value for value.
  for (const auto& [obj_id, info] : ds.models_info()) {
    const ModelInfo& info2 = back.models_info().at(obj_id);
    EXPECT_EQ(info2.diameter, info.diameter) << obj_id;
    ASSERT_EQ(info2.symmetry.discrete.size(), info.symmetry.discrete.size());
    for (std::size_t k = 0; k < info.symmetry.discrete.size(); ++k) {
      EXPECT_EQ(info2.symmetry.discrete[k].rotation, info.symmetry.discrete[k].rotation);
      EXPECT_EQ(info2.symmetry.discrete[k].translation, info.symmetry.discrete[k].translation);
    }
  }
  // No temporary files are left behind by the atomic writer.
  for (const auto& e : fs::recursive_directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// ---- Generated fixtures
// ----------------------------------------------------------------------------------

CameraIntrinsics SmallCamera() { return {500.0, 501.5, 31.5, 23.25, 64, 48}; }

Rigid3d SomePose(double angle, const Eigen::Vector3d& t) {
  return Rigid3d(AxisAngle(Eigen::Vector3d(1.0, 2.0, -0.5), angle), t);
}

TEST(BopFormat, SceneFilesRoundTrip) {
  ScratchDir dir("bop-files");
  SceneCamera cams;
  cams[0] = {SmallCamera(), 0.1, std::nullopt};
  cams[7] = {SmallCamera(), 0.25, SomePose(0.3, {0.1234567891, -0.5, 1.75})};
  WriteSceneCamera(dir / "scene_camera.json", cams);
  const SceneCamera cams2 = ReadSceneCamera(dir / "scene_camera.json", 64, 48);
  ASSERT_EQ(cams2.size(), 2u);
  EXPECT_EQ(cams2.at(0).intrinsics, SmallCamera());
  EXPECT_EQ(cams2.at(7).depth_scale, 0.25);
  ASSERT_TRUE(cams2.at(7).cam_from_world.has_value());
  EXPECT_EQ(cams2.at(7).cam_from_world->rotation, cams[7].cam_from_world->rotation);
  EXPECT_EQ(cams2.at(7).cam_from_world->translation, cams[7].cam_from_world->translation);
  EXPECT_FALSE(cams2.at(0).cam_from_world.has_value());

  SceneGt gts;
  gts[0] = {{3, SomePose(1.0, {0.01, 0.02, 0.9})},
            {12, SomePose(-2.0, {-0.3, 0.000123456789, 1.1})}};
  gts[10] = {};
  WriteSceneGt(dir / "scene_gt.json", gts);
  const SceneGt gts2 = ReadSceneGt(dir / "scene_gt.json");
  ASSERT_EQ(gts2.size(), 2u);
  ASSERT_EQ(gts2.at(0).size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(gts2.at(0)[i].obj_id, gts[0][i].obj_id);
    EXPECT_EQ(gts2.at(0)[i].cam_from_obj.rotation, gts[0][i].cam_from_obj.rotation);
    EXPECT_EQ(gts2.at(0)[i].cam_from_obj.translation, gts[0][i].cam_from_obj.translation);
  }
  EXPECT_TRUE(gts2.at(10).empty());

  SceneGtInfo infos;
  infos[0] = {{{1, 2, 3, 4}, {2, 3, 1, 1}, 120, 100, 60, 0.5},
              {{-1, -1, -1, -1}, {-1, -1, -1, -1}, 0, 0, 0, 0.0}};
  WriteSceneGtInfo(dir / "scene_gt_info.json", infos);
  const SceneGtInfo infos2 = ReadSceneGtInfo(dir / "scene_gt_info.json");
  EXPECT_EQ(infos2.at(0)[0].bbox_obj, (PixelBox{1, 2, 3, 4}));
  EXPECT_EQ(infos2.at(0)[0].px_count_valid, 100);
  EXPECT_EQ(infos2.at(0)[1].bbox_visib, PixelBox{});

  // Keys are written in numeric order (BOP files list "2" before "10").
  const std::string text = ReadFileToString(dir / "scene_gt.json");
  EXPECT_LT(text.find("\"0\""), text.find("\"10\""));
}

TEST(BopFormat, ModelsInfoTargetsMetaRoundTrip) {
  ScratchDir dir("bop-models-info");
  ModelsInfo infos;
  ModelInfo a;
  a.diameter = 0.1234567;
  a.min = {-0.05, -0.04, 0.0};
  a.size = {0.1, 0.08, 0.12};
  a.symmetry.continuous.push_back({Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0.0, 0.0, 0.001)});
  a.symmetry.discrete.push_back(
      Rigid3d(AxisAngle(Eigen::Vector3d::UnitZ(), M_PI), {0.0, 0.0, 0.0123}));
  infos[4] = a;
  WriteModelsInfo(dir / "models_info.json", infos);
  const ModelsInfo back = ReadModelsInfo(dir / "models_info.json");
  const ModelInfo& b = back.at(4);
  EXPECT_EQ(b.diameter, a.diameter);
  EXPECT_EQ(b.min, a.min);
  EXPECT_EQ(b.size, a.size);
  ASSERT_EQ(b.symmetry.continuous.size(), 1u);
  EXPECT_EQ(b.symmetry.continuous[0].offset, a.symmetry.continuous[0].offset);
  ASSERT_EQ(b.symmetry.discrete.size(), 1u);
  EXPECT_EQ(b.symmetry.discrete[0].translation, a.symmetry.discrete[0].translation);
  EXPECT_EQ(b.symmetry.discrete[0].rotation, a.symmetry.discrete[0].rotation);

  const std::vector<TestTarget> targets = {{1, 2, 3, 1}, {1, 5, 7, 2}};
  WriteTestTargets(dir / "targets.json", targets);
  const std::vector<TestTarget> targets2 = ReadTestTargets(dir / "targets.json");
  ASSERT_EQ(targets2.size(), 2u);
  EXPECT_EQ(targets2[1].inst_count, 2);
  EXPECT_EQ(targets2[1].obj_id, 7);

  SceneMeta meta;
  meta.sensor = "kinect_v1";
  meta.material_classes = {{1, MaterialClass::kTransparent},
                           {2, MaterialClass::kPartlyTransparent}};
  meta.scene_description_json = R"({"table": {"size": [1.2, 0.8]}, "seed": 7})";
  meta.factors = {{"background", "cluttered"}, {"grid_row", "2"}};
  meta.render_json = R"({"samples_per_pixel": 4, "program": "abc"})";
  WriteSceneMeta(dir / "scene_meta.json", meta);
  const SceneMeta meta2 = ReadSceneMeta(dir / "scene_meta.json");
  EXPECT_EQ(nlohmann::json::parse(meta2.render_json), nlohmann::json::parse(meta.render_json));
  EXPECT_EQ(meta2.sensor, "kinect_v1");
  EXPECT_EQ(meta2.material_classes, meta.material_classes);
  EXPECT_EQ(meta2.factors, meta.factors);
  EXPECT_EQ(nlohmann::json::parse(meta2.scene_description_json),
            nlohmann::json::parse(meta.scene_description_json));
}

TEST(BopFormat, DepthPngRoundTripsAtTheQuantisationStep) {
  ScratchDir dir("bop-depth");
  cv::Mat depth(48, 64, CV_32FC1);
  cv::RNG rng(7);
  rng.fill(depth, cv::RNG::UNIFORM, 0.3, 4.0);
  depth.at<float>(0, 0) = 0.0f;
  depth.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();
  WriteDepthPng(dir / "d.png", depth, 0.1);
  const cv::Mat back = ReadDepthPng(dir / "d.png", 0.1);
  EXPECT_EQ(back.at<float>(0, 0), 0.0f);
  EXPECT_EQ(back.at<float>(1, 1), 0.0f);  // NaN = no measurement
  double worst = 0.0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      if (depth.at<float>(y, x) > 0)
        worst = std::max(worst, std::abs(double(back.at<float>(y, x)) - depth.at<float>(y, x)));
  EXPECT_LE(worst, 0.05e-3 + 1e-7);  // half of 0.1 mm
  // Beyond 65535 * depth_scale mm is an error, not a silent wrap.
  depth.at<float>(2, 2) = 7.0f;
  GB_EXPECT_ERROR(WriteDepthPng(dir / "e.png", depth, 0.1), "e.png", "16-bit range");
}

TEST(BopResults, RoundTripsAndSkipsTheHeader) {
  ScratchDir dir("bop-results");
  std::vector<Estimate> estimates = {{2, 3, 1, 0.75, SomePose(0.4, {0.1, -0.2, 1.123456789}), 0.5},
                                     {2, 3, 5, 1.0, SomePose(-1.3, {0.0, 0.0, 0.9}), 0.5},
                                     {2, 4, 5, 0.1, SomePose(2.9, {0.3, 0.2, 0.7}), -1.0}};
  WriteBopResults(dir / "m_lmo-test.csv", estimates);
  const std::vector<Estimate> back = ReadBopResults(dir / "m_lmo-test.csv");
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].scene_id, estimates[i].scene_id);
    EXPECT_EQ(back[i].obj_id, estimates[i].obj_id);
    EXPECT_EQ(back[i].score, estimates[i].score);
    EXPECT_EQ(back[i].cam_from_obj.rotation, estimates[i].cam_from_obj.rotation);
    EXPECT_EQ(back[i].cam_from_obj.translation, estimates[i].cam_from_obj.translation);
    EXPECT_EQ(back[i].time_s, estimates[i].time_s);
  }
}

TEST(DatasetWriter, AddsFramesToAnExistingDataset) {
  ScratchDir dir("bop-append");
  const BopCamera camera{SmallCamera(), 0.1};
  auto frame = [&](int im_id) {
    Observation obs;
    obs.scene_id = 1;
    obs.im_id = im_id;
    obs.intrinsics = SmallCamera();
    obs.rgb = cv::Mat(48, 64, CV_8UC3, cv::Scalar(im_id, 2, 3));
    obs.depth = cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.5 + 0.1 * im_id));
    obs.ir = cv::Mat(48, 64, CV_32FC1, cv::Scalar(0.25));
    obs.world_from_cam = SomePose(0.1 * im_id, {0.0, 0.1, 0.2});
    GroundTruth gt;
    gt.scene_id = 1;
    gt.im_id = im_id;
    GtInstance inst;
    inst.obj_id = 2;
    inst.cam_from_obj = SomePose(0.5, {0.0, 0.0, 0.6});
    inst.mask = cv::Mat::zeros(48, 64, CV_8UC1);
    inst.mask(cv::Rect(10, 10, 5, 5)).setTo(255);
    inst.mask_visib = inst.mask.clone();
    inst.bbox_obj = inst.bbox_visib = {10, 10, 5, 5};
    inst.px_count_all = inst.px_count_visib = inst.px_count_valid = 25;
    inst.visib_fract = 1.0;
    gt.instances.push_back(inst);
    gt.depth_ideal = obs.depth.clone();
    gt.normals = cv::Mat(48, 64, CV_32FC3, cv::Scalar(0, 0, -1));
    gt.fail_reason =
        cv::Mat(48, 64, CV_8UC1, cv::Scalar(static_cast<int>(DepthFailReason::kProjectorShadow)));
    gt.material_class = cv::Mat(48, 64, CV_8UC1, cv::Scalar(1));
    return std::make_pair(obs, gt);
  };
  {
    DatasetWriter writer(dir.path(), camera);
    auto [obs, gt] = frame(0);
    writer.AddFrame(obs, gt);
    writer.SetSceneMeta(1, SceneMeta{"realsense_d435", {{2, MaterialClass::kTransparent}}, "{}"});
  }
  {
    DatasetWriter writer(dir.path(), camera);  // a second process adds a frame
    auto [obs, gt] = frame(1);
    writer.AddFrame(obs, gt);
  }
  const AnnotatedDataset annotated = AnnotatedDataset::Open(dir.path());
  const BopDataset& ds = annotated.dataset();
  EXPECT_EQ(ds.scene(1).image_ids, (std::vector<int>{0, 1}));
  for (int im_id : {0, 1}) {
    auto [obs, gt] = frame(im_id);
    const Observation o = ds.LoadObservation(1, im_id);
    const GroundTruth g = datasets::LoadGroundTruth(annotated, 1, im_id);
    EXPECT_EQ(cv::norm(o.rgb, obs.rgb, cv::NORM_INF), 0.0);
    EXPECT_LE(cv::norm(o.depth, obs.depth, cv::NORM_INF), 0.05e-3 + 1e-6);
    EXPECT_EQ(cv::norm(o.ir, obs.ir, cv::NORM_INF), 0.0);
    EXPECT_EQ(o.sensor, "realsense_d435");
    ASSERT_TRUE(o.world_from_cam.has_value());
    EXPECT_LE(testing::TranslationDistance(*o.world_from_cam, *obs.world_from_cam), 1e-12);
    ASSERT_EQ(g.instances.size(), 1u);
    EXPECT_EQ(cv::norm(g.instances[0].mask, gt.instances[0].mask, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(g.normals, gt.normals, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(g.depth_ideal, gt.depth_ideal, cv::NORM_INF), 0.0);
    EXPECT_EQ(g.fail_reason.at<uchar>(3, 3), static_cast<uchar>(DepthFailReason::kProjectorShadow));
    EXPECT_EQ(g.material_class.at<uchar>(3, 3), 1);
  }
  // A writer with another camera refuses the folder instead of mixing intrinsics.
  BopCamera other = camera;
  other.intrinsics.fx = 400.0;
  GB_EXPECT_ERROR(DatasetWriter(dir.path(), other), "camera.json", "differs");
}

// ---- Malformed input
// --------------------------------------------------------------------------------------

class BopMalformed : public ::testing::Test {
 protected:
  fs::path Write(const std::string& name, const std::string& content) {
    const fs::path p = dir_ / name;
    WriteText(p, content);
    return p;
  }
  ScratchDir dir_{"bop-malformed"};
};

constexpr const char* kGoodGt =
    R"({"3": [{"cam_R_m2c": [1, 0, 0, 0, 1, 0, 0, 0, 1], "cam_t_m2c": [1, 2, 300], "obj_id": 4}]})";

TEST_F(BopMalformed, SceneGtErrorsNameTheFileImageAndKey) {
  EXPECT_EQ(ReadSceneGt(Write("good.json", kGoodGt)).at(3).at(0).obj_id, 4);
  const std::string text = kGoodGt;
  for (std::size_t cut : {std::size_t{1}, text.size() / 3, text.size() / 2, text.size() - 2}) {
    GB_EXPECT_ERROR(ReadSceneGt(Write("cut.json", text.substr(0, cut))), "cut.json",
                    "invalid JSON");
  }
  GB_EXPECT_ERROR(
      ReadSceneGt(Write(
          "type.json",
          R"({"3": [{"cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": "1 2 3", "obj_id": 4}]})")),
      "type.json", "image 3", "instance 0", "cam_t_m2c", "string");
  GB_EXPECT_ERROR(
      ReadSceneGt(Write("missing.json",
                        R"({"3": [{"cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [1,2,3]}]})")),
      "missing.json", "image 3", "missing key 'obj_id'");
  GB_EXPECT_ERROR(
      ReadSceneGt(Write(
          "nan.json",
          R"({"3": [{"cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [NaN,2,3], "obj_id": 4}]})")),
      "nan.json", "invalid JSON");
  GB_EXPECT_ERROR(
      ReadSceneGt(Write(
          "null.json",
          R"({"3": [{"cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [null,2,3], "obj_id": 4}]})")),
      "null.json", "cam_t_m2c", "element 0", "expected a number");
  GB_EXPECT_ERROR(
      ReadSceneGt(
          Write("short.json",
                R"({"3": [{"cam_R_m2c": [1,0,0,0,1,0,0,0], "cam_t_m2c": [1,2,3], "obj_id": 4}]})")),
      "short.json", "cam_R_m2c", "expected 9 numbers (got 8)");
  GB_EXPECT_ERROR(
      ReadSceneGt(Write(
          "notrot.json",
          R"({"3": [{"cam_R_m2c": [2,0,0,0,1,0,0,0,1], "cam_t_m2c": [1,2,3], "obj_id": 4}]})")),
      "notrot.json", "cam_R_m2c", "not a rotation");
  GB_EXPECT_ERROR(ReadSceneGt(Write("id.json", R"({"three": []})")), "id.json", "'three'",
                  "does not parse");
  GB_EXPECT_ERROR(
      ReadSceneGt(Write(
          "objid.json",
          R"({"3": [{"cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [1,2,3], "obj_id": 1.5}]})")),
      "objid.json", "obj_id", "expected an integer");
  GB_EXPECT_ERROR(ReadSceneGt(Write("list.json", R"({"3": {"obj_id": 1}})")), "list.json",
                  "image 3", "expected a list");
  GB_EXPECT_ERROR(ReadSceneGt(dir_ / "absent.json"), "absent.json", "cannot open");
}

TEST_F(BopMalformed, CameraInfoAndModelsInfoErrors) {
  GB_EXPECT_ERROR(
      ReadBopCamera(Write("camera.json", R"({"fx": 1, "fy": 1, "cx": 1, "cy": 1, "width": 640})")),
      "camera.json", "missing key 'height'");
  GB_EXPECT_ERROR(
      ReadBopCamera(Write("camera2.json",
                          R"({"fx": -1, "fy": 1, "cx": 1, "cy": 1, "width": 640, "height": 480})")),
      "camera2.json", "fx must be a positive");
  GB_EXPECT_ERROR(
      ReadSceneCamera(Write("sc.json", R"({"0": {"cam_K": [500, 1, 320, 0, 500, 240, 0, 0, 1]}})"),
                      640, 480),
      "sc.json", "image 0", "cam_K", "pinhole");
  GB_EXPECT_ERROR(
      ReadSceneGtInfo(Write(
          "info.json",
          R"({"0": [{"bbox_obj": [1,2,3], "bbox_visib": [1,2,3,4], "px_count_all": 1, "px_count_valid": 1, "px_count_visib": 1, "visib_fract": 1}]})")),
      "info.json", "image 0", "instance 0", "bbox_obj", "expected 4 numbers");
  GB_EXPECT_ERROR(
      ReadSceneGtInfo(Write(
          "info2.json",
          R"({"0": [{"bbox_obj": [1,2,3,4], "bbox_visib": [1,2,3,4], "px_count_all": 1, "px_count_valid": 1, "px_count_visib": 1, "visib_fract": 1.5}]})")),
      "info2.json", "visib_fract", "[0, 1]");
  GB_EXPECT_ERROR(
      ReadModelsInfo(Write(
          "mi.json",
          R"({"1": {"diameter": 10, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1}})")),
      "mi.json", "object 1", "missing key 'size_z'");
  GB_EXPECT_ERROR(
      ReadModelsInfo(Write(
          "mi2.json",
          R"({"1": {"diameter": 10, "min_x": 0, "min_y": 0, "min_z": 0, "size_x": 1, "size_y": 1, "size_z": 1, "symmetries_discrete": [[1,0,0,0, 0,1,0,0, 0,0,1,0]]}})")),
      "mi2.json", "symmetries_discrete", "element 0", "expected 16 numbers");
  GB_EXPECT_ERROR(ReadModelsInfo(Write("mi3.json", R"({"x1": {}})")), "mi3.json", "'x1'");
  GB_EXPECT_ERROR(
      ReadSceneMeta(Write("meta.json", R"({"sensor": "k", "material_classes": {"1": "glassy"}})")),
      "meta.json", "object 1", "glassy");
}

TEST_F(BopMalformed, ImagesOfTheWrongKindSizeOrTruncated) {
  const CameraIntrinsics k = SmallCamera();
  cv::Mat depth16(48, 64, CV_16UC1, cv::Scalar(1000));
  cv::imwrite((dir_ / "ok.png").string(), depth16);
  EXPECT_FLOAT_EQ(ReadDepthPng(dir_ / "ok.png", 1.0, &k).at<float>(0, 0), 1.0f);
  cv::imwrite((dir_ / "small.png").string(), cv::Mat(40, 64, CV_16UC1, cv::Scalar(1000)));
  GB_EXPECT_ERROR(ReadDepthPng(dir_ / "small.png", 1.0, &k), "small.png", "64x40", "64x48");
  cv::imwrite((dir_ / "rgb.png").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  GB_EXPECT_ERROR(ReadDepthPng(dir_ / "rgb.png", 1.0, &k), "rgb.png", "16-bit");
  const std::string bytes = ReadFileToString(dir_ / "ok.png");
  for (std::size_t cut :
       {std::size_t{0}, std::size_t{8}, std::size_t{40}, bytes.size() / 2, bytes.size() - 12}) {
    WriteText(dir_ / "cut.png", bytes.substr(0, cut));
    GB_EXPECT_ERROR(ReadDepthPng(dir_ / "cut.png", 1.0, &k), "cut.png");
  }
  GB_EXPECT_ERROR(ReadGrayImage(dir_ / "none.png"), "none.png", "not found");
  // Only PNG and JPEG reach OpenCV's decoder: a TIFF or an EXR named .png is refused by its
  // signature (an EXR header through imdecode made OpenEXR allocate 1.7 GB: tests/fuzz).
  cv::imwrite((dir_ / "tiff.tif").string(), depth16);
  WriteText(dir_ / "tiff.png", ReadFileToString(dir_ / "tiff.tif"));
  GB_EXPECT_ERROR(ReadDepthPng(dir_ / "tiff.png", 1.0, &k), "tiff.png", "not a PNG or JPEG");
  cv::imwrite((dir_ / "jpeg.jpg").string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(1, 2, 3)));
  EXPECT_EQ(ReadColorImage(dir_ / "jpeg.jpg", &k).cols, 64);
  WriteText(dir_ / "exr.png", "\x76\x2f\x31\x01\x02\x00\x00\x00channels");
  GB_EXPECT_ERROR(ReadGrayImage(dir_ / "exr.png"), "exr.png", "not a PNG or JPEG");
}

TEST_F(BopMalformed, DatasetLevelErrors) {
  GB_EXPECT_ERROR(BopDataset::Open(dir_ / "nothing"), "nothing", "not a folder");
  const fs::path root = dir_ / "ds";
  WriteBopCamera(root / "camera.json", {SmallCamera(), 1.0});
  fs::create_directories(root / "test" / "scene_one");
  WriteText(root / "test" / "scene_one" / "scene_camera.json", "{}");
  GB_EXPECT_ERROR(BopDataset::Open(root), "scene_one", "does not parse");
  fs::remove_all(root / "test" / "scene_one");
  const fs::path scene = root / "test" / "000001";
  WriteSceneCamera(scene / "scene_camera.json", {{0, {SmallCamera(), 1.0, std::nullopt}}});
  // The ground truth is checked where it is read (LoadSceneAnnotations, AnnotatedDataset), not by
  // BopDataset::Open: a method never reads it.
  WriteText(scene / "scene_gt.json", kGoodGt);  // image 3 has no camera entry
  EXPECT_EQ(BopDataset::Open(root).scene(1).image_ids, (std::vector<int>{0}));
  GB_EXPECT_ERROR(LoadSceneAnnotations(BopDataset::Open(root), 1), "scene_gt.json", "image 3",
                  "scene_camera.json");
  GB_EXPECT_ERROR(AnnotatedDataset::Open(root), "scene_gt.json", "image 3", "scene_camera.json");
  WriteSceneGt(scene / "scene_gt.json", {{0, {{1, Rigid3d()}}}});
  WriteSceneGtInfo(scene / "scene_gt_info.json", {{0, {}}});
  GB_EXPECT_ERROR(AnnotatedDataset::Open(root), "scene_gt_info.json", "image 0", "0 entries");
  WriteSceneGtInfo(scene / "scene_gt_info.json", {{0, {GtInfo{}}}});
  const AnnotatedDataset annotated = AnnotatedDataset::Open(root);
  EXPECT_EQ(annotated.annotations(1).gt.at(0).at(0).obj_id, 1);
  EXPECT_EQ(annotated.annotations(1).gt_info.at(0).size(), 1u);
  GB_EXPECT_ERROR(annotated.annotations(7), "no scene 7");
  fs::remove(scene / "scene_gt.json");
  fs::remove(scene / "scene_gt_info.json");
  EXPECT_TRUE(
      LoadSceneAnnotations(BopDataset::Open(root), 1).gt.empty());  // a split without answers
}

TEST_F(BopMalformed, ResultsErrorsNameTheLine) {
  const std::string header = "scene_id,im_id,obj_id,score,R,t,time\n";
  const std::string good = "2,3,1,0.9,1 0 0 0 1 0 0 0 1,10 20 300,0.5\n";
  EXPECT_EQ(ReadBopResults(Write("ok.csv", header + good)).size(), 1u);
  EXPECT_EQ(ReadBopResults(Write("nohead.csv", good + good)).size(), 2u);
  EXPECT_TRUE(ReadBopResults(Write("headonly.csv", header)).empty());  // a method found nothing
  GB_EXPECT_ERROR(ReadBopResults(Write("empty.csv", "")), "empty.csv", "empty", "header");
  GB_EXPECT_ERROR(ReadBopResults(Write("blank.csv", "\n \n")), "blank.csv", "empty");
  fs::create_directories(dir_ / "folder.csv");
  GB_EXPECT_ERROR(ReadBopResults(dir_ / "folder.csv"), "folder.csv", "is a folder");
  GB_EXPECT_ERROR(
      ReadBopResults(Write("cols.csv", header + good + "2,3,1,0.9,1 0 0 0 1 0 0 0 1,10 20 300\n")),
      "cols.csv:3", "7 comma-separated fields", "got 6");
  GB_EXPECT_ERROR(
      ReadBopResults(Write("rot.csv", header + "2,3,1,0.9,1 0 0 0 2 0 0 0 1,10 20 300,0.5\n")),
      "rot.csv:2", "field R", "not a rotation");
  GB_EXPECT_ERROR(
      ReadBopResults(Write("nan.csv", header + "2,3,1,nan,1 0 0 0 1 0 0 0 1,10 20 300,0.5\n")),
      "nan.csv:2", "score");
  GB_EXPECT_ERROR(
      ReadBopResults(Write("tnan.csv", header + "2,3,1,0.5,1 0 0 0 1 0 0 0 1,10 nan 300,0.5\n")),
      "tnan.csv:2", "field t");
  GB_EXPECT_ERROR(ReadBopResults(Write(
                      "time.csv", header + good + "2,3,5,0.9,1 0 0 0 1 0 0 0 1,10 20 300,0.7\n")),
                  "time.csv:3", "differs", "line 2", "more than 1 ms");
  // Within the toolkit's 1 ms the times of one image agree; each row keeps its own.
  const auto close = ReadBopResults(
      Write("close.csv", header + good + "2,3,5,0.9,1 0 0 0 1 0 0 0 1,10 20 300,0.5009\n"));
  ASSERT_EQ(close.size(), 2u);
  EXPECT_DOUBLE_EQ(close[1].time_s, 0.5009);
  GB_EXPECT_ERROR(
      ReadBopResults(Write("id.csv", header + "2,x,1,0.9,1 0 0 0 1 0 0 0 1,10 20 300,0.5\n")),
      "id.csv:2", "im_id", "'x'");
  GB_EXPECT_ERROR(
      ReadBopResults(Write("rcount.csv", header + "2,3,1,0.9,1 0 0 0 1 0 0 0,10 20 300,0.5\n")),
      "rcount.csv:2", "field R", "expected 9");
  ResultsReadOptions known;
  known.known_obj_ids = {1, 5};
  EXPECT_EQ(ReadBopResults(dir_ / "ok.csv", known).size(), 1u);
  GB_EXPECT_ERROR(
      ReadBopResults(
          Write("obj.csv", header + good + "2,3,7,0.9,1 0 0 0 1 0 0 0 1,10 20 300,0.5\n"), known),
      "obj.csv:3", "obj_id", "7", "no model");
  ResultsReadOptions images;
  images.known_images = {{2, 3}};
  EXPECT_EQ(ReadBopResults(dir_ / "ok.csv", images).size(), 1u);
  GB_EXPECT_ERROR(
      ReadBopResults(Write("im.csv", header + good + "2,4,1,0.9,1 0 0 0 1 0 0 0 1,10 20 300,0.5\n"),
                     images),
      "im.csv:3", "scene 2 image 4", "not in the dataset");
}

}  // namespace
}  // namespace glassbench::datasets

#pragma once
// The real Kinect v1 frame of ../shared/data/real/wg_transparent_objects_kinect_sample
// (papers/000's sample input: two glasses on a desk) as an Observation, and its two captured
// point-cloud models.

#include <cmath>
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core/persistence.hpp>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/frame.h"
#include "glassbench/datasets/model_file.h"
#include "test_support.h"

namespace glassbench::testing {

inline std::filesystem::path WgSampleDir() {
  return RealDataDir() / "wg_transparent_objects_kinect_sample";
}

// RGB, depth (NaN -> 0, metres), the registration mask as depth_ignore_mask, and the intrinsics of
// camera.yml (fx = fy = 525, cx 320.5, cy 240.5; no distortion).
inline datasets::Observation LoadWgObservation() {
  datasets::Observation obs;
  cv::FileStorage storage((WgSampleDir() / "depth.xml.gz").string(), cv::FileStorage::READ);
  EXPECT_TRUE(storage.isOpened());
  storage["depth_image"] >> obs.depth;
  cv::patchNaNs(obs.depth, 0.0);
  obs.rgb = datasets::ReadColorImage(WgSampleDir() / "image.png");
  obs.depth_ignore_mask = datasets::ReadGrayImage(WgSampleDir() / "registrationMask.png");
  obs.intrinsics = {525.0, 525.0, 320.5, 240.5, 640, 480};
  obs.sensor = "kinect_v1";
  return obs;
}

// trainObject_1.ply as "glass" (obj_id 1) and trainObject_2.ply as "middle_cup" (obj_id 2): point
// clouds in metres, up axis +z, origin at the bottom centre.
inline std::vector<datasets::ObjectModel> LoadWgModels() {
  std::vector<datasets::ObjectModel> models;
  int id = 1;
  for (const char* name : {"glass", "middle_cup"}) {
    datasets::ModelFileOptions options;
    options.id = id;
    options.name = name;
    models.push_back(datasets::LoadModelFile(
        WgSampleDir() / ("trainObject_" + std::to_string(id) + ".ply"), options));
    ++id;
  }
  return models;
}

}  // namespace glassbench::testing

#pragma once
// The detections side file of a results file R = METHOD_DATASET-SPLIT.csv (issue 14): the pose-free
// findings of a method (labels, boxes, masks, 3D positions), R.detections.csv:
//
//   scene_id,im_id,obj_id,label,score,box,position,mask
//   1,0,0,transparent,0.9,210 140 60 120,12.5 -40 880,640x480:134515 6 634 ...
//
// box: "x y w h" in pixels (BOP's bbox), or empty; position: "x y z" of the object in the camera
// frame in millimetres (BOP's unit at the file), or empty; mask: the image size and the run lengths
// of the mask in row-major order, first a run of 0 (unset), then alternating set / unset runs,
// "WxH:r0 r1 ...", or empty. One row per detection, in (scene, image) order as written.

#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "glassbench/datasets/frame.h"

namespace glassbench::datasets {

// "WxH:r0 r1 ..." of a CV_8UC1 mask (any non-zero pixel is set).
std::string EncodeMaskRuns(const cv::Mat& mask);
// The inverse (255 = set). Throws Error(where, ...) for malformed text, runs that do not add up to
// W x H, or (when `expected` is not empty) a size other than `expected`.
cv::Mat DecodeMaskRuns(std::string_view text, const std::string& where, cv::Size expected = {});

// Writes the side file atomically (header and one row per detection). Throws Error for a label
// holding a character the format cannot carry.
void WriteDetections(const std::filesystem::path& path, const std::vector<Detection>& detections);

// Reads a side file. Throws Error naming FILE:LINE and the field for a wrong header or column
// count, a field that does not parse, a negative id, a label with characters outside the label
// rule, a non-finite score or position, a box with negative size, a malformed mask, or, when
// `known_images` is not empty, an image not in it.
std::vector<Detection> ReadDetections(const std::filesystem::path& path,
                                      const std::set<std::pair<int, int>>& known_images = {});

}  // namespace glassbench::datasets

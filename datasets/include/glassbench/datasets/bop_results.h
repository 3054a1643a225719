#pragma once
// The BOP results CSV: `scene_id,im_id,obj_id,score,R,t,time`, R row-major (model to camera), t in
// mm, time the wall seconds of the whole image (-1 = unknown). The first line is a header only if
// it holds the header string (METRICS.md).

#include <filesystem>
#include <set>
#include <utility>
#include <vector>

#include "glassbench/datasets/frame.h"

namespace glassbench::datasets {

struct ResultsReadOptions {
  // Max |R^T R - I| entry (and |det R - 1|) accepted: as for annotation files (bop_format.cc),
  // since real BOP rotations are not re-orthonormalised (LM-O's reach |det R - 1| = 0.014) and a
  // method may start from them; a scale or a reflection is still rejected.
  double rotation_tolerance = 0.05;
  // When not empty: the obj_ids the dataset has models for; any other is an error naming the line.
  std::set<int> known_obj_ids;
  // When not empty: the (scene_id, im_id) of the dataset's split; any other is an error naming
  // the line.
  std::set<std::pair<int, int>> known_images;
};

// Throws Error naming the file and the line for a wrong column count, a field that does not parse,
// NaN or inf, a rotation that is not orthonormal, an obj_id outside options.known_obj_ids, or times
// that differ within one image.
std::vector<Estimate> ReadBopResults(const std::filesystem::path& path,
                                     const ResultsReadOptions& options = {});

// Writes the header and one line per estimate (t converted to mm), atomically.
void WriteBopResults(const std::filesystem::path& path, const std::vector<Estimate>& estimates);

}  // namespace glassbench::datasets

#pragma once
// The BOP results CSV: `scene_id,im_id,obj_id,score,R,t,time`, R row-major (model to camera), t in
// mm, time the wall seconds of the whole image (-1 = unknown). The first line is a header only if
// it holds "scene_id" (METRICS.md). Beside it, the stages side file with the per-stage times.
// Both are read with the CSV rule of csv.h (fields trimmed, blank lines skipped).

#include <filesystem>
#include <set>
#include <string>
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

// ---- the stages side file METHOD_DATASET-SPLIT.stages.csv ---------------------------------------

// The wall time of one stage of a method on one image (papers/002 Table 2 splits the time per image
// into stages; the BOP results CSV has only the total). An estimator leaves the ids 0 (it times one
// image; the caller sets them).
struct StageTime {
  int scene_id = 0, im_id = 0;
  // The method's own name for the stage, e.g. "segmentation": not empty, no ',' or line break, no
  // leading or trailing space or tab (so that it reads back the same).
  std::string stage;
  double seconds = 0.0;  // wall seconds, finite and >= 0
};

// Reads a stages side file: the header `scene_id,im_id,stage,seconds`, then any number of rows per
// image (several rows of one stage in one image are several samples), returned in file order.
// Throws Error naming file:line and the field for a wrong header or column count, an empty stage
// name, seconds that are not a finite number >= 0, or, when `known_images` is not empty, a
// (scene_id, im_id) not in it.
std::vector<StageTime> ReadStageTimes(const std::filesystem::path& path,
                                      const std::set<std::pair<int, int>>& known_images = {});

// Writes the header and one row per stage time in the given order (seconds as the shortest text
// that reads back exactly), atomically. A stage name breaking StageTime::stage's rule is a bug
// (GB_CHECK).
void WriteStageTimes(const std::filesystem::path& path, const std::vector<StageTime>& times);

}  // namespace glassbench::datasets

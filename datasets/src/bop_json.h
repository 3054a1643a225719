#pragma once
// The JSON conventions of the BOP files (poses in millimetres, row-major rotations, {"im_id": ...}
// objects), shared by bop_format.cc and the ground-truth target's bop_gt_format.cc (private to
// glassbench_datasets and glassbench_ground_truth, like json_util.h).

#include <string_view>

#include <Eigen/Core>

#include "glassbench/datasets/bop_format.h"
#include "json_util.h"

namespace glassbench::datasets::bop_json {

// Real BOP annotations are not re-orthonormalised: in LM-O's scene 2, |det R - 1| reaches 0.014.
// Accept that (the values are kept exactly as written); reject what is no rotation at all (a scale,
// a reflection).
constexpr double kFileRotationTolerance = 0.05;

json_util::Json RowMajor(const Eigen::Matrix3d& r);
json_util::Json Millimetres(const Eigen::Vector3d& t);
Eigen::Matrix3d ReadRotation(const json_util::Json& object, std::string_view key,
                             const json_util::Context& ctx);
Eigen::Vector3d ReadMillimetres(const json_util::Json& object, std::string_view key,
                                const json_util::Context& ctx);

// Iterates a {"im_id": value} object in file order, parsing each key as an id.
template <typename Fn>
void ForEachImage(const json_util::Json& root, const json_util::Context& ctx, Fn&& fn) {
  json_util::ExpectObject(root, ctx);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const int im_id = ParseId(it.key(), ctx.file() + ": image key");
    fn(im_id, it.value(), ctx.At("image " + it.key()));
  }
}

}  // namespace glassbench::datasets::bop_json

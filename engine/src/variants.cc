#include "glassbench/engine/variants.h"

#include <cmath>
#include <functional>
#include <sstream>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {
namespace {

struct VariantEntry {
  VariantInfo info;
  // Switches the variant's parts of the options; the estimator is a Lysenkov2012Estimator for all.
  std::function<void(LysenkovOptions*)> configure;
};

const std::vector<VariantEntry>& Table() {
  static const std::vector<VariantEntry> table = {
      {{"lysenkov2012",
        "papers/000 as published: invalid-depth + GrabCut segmentation, templates, "
        "LM-ICP, support-plane constraint, recognition by minimum cost",
        false},
       [](LysenkovOptions*) {}},
      {{"lysenkov2012/no-grabcut", "lysenkov2012 with the invalid-depth mask as the segmentation",
        false},
       [](LysenkovOptions* o) { o->segmentation.use_grabcut = false; }},
      {{"lysenkov2012/no-plane",
        "lysenkov2012 without the support plane (no table filter, unconstrained poses)", false},
       [](LysenkovOptions* o) { o->use_support_plane = false; }},
      {{"lysenkov2012/no-surface-edges",
        "lysenkov2012 refining against the silhouette only (no surface-edge model)", false},
       [](LysenkovOptions* o) { o->refinement.use_surface_edges = false; }},
      {{"lysenkov2012/no-refine",
        "lysenkov2012's initial poses only (Procrustes + ICP + eq. 5, best Chamfer)", false},
       [](LysenkovOptions* o) { o->refine = false; }},
      {{"lysenkov2012/oracle-mask",
        "ORACLE: lysenkov2012 segmenting from the ground-truth visible masks (an upper bound)",
        true},
       [](LysenkovOptions* o) { o->use_oracle_mask = true; }},
  };
  return table;
}

// One settable option: its description and the field it is bound to.
struct OptionEntry {
  VariantOptionInfo info;
  std::function<double&(LysenkovOptions*)> field_double;
  std::function<int&(LysenkovOptions*)> field_int;
  std::function<bool&(LysenkovOptions*)> field_bool;
};

OptionEntry Double(std::string name, double lo, double hi, std::string description,
                   std::function<double&(LysenkovOptions*)> field) {
  return {{std::move(name), VariantOptionKind::kDouble, lo, hi, std::move(description)},
          std::move(field),
          {},
          {}};
}
OptionEntry Int(std::string name, int lo, int hi, std::string description,
                std::function<int&(LysenkovOptions*)> field) {
  return {{std::move(name), VariantOptionKind::kInt, static_cast<double>(lo),
           static_cast<double>(hi), std::move(description)},
          {},
          std::move(field),
          {}};
}
OptionEntry Bool(std::string name, std::string description,
                 std::function<bool&(LysenkovOptions*)> field) {
  return {{std::move(name), VariantOptionKind::kBool, 0.0, 1.0, std::move(description)},
          {},
          {},
          std::move(field)};
}

const std::vector<OptionEntry>& OptionTable() {
  using O = LysenkovOptions;
  static const std::vector<OptionEntry> table = {
      Bool("use_grabcut", "refine the invalid-depth segments with GrabCut on the RGB image",
           [](O* o) -> bool& { return o->segmentation.use_grabcut; }),
      Bool("use_support_plane", "find the table, drop segments off it, constrain poses to it",
           [](O* o) -> bool& { return o->use_support_plane; }),
      Bool("refine", "refine the initial poses (LM-ICP and the plane QP)",
           [](O* o) -> bool& { return o->refine; }),
      Bool("use_surface_edges", "refine against the surface-edge model too, not only silhouettes",
           [](O* o) -> bool& { return o->refinement.use_surface_edges; }),
      Bool("use_plane_sweep", "add plane-sweep hypotheses when the template fits are poor",
           [](O* o) -> bool& { return o->use_plane_sweep; }),
      Bool("report_every_model", "write every model's fit of a kept segment (Fig. 8 + Fig. 9)",
           [](O* o) -> bool& { return o->report_every_model; }),
      Double("max_cost_px", 0.0, 1000.0, "recognition threshold on the fit cost, px",
             [](O* o) -> double& { return o->max_cost_px; }),
      Double("plane_sweep_below_cost_px", 0.0, 1000.0,
             "run the plane sweep when the best template fit costs more than this, px",
             [](O* o) -> double& { return o->plane_sweep_below_cost_px; }),
      Double("min_iou_gain", 0.0, 1.0, "IoU gain that recognises a further object in a segment",
             [](O* o) -> double& { return o->min_iou_gain; }),
      Double("min_inside_fraction", 0.0, 1.0,
             "fraction of a further object's silhouette inside its segment",
             [](O* o) -> double& { return o->min_inside_fraction; }),
      Double("max_segment_area_fraction", 0.0, 1.0,
             "segments larger than this fraction of the image are dropped",
             [](O* o) -> double& { return o->max_segment_area_fraction; }),
      Int("max_refined_hypotheses", 1, 100, "hypotheses refined per segment and model",
          [](O* o) -> int& { return o->max_refined_hypotheses; }),
      Int("num_tilts", 1, 1000, "template tilts R_x over 0-90 deg (10: the paper's)",
          [](O* o) -> int& { return o->training.num_tilts; }),
      Int("num_yaws", 1, 1000,
          "template yaws R_y of non-symmetric objects (10: the paper's 100 templates)",
          [](O* o) -> int& { return o->training.num_yaws; }),
  };
  return table;
}

const OptionEntry& FindOption(std::string_view name) {
  for (const OptionEntry& e : OptionTable()) {
    if (e.info.name == name) return e;
  }
  std::string known;
  for (const OptionEntry& e : OptionTable()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw Error("options." + std::string(name), "unknown variant option (known: " + known + ")");
}

}  // namespace

const std::vector<VariantOptionInfo>& ListVariantOptions() {
  static const std::vector<VariantOptionInfo> list = [] {
    std::vector<VariantOptionInfo> out;
    for (const OptionEntry& e : OptionTable()) out.push_back(e.info);
    return out;
  }();
  return list;
}

void SetVariantOption(EstimatorOptions* options, std::string_view name, double value) {
  const OptionEntry& e = FindOption(name);
  const std::string where = "options." + std::string(name);
  if (!(value >= e.info.min && value <= e.info.max)) {
    std::ostringstream s;
    s << "must lie in [" << e.info.min << ", " << e.info.max << "] (got " << value << ")";
    throw Error(where, s.str());
  }
  LysenkovOptions* o = &options->lysenkov;
  switch (e.info.kind) {
    case VariantOptionKind::kBool:
      if (value != 0.0 && value != 1.0) throw Error(where, "expected true or false");
      e.field_bool(o) = value != 0.0;
      break;
    case VariantOptionKind::kInt:
      if (value != std::floor(value)) throw Error(where, "expected a whole number");
      e.field_int(o) = static_cast<int>(value);
      break;
    case VariantOptionKind::kDouble:
      e.field_double(o) = value;
      break;
  }
}

double GetVariantOption(const EstimatorOptions& options, std::string_view name) {
  const OptionEntry& e = FindOption(name);
  LysenkovOptions copy = options.lysenkov;  // the accessors take a mutable struct
  switch (e.info.kind) {
    case VariantOptionKind::kBool:
      return e.field_bool(&copy) ? 1.0 : 0.0;
    case VariantOptionKind::kInt:
      return e.field_int(&copy);
    case VariantOptionKind::kDouble:
      break;
  }
  return e.field_double(&copy);
}

const std::vector<VariantInfo>& ListVariants() {
  static const std::vector<VariantInfo> list = [] {
    std::vector<VariantInfo> out;
    for (const VariantEntry& e : Table()) out.push_back(e.info);
    return out;
  }();
  return list;
}

std::unique_ptr<PoseEstimator> CreatePoseEstimator(std::string_view name,
                                                   const EstimatorOptions& options) {
  for (const VariantEntry& e : Table()) {
    if (e.info.name != name) continue;
    LysenkovOptions lysenkov = options.lysenkov;
    e.configure(&lysenkov);
    return std::make_unique<Lysenkov2012Estimator>(e.info.name, lysenkov);
  }
  std::string known;
  for (const VariantEntry& e : Table()) known += (known.empty() ? "" : ", ") + e.info.name;
  throw Error("variant", "unknown name '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace glassbench::engine

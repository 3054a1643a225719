#include "glassbench/engine/variants.h"

#include <functional>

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

}  // namespace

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

#pragma once
// The factory table of pose-estimation variants (DESIGN.md, STYLE.md: one explicit table, no static
// self-registration). `glassbench list variants` prints ListVariants().

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/engine/lysenkov2012.h"
#include "glassbench/engine/pose_estimator.h"

namespace glassbench::engine {

// Options of every estimator the factory makes; each variant reads its own part, and the variant's
// name then switches parts of it (e.g. "lysenkov2012/no-grabcut" sets lysenkov.use_grabcut =
// false).
struct EstimatorOptions {
  LysenkovOptions lysenkov;
};

struct VariantInfo {
  std::string name;          // e.g. "lysenkov2012/no-grabcut"
  std::string description;   // one line
  bool uses_oracle = false;  // reads OracleInputs (an upper bound, never a method's result)
};

const std::vector<VariantInfo>& ListVariants();

// Throws Error naming the variant and listing the known ones for an unknown name, and the field for
// invalid options.
std::unique_ptr<PoseEstimator> CreatePoseEstimator(std::string_view name,
                                                   const EstimatorOptions& options = {});

}  // namespace glassbench::engine

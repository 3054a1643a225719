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

// The options a suite file may set on a variant (`options: {max_cost_px: 8, num_yaws: 20}`): one
// explicit table of names, each bound to one field of EstimatorOptions, so that a configuration
// language (YAML in scenarios/) never needs to know the structs.
enum class VariantOptionKind { kBool, kInt, kDouble };
struct VariantOptionInfo {
  std::string name;  // e.g. "max_cost_px"
  VariantOptionKind kind = VariantOptionKind::kDouble;
  double min = 0.0, max = 0.0;  // the valid range (bools: 0-1)
  std::string description;      // one line
};
const std::vector<VariantOptionInfo>& ListVariantOptions();
// Sets option `name` (bools: 0 or 1; ints: a whole number) and returns the field's value as
// written. Throws Error naming the option for an unknown name (listing the known ones), a value
// out of range or a fraction for an integer.
void SetVariantOption(EstimatorOptions* options, std::string_view name, double value);
// The current value of option `name` (for resolved configurations and content hashes).
double GetVariantOption(const EstimatorOptions& options, std::string_view name);

}  // namespace glassbench::engine

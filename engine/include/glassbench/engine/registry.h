#pragma once
// The registry of estimation methods (issue 14). A method is one entry: its info (name, paper, what
// it needs), its typed options table, its named variants (option rows) and a factory. Variants are
// named "METHOD" (the method as published, or as its defaults) and "METHOD/ROW" (an ablation or an
// improvement, with the options the row sets).
//
// The built-in methods are registered by one explicit table (engine/src/builtin_methods.cc: one
// line per method, no static self-registration, STYLE.md); a program or a test may register more
// with Registry::Register before use. Nothing outside a method's folder names its options struct:
// scenarios/ sets options through MethodOptions and creates estimators through Create.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "glassbench/engine/method_options.h"
#include "glassbench/engine/pose_estimator.h"

namespace glassbench::engine {

// What a method reads.
struct MethodNeeds {
  bool rgb = true;
  bool depth = true;
  bool ir = false;
  bool sequence = false;        // consumes whole scenes (EstimateSequence), not single images
  bool training_views = false;  // Train needs TrainingData::views (a dataset's train split)
};

// The oracle inputs a variant reads (OracleInputs); any of them makes the variant an oracle.
struct OracleNeeds {
  bool masks = false;        // OracleInputs::instances (visible masks with obj_id)
  bool normals = false;      // OracleInputs::normals
  bool ideal_depth = false;  // OracleInputs::depth_ideal
  bool Any() const { return masks || normals || ideal_depth; }
};

struct MethodInfo {
  std::string name;         // "lysenkov2012": letters, digits, '_' (it prefixes option names)
  std::string paper;        // "papers/000", or "" for a baseline
  std::string description;  // one line
  MethodNeeds needs;
};

// A named row of a method: the options it sets over the method's defaults.
struct VariantSpec {
  std::string row;                         // "" for the method itself, else e.g. "no-grabcut"
  std::string description;                 // one line
  std::map<std::string, OptionValue> set;  // option name -> value
  OracleNeeds oracle;                      // a row reading oracle inputs must say "oracle"
  // What the row reads when it differs from the method's MethodInfo::needs (a row that consumes
  // whole sequences, papers/003's /multiview); empty: the method's.
  std::optional<MethodNeeds> needs;
};

// What the factory receives: the variant's full name and its resolved options (the method's
// defaults, then the row's, then the user's).
struct EstimatorConfig {
  std::string variant;  // "lysenkov2012/no-grabcut"
  MethodOptions options;
  OracleNeeds oracle;  // the row's: what OracleInputs the estimator will be given
};
using EstimatorFactory = std::function<std::unique_ptr<PoseEstimator>(const EstimatorConfig&)>;

// The factory of a method whose estimator is built from (variant name, its options struct filled
// by `binder`, which must outlive the registry: the method's static binder).
template <typename Estimator, typename Options>
EstimatorFactory BoundFactory(const OptionBinder<Options>& binder) {
  return [&binder](const EstimatorConfig& config) -> std::unique_ptr<PoseEstimator> {
    Options options;
    binder.Apply(config.options, &options);
    return std::make_unique<Estimator>(config.variant, options);
  };
}

// A method that learns from observations of a known set-up in advance (papers/003's table of
// unmeasured areas, V-A) rather than from object models: given the observations of a suite's
// `learn:` scenes (never their ground truth) and the method's options, it writes what it learned
// to `out` (a file the method's path option then names).
using MethodLearner =
    std::function<void(const std::vector<datasets::Observation>& observations,
                       const MethodOptions& options, const std::filesystem::path& out)>;

struct MethodEntry {
  MethodInfo info;
  std::vector<OptionSpec> options;
  std::vector<VariantSpec> variants;  // the first row should be the method itself (row "")
  EstimatorFactory factory;
  MethodLearner learner;  // empty for methods without a learning stage
};

// One variant as `glassbench list variants` shows it.
struct VariantInfo {
  std::string name;         // "METHOD" or "METHOD/ROW"
  std::string method;       // "METHOD"
  std::string description;  // the row's
  OracleNeeds oracle;
  MethodNeeds needs;
  bool uses_oracle() const { return oracle.Any(); }
};

class Registry {
 public:
  // The process's registry, holding the built-in methods (registered on first use).
  static Registry& Default();

  // Adds a method. Throws Error (where = "method NAME") for a name already taken or malformed, an
  // option default of the wrong type or out of range, a row setting an unknown option, a row
  // name used twice, a row reading oracle inputs without "oracle" in its name, or no factory.
  void Register(MethodEntry entry);

  std::vector<VariantInfo> ListVariants() const;  // methods in registration order, rows in order
  std::vector<MethodInfo> ListMethods() const;
  const MethodEntry& Method(std::string_view method) const;  // throws Error, listing the known ones
  VariantInfo Variant(std::string_view variant) const;       // throws Error, listing the known ones

  // The variant's options with the row's values applied: what a user's settings go on top of.
  MethodOptions DefaultOptions(std::string_view variant) const;
  // Creates the variant's estimator with `options` (from DefaultOptions, maybe changed). Throws
  // Error for an unknown variant, options of another method, or options the method refuses.
  std::unique_ptr<PoseEstimator> Create(std::string_view variant,
                                        const MethodOptions& options) const;
  std::unique_ptr<PoseEstimator> Create(std::string_view variant) const;

 private:
  const MethodEntry* Find(std::string_view method) const;
  std::pair<const MethodEntry*, const VariantSpec*> FindVariant(std::string_view variant) const;

  mutable std::mutex mutex_;
  std::vector<std::unique_ptr<MethodEntry>> methods_;  // stable addresses
};

// The built-in methods (engine/src/builtin_methods.cc), registered into Registry::Default().
void RegisterBuiltinMethods(Registry* registry);

}  // namespace glassbench::engine

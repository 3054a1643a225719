// The table of variant options a suite file may set: each name sets its own field, values round
// trip, and bad names and values are errors naming the option.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "glassbench/engine/variants.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

TEST(VariantOptions, EachOptionSetsItsOwnFieldAndRoundTrips) {
  std::set<std::string> names;
  for (const VariantOptionInfo& info : ListVariantOptions()) {
    EXPECT_TRUE(names.insert(info.name).second) << "listed twice: " << info.name;
    EXPECT_FALSE(info.description.empty()) << info.name;
    EstimatorOptions options;
    // A value different from the default, inside the range.
    const double before = GetVariantOption(options, info.name);
    const double value = info.kind == VariantOptionKind::kBool ? 1.0 - before
                         : before < info.max                   ? std::min(info.max, before + 1.0)
                                                               : info.min;
    SetVariantOption(&options, info.name, value);
    EXPECT_EQ(GetVariantOption(options, info.name), value) << info.name;
    // Every other option keeps its default: the option is bound to its own field.
    const EstimatorOptions defaults;
    for (const VariantOptionInfo& other : ListVariantOptions()) {
      if (other.name == info.name) continue;
      EXPECT_EQ(GetVariantOption(options, other.name), GetVariantOption(defaults, other.name))
          << "setting " << info.name << " changed " << other.name;
    }
  }
  EXPECT_TRUE(names.count("max_cost_px"));
  EXPECT_TRUE(names.count("num_yaws"));
}

TEST(VariantOptions, TheOptionsReachTheEstimatorsFields) {
  EstimatorOptions options;
  SetVariantOption(&options, "use_grabcut", 0.0);
  SetVariantOption(&options, "num_yaws", 20.0);
  SetVariantOption(&options, "max_cost_px", 7.5);
  EXPECT_FALSE(options.lysenkov.segmentation.use_grabcut);
  EXPECT_EQ(options.lysenkov.training.num_yaws, 20);
  EXPECT_EQ(options.lysenkov.max_cost_px, 7.5);
}

TEST(VariantOptions, BadNamesAndValuesAreErrorsNamingTheOption) {
  EstimatorOptions options;
  GB_EXPECT_ERROR(SetVariantOption(&options, "max_cost", 1.0), "options.max_cost",
                  "unknown variant option", "max_cost_px");
  GB_EXPECT_ERROR(SetVariantOption(&options, "min_iou_gain", 1.5), "options.min_iou_gain",
                  "[0, 1]");
  GB_EXPECT_ERROR(SetVariantOption(&options, "num_yaws", 2.5), "options.num_yaws", "whole");
  GB_EXPECT_ERROR(SetVariantOption(&options, "num_tilts", 0.0), "options.num_tilts");
  GB_EXPECT_ERROR(SetVariantOption(&options, "refine", 0.5), "options.refine", "true or false");
  GB_EXPECT_ERROR(GetVariantOption(options, "nope"), "options.nope");
}

}  // namespace
}  // namespace glassbench::engine

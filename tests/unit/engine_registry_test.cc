// The estimator registry and the typed option tables (issue 14): every registered variant is made
// and named as listed, oracle variants say so, options are typed, ranged and namespaced, and a
// method registered from test code alone runs like a built-in one.
#include "glassbench/engine/registry.h"

#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "glassbench/datasets/error.h"
#include "methods/lysenkov2012/lysenkov2012.h"
#include "test_support.h"

namespace glassbench::engine {
namespace {

TEST(Registry, EveryVariantIsMadeWithItsNameAndOraclesSaySo) {
  const Registry& registry = Registry::Default();
  std::set<std::string> names;
  for (const VariantInfo& v : registry.ListVariants()) {
    EXPECT_TRUE(names.insert(v.name).second) << "listed twice: " << v.name;
    EXPECT_FALSE(v.description.empty()) << v.name;
    EXPECT_EQ(v.uses_oracle(), v.name.find("oracle") != std::string::npos) << v.name;
    EXPECT_EQ(registry.Create(v.name)->Name(), v.name);
  }
  EXPECT_TRUE(names.count("lysenkov2012"));
  EXPECT_TRUE(names.count("lysenkov2012/no-plane"));
  GB_EXPECT_ERROR(registry.Create("lysenkov2013"), "lysenkov2013", "lysenkov2012/no-plane");
  GB_EXPECT_ERROR(registry.Create("lysenkov2012/no-such-row"), "no-such-row");
}

TEST(Registry, EveryMethodFolderIsARegisteredMethod) {
  std::set<std::string> registered;
  for (const MethodInfo& m : Registry::Default().ListMethods()) registered.insert(m.name);
  std::set<std::string> folders;
  for (const auto& e :
       std::filesystem::directory_iterator(testing::SourceDir() / "engine/methods")) {
    if (e.is_directory()) folders.insert(e.path().filename().string());
  }
  // Every folder is registered (tests may register more methods into the same registry).
  for (const std::string& folder : folders) EXPECT_TRUE(registered.count(folder)) << folder;
  EXPECT_GE(folders.size(), 3u);
}

TEST(MethodOptions, EachOptionSetsItsOwnValueAndRoundTripsThroughText) {
  for (const MethodInfo& method : Registry::Default().ListMethods()) {
    SCOPED_TRACE(method.name);
    const MethodOptions defaults = Registry::Default().DefaultOptions(method.name);
    for (const OptionSpec& spec : defaults.specs()) {
      EXPECT_FALSE(spec.help.empty()) << spec.name;
      MethodOptions o = defaults;
      // A value different from the default, inside the range, set from its text.
      std::string text;
      switch (spec.type) {
        case OptionType::kBool:
          text = o.GetBool(spec.name) ? "false" : "true";
          break;
        case OptionType::kInt:
          text = std::to_string(o.GetInt(spec.name) < spec.max ? o.GetInt(spec.name) + 1
                                                               : o.GetInt(spec.name) - 1);
          break;
        case OptionType::kDouble:
          text = OptionValueText(o.GetDouble(spec.name) < spec.max
                                     ? std::min(spec.max, o.GetDouble(spec.name) + 0.5)
                                     : spec.min);
          break;
        default:
          text = "x";
      }
      o.SetFromText(method.name + "." + spec.name, text);  // the full name works as the short one
      EXPECT_EQ(OptionValueText(o.Get(spec.name)), text) << spec.name;
      for (const OptionSpec& other : defaults.specs()) {
        if (other.name == spec.name) continue;
        EXPECT_EQ(o.Get(other.name), defaults.Get(other.name))
            << "setting " << spec.name << " changed " << other.name;
      }
    }
  }
}

TEST(MethodOptions, BadNamesTypesAndValuesAreErrorsNamingTheOption) {
  MethodOptions o = Registry::Default().DefaultOptions("lysenkov2012");
  GB_EXPECT_ERROR(o.SetFromText("max_cost", "1"), "lysenkov2012.max_cost", "unknown option",
                  "max_cost_px");
  GB_EXPECT_ERROR(o.SetFromText("min_iou_gain", "1.5"), "lysenkov2012.min_iou_gain", "[0, 1]");
  GB_EXPECT_ERROR(o.SetFromText("num_yaws", "2.5"), "lysenkov2012.num_yaws", "whole");
  GB_EXPECT_ERROR(o.SetFromText("num_tilts", "0"), "lysenkov2012.num_tilts");
  GB_EXPECT_ERROR(o.SetFromText("refine", "0.5"), "lysenkov2012.refine", "true or false");
  GB_EXPECT_ERROR(o.SetFromText("max_cost_px", "6x"), "max_cost_px", "expected a number");
  GB_EXPECT_ERROR(o.Set("refine", 1.0), "lysenkov2012.refine", "true or false");
  GB_EXPECT_ERROR(o.Get("nope"), "lysenkov2012.nope");
  // A whole double is an int; an int is a double.
  o.Set("num_yaws", 20.0);
  o.Set("max_cost_px", std::int64_t{7});
  EXPECT_EQ(o.GetInt("num_yaws"), 20);
  EXPECT_EQ(o.GetDouble("max_cost_px"), 7.0);
}

TEST(MethodOptions, TheVariantRowsAndTheUsersValuesReachTheEstimatorsFields) {
  const Registry& registry = Registry::Default();
  MethodOptions o = registry.DefaultOptions("lysenkov2012/no-grabcut");
  EXPECT_FALSE(o.GetBool("use_grabcut"));
  o.Set("num_yaws", std::int64_t{20});
  o.Set("max_cost_px", 7.5);
  o.Set("splat_radius_factor", 0.5);
  o.Set("point_closing_radius_px", std::int64_t{10});
  const auto estimator = registry.Create("lysenkov2012/no-grabcut", o);
  const auto& lysenkov = dynamic_cast<const Lysenkov2012Estimator&>(*estimator);
  EXPECT_FALSE(lysenkov.options().segmentation.use_grabcut);
  EXPECT_EQ(lysenkov.options().training.num_yaws, 20);
  EXPECT_EQ(lysenkov.options().training.splat_radius_factor, 0.5);
  EXPECT_EQ(lysenkov.options().training.silhouette.point_closing_radius_px, 10);
  EXPECT_EQ(lysenkov.options().refinement.silhouette.point_closing_radius_px, 10);
  EXPECT_EQ(lysenkov.options().max_cost_px, 7.5);
  EXPECT_FALSE(lysenkov.options().use_oracle_mask);
  EXPECT_TRUE(
      dynamic_cast<const Lysenkov2012Estimator&>(*registry.Create("lysenkov2012/oracle-mask"))
          .options()
          .use_oracle_mask);
  // Options of another method are refused.
  MethodOptions other("toy", {});
  GB_EXPECT_ERROR(registry.Create("lysenkov2012", other), "lysenkov2012", "toy");
}

// A method defined here, in the test alone: it returns one estimate per image, at a distance set
// by its option, so that the test can tell its option reached it.
struct ToyOptions {
  double z_m = 1.0;
  bool every = true;
};
class ToyEstimator final : public PoseEstimator {
 public:
  ToyEstimator(std::string name, ToyOptions o) : name_(std::move(name)), options_(o) {}
  std::string_view Name() const override { return name_; }
  void Train(const TrainingData& data) override { obj_id_ = data.models.at(0).id; }
  EstimationResult Estimate(const datasets::Observation& obs, const OracleInputs&) const override {
    EstimationResult r;
    datasets::Estimate e;
    e.scene_id = obs.scene_id;
    e.im_id = obs.im_id;
    e.obj_id = obj_id_;
    e.cam_from_obj.translation = Eigen::Vector3d(0, 0, options_.z_m);
    r.estimates.push_back(e);
    r.status = EstimationStatus::kOk;
    return r;
  }

 private:
  std::string name_;
  ToyOptions options_;
  int obj_id_ = 0;
};

MethodEntry ToyMethod(std::string name) {
  static const OptionBinder<ToyOptions> binder = [] {
    OptionBinder<ToyOptions> b;
    b.Double("z_m", 0.1, 10.0, "distance of the estimate, m", [](ToyOptions& o) -> double& {
       return o.z_m;
     }).Bool("every", "an estimate in every image", [](ToyOptions& o) -> bool& { return o.every; });
    return b;
  }();
  MethodEntry m;
  m.info = {name, "", "a toy method of the registry test", MethodNeeds{}};
  m.options = binder.Specs(ToyOptions{});
  m.variants = {{"", "the toy", {}, {}}, {"far", "the toy at 3 m", {{"z_m", 3.0}}, {}}};
  m.factory = [](const EstimatorConfig& c) -> std::unique_ptr<PoseEstimator> {
    ToyOptions o;
    binder.Apply(c.options, &o);
    return std::make_unique<ToyEstimator>(c.variant, o);
  };
  return m;
}

TEST(Registry, AMethodRegisteredByTheTestRunsAndMalformedEntriesAreRefused) {
  Registry registry;  // a registry of its own: the process's default stays as built
  registry.Register(ToyMethod("toy"));
  const auto far = registry.Create("toy/far");
  far->Train({{datasets::ObjectModel{.id = 7}}, {}, {}});
  const EstimationResult r = far->Estimate(datasets::Observation{});
  ASSERT_EQ(r.estimates.size(), 1u);
  EXPECT_EQ(r.estimates[0].obj_id, 7);
  EXPECT_EQ(r.estimates[0].cam_from_obj.translation.z(), 3.0);

  GB_EXPECT_ERROR(registry.Register(ToyMethod("toy")), "method toy", "already");
  GB_EXPECT_ERROR(registry.Register(ToyMethod("bad name")), "letters");
  MethodEntry oracle = ToyMethod("toy2");
  oracle.variants.push_back({"cheat", "reads the masks", {}, OracleNeeds{.masks = true}});
  GB_EXPECT_ERROR(registry.Register(oracle), "toy2/cheat", "oracle");
  MethodEntry unknown = ToyMethod("toy3");
  unknown.variants.push_back({"x", "sets what is not there", {{"nope", 1.0}}, {}});
  GB_EXPECT_ERROR(registry.Register(unknown), "toy3.nope");
  MethodEntry range = ToyMethod("toy4");
  range.variants.push_back({"x", "out of range", {{"z_m", 100.0}}, {}});
  GB_EXPECT_ERROR(registry.Register(range), "toy4.z_m", "[0.1, 10]");
  // A row may be a path of names (an ablation of a row), found by its full name; empty parts are
  // refused.
  MethodEntry path = ToyMethod("toy5");
  path.variants.push_back({"far/nearer", "an ablation of far", {{"z_m", 2.0}}, {}});
  registry.Register(path);
  EXPECT_EQ(registry.Variant("toy5/far/nearer").name, "toy5/far/nearer");
  EXPECT_EQ(registry.DefaultOptions("toy5/far/nearer").GetDouble("z_m"), 2.0);
  for (const char* bad : {"far//x", "/far", "far/", "far/x y"}) {
    MethodEntry m = ToyMethod(std::string("toy6"));
    m.variants.push_back({bad, "malformed", {}, {}});
    GB_EXPECT_ERROR(registry.Register(m), "row name", bad);
  }
}

}  // namespace
}  // namespace glassbench::engine

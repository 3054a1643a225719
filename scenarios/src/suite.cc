#include "glassbench/scenarios/suite.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <variant>

#include <nlohmann/json.hpp>

#include "external_method.h"
#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/reports/references.h"
#include "glassbench/reports/report_writers.h"
#include "glassbench/reports/standard_report.h"
#include "glassbench/scenarios/scene_yaml.h"
#include "yaml_map.h"

namespace glassbench::scenarios {
namespace {

using yaml::Context;
using yaml::Map;
using yaml::Show;

// The keys of a scene entry that go to the scene description (docs/simulator.md); the entry's
// other keys (name, for_each_object, sweep, factors, seed) are the suite's.
const std::vector<std::string> kSceneKeys = {"objects",  "frames",           "table",  "background",
                                             "lighting", "placement",        "camera", "room",
                                             "clutter",  "ground_truth_bias"};

std::string LineOf(const Context& ctx, const YAML::Node& node) {
  std::string w = ctx.file();
  if (node.Mark().line >= 0) w += ":" + std::to_string(node.Mark().line + 1);
  return w;
}

std::vector<std::string> FormatNames(const std::vector<reports::ReportFormat>& formats) {
  std::vector<std::string> names;
  for (const reports::ReportFormat f : formats) names.push_back(reports::ToString(f));
  return names;
}

std::vector<std::string> StringList(const Context& ctx, const YAML::Node& list,
                                    const std::string& key, bool allow_empty = false) {
  if (!list.IsSequence() || (!allow_empty && list.size() == 0)) {
    throw Error(ctx.Where(list, key), std::string("expected a ") +
                                          (allow_empty ? "" : "non-empty ") +
                                          "list of names (got " + Show(list) + ")");
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar()) {
      throw Error(ctx.Where(list[i], key + "[" + std::to_string(i) + "]"),
                  "expected a name (got " + Show(list[i]) + ")");
    }
    out.push_back(list[i].Scalar());
  }
  return out;
}

// "0.8-1.0" for [0.8, 1.0], the text of a scalar: the factor value a sweep value stands for.
std::string FactorText(const YAML::Node& value) {
  if (value.IsScalar()) return value.Scalar();
  std::string out;
  if (value.IsSequence()) {
    for (std::size_t i = 0; i < value.size(); ++i) out += (i ? "-" : "") + FactorText(value[i]);
  }
  return out;
}

bool ValidLabel(const std::string& label) {
  // Not "." or "..": a label names folders of the run (OUT/external/LABEL, OUT/estimates/LABEL).
  return yaml::IsSimpleName(label, true) && label.front() != '.' && label.front() != '-';
}

struct Expansion {
  YAML::Node node;  // the scene description's map
  std::string name_suffix;
  std::map<std::string, std::string> factors;
  int seed_index = 0;  // the for_each_object index: a sweep keeps it (same viewpoints)
};

// The scene entries of a list (`scenes`, or a learn entry's `scenes`: `list_key` names it in
// messages), expanded by for_each_object and sweep, appended to *out (scene ids 1, 2, ... of out).
void ParseSceneList(const Context& ctx, const YAML::Node& list, const std::string& list_where,
                    const std::string& list_key, const YAML::Node& suite_sensor, const Suite* suite,
                    std::vector<SuiteScene>* out) {
  if (!list.IsSequence() || list.size() == 0)
    throw Error(list_where, "expected a non-empty list of scenes (got " + Show(list) + ")");
  std::set<std::string> extra;  // the models from files
  for (const datasets::ObjectModel& m : suite->user_models) extra.insert(m.name);
  std::set<std::string> names;
  // Scenes without a seed of their own take the suite's seed + 0, 1, 2, ... in file order (one
  // number per for_each_object object; the values of a sweep share their scene's seed, so that
  // they differ in the swept factor only).
  std::uint64_t seed_offset = 0;
  // Every node made here is first put into `pool`, which shares the document's memory. yaml-cpp
  // gives each new node a memory of its own and, when a document node is assigned into it, copies
  // the whole document's node set into that memory: one copy per scene made the expansion of n
  // scenes O(n^2) in time and memory (2000 sweep values: 14 s and 1.2 GB to validate). A node
  // pushed into the pool joins the document's memory instead (the small set is merged into the
  // large one), and later assignments between nodes of one memory copy nothing.
  YAML::Node pool(YAML::NodeType::Sequence);
  pool.push_back(list);
  const auto fresh = [&pool](YAML::NodeType::value type) {
    YAML::Node node(type);
    pool.push_back(node);
    return node;
  };
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = list_key + "[" + std::to_string(i) + "]";
    const YAML::Node entry = list[i];
    Map m(ctx, entry, path);
    const std::string name = m.String("name", "scene" + std::to_string(i + 1));
    if (!ValidLabel(name)) {
      throw Error(m.Where("name"), "use letters, digits, '-' and '.' only (got \"" + name + "\")");
    }
    if (!names.insert(name).second)
      throw Error(m.Where("name"), "name \"" + name + "\" is used twice");
    std::map<std::string, std::string> factors;
    if (m.Has("factors")) {
      Map f(ctx, m.Node("factors"), m.Key("factors"));
      const YAML::Node node = m.Node("factors");
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string key = it->first.as<std::string>();
        if (!it->second.IsScalar()) {
          throw Error(ctx.Where(it->second, m.Key("factors") + "." + key),
                      "expected a value (got " + Show(it->second) + ")");
        }
        factors[key] = it->second.Scalar();
        f.Node(key);
      }
      f.Finish();
    }
    std::optional<std::uint64_t> seed;
    if (m.Has("seed")) seed = m.Scalar<std::uint64_t>("seed", "a non-negative integer");

    // The scene description's map: the entry's scene keys (the nodes themselves, so that errors
    // keep their lines) and the suite's sensor.
    YAML::Node base = fresh(YAML::NodeType::Map);
    for (const std::string& k : kSceneKeys) {
      if (m.Has(k)) base[k] = m.Node(k);
    }
    // The suite's sensor, with the entry's `sensor` keys over it (its depth options; the camera
    // must stay the suite's, checked below).
    if (m.Has("sensor")) {
      const YAML::Node own = m.Node("sensor");
      if (!own.IsMap()) {
        throw Error(m.Where("sensor"), "expected a map of sensor keys (got " + Show(own) + ")");
      }
      // A new map of the original key and value nodes (they keep their lines for errors).
      YAML::Node merged = fresh(YAML::NodeType::Map);
      auto put = [&](const YAML::Node& from) {
        for (auto it = from.begin(); it != from.end(); ++it) {
          const std::string key = it->first.Scalar();
          for (auto old = merged.begin(); old != merged.end(); ++old) {
            if (old->first.Scalar() == key) {
              merged.remove(old->first);
              break;
            }
          }
          merged.force_insert(it->first, it->second);
        }
      };
      if (suite_sensor.IsDefined() && suite_sensor.IsMap()) put(suite_sensor);
      put(own);
      base["sensor"] = merged;
    } else if (suite_sensor.IsDefined() && !suite_sensor.IsNull()) {
      base["sensor"] = suite_sensor;
    }
    std::vector<Expansion> expansions;
    if (m.Has("for_each_object")) {
      if (base["objects"].IsDefined()) {
        throw Error(m.Where("for_each_object"),
                    "give either objects (all in every frame) or for_each_object (one scene "
                    "each), not both");
      }
      const YAML::Node objects = m.Node("for_each_object");
      std::vector<std::string> each = StringList(ctx, objects, m.Key("for_each_object"));
      for (std::size_t k = 0; k < each.size(); ++k) {
        each[k] = yaml::ObjectName(ctx, objects[k],
                                   m.Key("for_each_object") + "[" + std::to_string(k) + "]", extra);
      }
      for (std::size_t k = 0; k < each.size(); ++k) {
        YAML::Node node = fresh(YAML::NodeType::Map);
        for (auto it = base.begin(); it != base.end(); ++it) node[it->first.Scalar()] = it->second;
        YAML::Node one = fresh(YAML::NodeType::Sequence);
        one.push_back(objects[k]);
        node["objects"] = one;
        Expansion e{node, "/" + each[k], factors, static_cast<int>(k)};
        e.factors["object"] = each[k];
        expansions.push_back(std::move(e));
      }
    } else if (base["objects"].IsDefined()) {
      expansions.push_back({base, "", factors, 0});
    } else {
      throw Error(ctx.Where(entry, path + ".objects"),
                  "missing (give objects: [...] or for_each_object: [...])");
    }
    std::vector<sim::SceneDescription> descriptions;
    for (const Expansion& e : expansions)
      descriptions.push_back(yaml::ParseSceneMap(ctx, e.node, path, nullptr, &extra));
    if (m.Has("sweep")) {
      // Each value changes a copy of every description so far: the value's node is parsed as
      // {HEAD: {TAIL: value}} over it, so its errors name the value's line.
      Map s(ctx, m.Node("sweep"), m.Key("sweep"));
      const std::string key = s.String("key", "");
      if (key.empty()) throw Error(s.Where("key"), "missing (e.g. camera.distance)");
      const std::string factor = s.String("factor", key);
      const YAML::Node key_node = s.Node("key");
      const std::string key_where = ctx.file() + ":" + std::to_string(key_node.Mark().line + 1);
      const YAML::Node values = s.Node("values");
      if (!values.IsSequence() || values.size() == 0) {
        throw Error(s.Where("values"),
                    "expected a non-empty list of values (got " + Show(values) + ")");
      }
      s.Finish();
      const auto dot = key.find('.');
      if (dot == std::string::npos || (std::find(kSceneKeys.begin(), kSceneKeys.end(),
                                                 key.substr(0, dot)) == kSceneKeys.end() &&
                                       key.substr(0, dot) != "sensor")) {
        throw Error(s.Where("key"),
                    "expected SECTION.KEY with SECTION one of table, background, lighting, "
                    "placement, camera, sensor (got \"" +
                        key + "\")");
      }
      if (out->size() + expansions.size() * values.size() > kMaxSuiteScenes) {
        throw Error(s.Where("values"),
                    std::to_string(expansions.size()) + " scenes x " +
                        std::to_string(values.size()) + " values would take the suite past " +
                        std::to_string(kMaxSuiteScenes) + " scenes, the limit for one suite");
      }
      std::vector<Expansion> swept_expansions;
      std::vector<sim::SceneDescription> swept;
      for (std::size_t e = 0; e < expansions.size(); ++e) {
        for (std::size_t k = 0; k < values.size(); ++k) {
          YAML::Node inner = fresh(YAML::NodeType::Map);
          inner[key.substr(dot + 1)] = values[k];
          YAML::Node outer = fresh(YAML::NodeType::Map);
          outer[key.substr(0, dot)] = inner;
          try {
            swept.push_back(yaml::ParseSceneMap(ctx, outer, path, &descriptions[e], &extra));
          } catch (const Error& err) {
            // The key nodes made here have no line: name the sweep's `key` line instead.
            const std::string file = ctx.file() + ": ";
            if (err.where().rfind(file, 0) != 0) throw;
            throw Error(key_where + ": " + err.where().substr(file.size()), err.message());
          }
          Expansion x{outer, expansions[e].name_suffix + "/" + FactorText(values[k]),
                      expansions[e].factors, expansions[e].seed_index};
          x.factors[factor] = FactorText(values[k]);
          swept_expansions.push_back(std::move(x));
        }
      }
      expansions = std::move(swept_expansions);
      descriptions = std::move(swept);
    }
    m.Finish();
    if (out->size() + expansions.size() > kMaxSuiteScenes) {
      throw Error(LineOf(ctx, entry), "the suite would have more than " +
                                          std::to_string(kMaxSuiteScenes) +
                                          " scenes, the limit for one suite");
    }
    for (std::size_t k = 0; k < expansions.size(); ++k) {
      SuiteScene scene;
      scene.scene_id = static_cast<int>(out->size()) + 1;
      scene.name = name + expansions[k].name_suffix;
      scene.where = LineOf(ctx, entry);
      scene.description = descriptions[k];
      scene.description.name = scene.name;
      const auto index = static_cast<std::uint64_t>(expansions[k].seed_index);
      scene.description.seed = seed ? *seed + index : suite->seed + seed_offset + index;
      scene.factors = expansions[k].factors;
      out->push_back(std::move(scene));
    }
    if (!seed) seed_offset += static_cast<std::uint64_t>(expansions.back().seed_index) + 1;
  }
  // One camera.json for the dataset: a scene's `sensor` or a sweep of sensor keys may change the
  // depth options, not the camera nor the depth PNGs' scale (z_max beyond 6.5 m makes it 1 mm).
  const datasets::BopCamera first = DatasetCameraOf(out->front().description);
  for (const SuiteScene& s : *out) {
    const datasets::BopCamera camera = DatasetCameraOf(s.description);
    if (!(camera.intrinsics == first.intrinsics)) {
      throw Error(s.where + ": scenes", "scene \"" + s.name + "\" has another camera than \"" +
                                            out->front().name +
                                            "\" (a suite is one dataset with one camera)");
    }
    if (camera.depth_scale != first.depth_scale) {
      throw Error(s.where + ": scenes",
                  "scene \"" + s.name + "\" needs another depth scale than \"" + out->front().name +
                      "\" (sensor.z_max on both sides of 6.5 m; a suite is one dataset with one "
                      "camera.json)");
    }
  }
}

void ParseScenes(const Context& ctx, Map& top, const YAML::Node& suite_sensor, Suite* suite) {
  if (!top.Has("scenes")) top.ThrowMissing("scenes", "a list of scene entries");
  ParseSceneList(ctx, top.Node("scenes"), top.Where("scenes"), "scenes", suite_sensor, suite,
                 &suite->scenes);
}

// `learn:` (docs/suites.md, "Learning stages"): entries {name, method, scenes}, each rendered into
// a dataset of its own and given to the method's learner before anything is estimated.
void ParseLearn(const Context& ctx, Map& top, const YAML::Node& suite_sensor, Suite* suite) {
  if (!top.Has("learn")) return;
  const YAML::Node list = top.Node("learn");
  if (!list.IsSequence() || list.size() == 0)
    throw Error(top.Where("learn"),
                "expected a non-empty list of learn entries (got " + Show(list) + ")");
  const engine::Registry& registry = engine::Registry::Default();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "learn[" + std::to_string(i) + "]";
    Map m(ctx, list[i], path);
    SuiteLearn learn;
    learn.where = LineOf(ctx, list[i]);
    learn.name = m.String("name", "");
    if (learn.name.empty() || !ValidLabel(learn.name))
      throw Error(ctx.Where(list[i], path + ".name"),
                  "expected a name of letters, digits, '-' and '.' (got \"" + learn.name + "\")");
    for (const SuiteLearn& other : suite->learn) {
      if (other.name == learn.name)
        throw Error(m.Where("name"), "name \"" + learn.name + "\" is used twice");
    }
    if (!m.Has("method")) throw Error(ctx.Where(list[i], path + ".method"), "missing");
    learn.method = m.String("method", "");
    try {
      if (!registry.Method(learn.method).learner) {
        throw Error("method " + learn.method,
                    "has no learning stage (only methods that learn in advance may be named)");
      }
    } catch (const Error& e) {
      throw Error(m.Where("method"), e.what());
    }
    if (!m.Has("scenes")) throw Error(ctx.Where(list[i], path + ".scenes"), "missing");
    ParseSceneList(ctx, m.Node("scenes"), m.Where("scenes"), path + ".scenes", suite_sensor, suite,
                   &learn.scenes);
    m.Finish();
    suite->learn.push_back(std::move(learn));
  }
}

// A variant option "{learn:NAME}" must name a learn entry.
void CheckLearnReferences(const Suite& suite) {
  for (const SuiteVariant& v : suite.variants) {
    for (const engine::OptionSpec& o : v.options.specs()) {
      if (o.type != engine::OptionType::kPath) continue;
      const std::string& value = v.options.GetString(o.name);
      if (value.rfind("{learn:", 0) != 0) continue;
      const std::string name = value.substr(7, value.size() - 8);
      const bool known =
          value.back() == '}' && std::any_of(suite.learn.begin(), suite.learn.end(),
                                             [&](const SuiteLearn& l) { return l.name == name; });
      if (!known)
        throw Error(v.where, v.name + "." + o.name + ": \"" + value +
                                 "\" names no entry of the suite's learn: list");
    }
  }
}

void ParseVariants(const Context& ctx, Map& top, Suite* suite) {
  if (!top.Has("variants")) top.ThrowMissing("variants", "a list of variant names or entries");
  const YAML::Node list = top.Node("variants");
  if (!list.IsSequence() || list.size() == 0) {
    throw Error(top.Where("variants"),
                "expected a non-empty list of variants (got " + Show(list) + ")");
  }
  const engine::Registry& registry = engine::Registry::Default();
  std::set<std::string> labels;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "variants[" + std::to_string(i) + "]";
    SuiteVariant v;
    v.where = LineOf(ctx, list[i]);
    std::string name_where = ctx.Where(list[i], path);
    std::optional<Map> m;
    if (list[i].IsScalar()) {
      v.name = list[i].Scalar();
    } else {
      m.emplace(ctx, list[i], path);
      if (!m->Has("name")) throw Error(ctx.Where(list[i], path + ".name"), "missing");
      v.name = m->String("name", "");
      name_where = m->Where("name");
    }
    if (m && m->Has("command")) {
      // An external method: a program of the user's, not a registered variant.
      const YAML::Node command = m->Node("command");
      if (!command.IsSequence()) {
        throw Error(m->Where("command"),
                    "expected a list [program, arguments...] (got " + Show(command) + ")");
      }
      for (std::size_t a = 0; a < command.size(); ++a) {
        if (!command[a].IsScalar()) {
          throw Error(ctx.Where(command[a], m->Key("command") + "[" + std::to_string(a) + "]"),
                      "expected text (got " + Show(command[a]) + ")");
        }
        v.command.push_back(command[a].Scalar());
      }
      CheckExternalCommand(v.command, m->Where("command"));
      v.timeout_s = m->Number("timeout_s", 0.001, 1e7, v.timeout_s);
      if (m->Has("options")) {
        throw Error(m->Where("options"),
                    "an external method takes no options (give them in "
                    "its command)");
      }
      if (!ValidLabel(v.name)) {
        throw Error(
            name_where,
            "an external method's name is letters, digits, '-' and '.' (got \"" + v.name + "\")");
      }
    } else {
      try {
        v.options = registry.DefaultOptions(v.name);
      } catch (const Error& e) {
        throw Error(name_where, e.message());
      }
    }
    // BOP's results file names are METHOD_DATASET-SPLIT: a method name holds no '_' (nor '/').
    v.label = v.name;
    std::replace(v.label.begin(), v.label.end(), '/', '-');
    std::replace(v.label.begin(), v.label.end(), '_', '-');
    if (suite->every_model && !v.external()) {
      if (!v.options.Has("report_every_model")) {
        throw Error(name_where, "estimate.every_model is set, but " + v.options.method() +
                                    " has no report_every_model option");
      }
      v.options.Set("report_every_model", true);
    }
    if (m) {
      v.label = m->String("label", v.label);
      if (!ValidLabel(v.label)) {
        throw Error(m->Where("label"),
                    "use letters, digits, '-' and '.' only: it names the results file (got \"" +
                        v.label + "\")");
      }
      if (m->Has("options")) {
        const YAML::Node options = m->Node("options");
        Map o(ctx, options, m->Key("options"));
        for (auto it = options.begin(); it != options.end(); ++it) {
          const std::string key = it->first.as<std::string>();
          const std::string where = o.Where(key);
          const YAML::Node n = o.Node(key);
          if (!n.IsScalar()) throw Error(where, "expected a value (got " + Show(n) + ")");
          try {
            v.options.SetFromText(key, n.Scalar());
          } catch (const Error& e) {
            throw Error(where, e.message());
          }
        }
        o.Finish();
      }
      m->Finish();
    }
    if (!ValidLabel(v.label)) {
      throw Error(m && m->Has("label") ? m->Where("label") : name_where,
                  "a label is letters, digits, '-' and '.', starting with a letter or digit: it "
                  "names the results file (got \"" +
                      v.label + "\")");
    }
    if (!v.external()) {
      // The method's own rules across options (IsValid) before anything is rendered.
      try {
        registry.Create(v.name, v.options);
      } catch (const Error& e) {
        throw Error((m && m->Has("options") ? m->Where("options") : name_where), e.what());
      }
    }
    if (!labels.insert(v.label).second) {
      throw Error(name_where,
                  "label \"" + v.label + "\" is used twice (give the entries distinct `label`s)");
    }
    suite->variants.push_back(std::move(v));
  }
}

void ParseReports(const Context& ctx, Map& top, Suite* suite) {
  suite->report.title = suite->name;
  if (!top.Has("reports")) return;
  Map m(ctx, top.Node("reports"), "reports");
  suite->report.title = m.String("title", suite->report.title);
  if (m.Has("formats")) {
    const std::vector<std::string> names = StringList(ctx, m.Node("formats"), "reports.formats");
    suite->report.formats.clear();
    for (std::size_t i = 0; i < names.size(); ++i) {
      try {
        suite->report.formats.push_back(reports::ParseReportFormat(names[i]));
      } catch (const Error& e) {
        throw Error(ctx.Where(m.Node("formats")[i], "reports.formats[" + std::to_string(i) + "]"),
                    e.what());
      }
    }
  }
  if (m.Has("references")) {
    suite->report.references = StringList(ctx, m.Node("references"), "reports.references", true);
    for (std::size_t i = 0; i < suite->report.references.size(); ++i) {
      try {
        suite->report.reference_tables.push_back(
            reports::LoadReferenceTable(suite->report.references[i]));
      } catch (const Error& e) {
        throw Error(
            ctx.Where(m.Node("references")[i], "reports.references[" + std::to_string(i) + "]"),
            e.what());
      }
    }
  }
  suite->report.overlays = m.Integer("overlays", 0, 1000, suite->report.overlays);
  if (m.Has("sections")) {
    suite->report.sections = StringList(ctx, m.Node("sections"), "reports.sections");
    const auto& known = reports::StandardReportSections();
    for (std::size_t i = 0; i < suite->report.sections.size(); ++i) {
      if (std::find(known.begin(), known.end(), suite->report.sections[i]) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        throw Error(ctx.Where(m.Node("sections")[i], "reports.sections[" + std::to_string(i) + "]"),
                    "unknown section \"" + suite->report.sections[i] + "\" (known: " + list + ")");
      }
    }
  }
  m.Finish();
}

// An expectation's `where:` (scene factors -> values): every name must be a factor of the suite's
// scenes (for_each_object's `object`, a sweep's factor, an entry's `factors`), every value one of
// that factor's values there, and together they must select at least one scene.
std::map<std::string, std::string> ParseWhere(const Context& ctx, Map& m, const Suite& suite) {
  const YAML::Node node = m.Node("where");
  if (!node.IsMap()) {
    throw Error(m.Where("where"),
                "expected a map of scene factors to values, e.g. {grid_row: 0, grid_col: 1} (got " +
                    Show(node) + ")");
  }
  std::map<std::string, std::set<std::string>> known;
  for (const SuiteScene& s : suite.scenes)
    for (const auto& [name, value] : s.factors) known[name].insert(value);
  const auto list = [](const auto& names) {
    std::string text;
    for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
    return text.empty() ? std::string("none") : text;
  };
  if (node.size() == 0)
    throw Error(m.Where("where"), "give at least one factor (or leave out where)");
  Map f(ctx, node, m.Key("where"));
  std::map<std::string, std::string> factors;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    const std::string path = m.Key("where") + "." + key;
    if (!it->second.IsScalar())
      throw Error(ctx.Where(it->second, path), "expected a value (got " + Show(it->second) + ")");
    const auto factor = known.find(key);
    if (factor == known.end()) {
      std::vector<std::string> names;
      for (const auto& [name, values] : known) names.push_back(name);
      throw Error(ctx.Where(it->second, path), "no scene of this suite has the factor \"" + key +
                                                   "\" (factors: " + list(names) + ")");
    }
    const std::string value = it->second.Scalar();
    if (!factor->second.contains(value)) {
      throw Error(ctx.Where(it->second, path), "no scene has " + key + " \"" + value +
                                                   "\" (its values: " + list(factor->second) + ")");
    }
    factors[key] = value;
    f.Node(key);
  }
  f.Finish();
  const bool any = std::any_of(suite.scenes.begin(), suite.scenes.end(), [&](const SuiteScene& s) {
    return std::all_of(factors.begin(), factors.end(), [&](const auto& kv) {
      const auto it = s.factors.find(kv.first);
      return it != s.factors.end() && it->second == kv.second;
    });
  });
  if (!any) throw Error(m.Where("where"), "no scene has all of these factors together");
  return factors;
}

void ParseExpectations(const Context& ctx, Map& top, Suite* suite) {
  if (!top.Has("expectations")) return;
  const YAML::Node list = top.Node("expectations");
  if (!list.IsSequence())
    throw Error(top.Where("expectations"), "expected a list (got " + Show(list) + ")");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string path = "expectations[" + std::to_string(i) + "]";
    Map m(ctx, list[i], path);
    reports::Expectation e;
    e.where = LineOf(ctx, list[i]);
    if (!m.Has("variant")) throw Error(ctx.Where(list[i], path + ".variant"), "missing");
    e.method = m.String("variant", "");
    const bool known = std::any_of(suite->variants.begin(), suite->variants.end(),
                                   [&](const SuiteVariant& v) { return v.label == e.method; });
    if (!known) {
      std::string labels;
      for (const SuiteVariant& v : suite->variants)
        labels += (labels.empty() ? "" : ", ") + v.label;
      throw Error(m.Where("variant"), "no variant labelled \"" + e.method +
                                          "\" in this suite (labels: " + labels + ")");
    }
    if (!m.Has("metric")) throw Error(ctx.Where(list[i], path + ".metric"), "missing");
    try {
      e.metric = reports::ParseSuiteMetric(m.String("metric", ""));
    } catch (const Error& err) {
      throw Error(m.Where("metric"), err.what());
    }
    const std::string per = m.String("per", "all");
    if (per != "all" && per != "object")
      throw Error(m.Where("per"), "expected \"all\" or \"object\" (got \"" + per + "\")");
    e.per_object = per == "object";
    if (m.Has("where")) e.factors = ParseWhere(ctx, m, *suite);
    if (e.per_object && reports::IsTimingMetric(e.metric)) {
      throw Error(m.Where("per"), std::string(reports::ToString(e.metric)) +
                                      " is given for \"all\" only (the time of an image is "
                                      "not split by object)");
    }
    // Rates, the AUC, BOP AR and mAP lie in [0, 1], errors and times are >= 0: a bound outside
    // can never hold (or always holds).
    const bool unit = reports::IsUnitIntervalMetric(e.metric);
    const double hi = unit ? 1.0 : 1e12;
    if (m.Has("at_least")) e.at_least = m.Number("at_least", 0.0, hi, 0.0);
    if (m.Has("at_most")) e.at_most = m.Number("at_most", 0.0, hi, 0.0);
    if (!e.at_least && !e.at_most)
      throw Error(ctx.Where(list[i], path), "give at_least or at_most (or both)");
    if (e.at_least && e.at_most && *e.at_least > *e.at_most) {
      throw Error(m.Where("at_most"), "is below at_least: the expectation can never hold");
    }
    m.Finish();
    suite->expectations.push_back(std::move(e));
  }
}

}  // namespace

namespace {

// Every variant runs on every scene: what a built-in variant reads must be there, said before
// anything is rendered (a depth-only scene has no RGB; training views need a train split).
void CheckVariantInputs(const Suite& suite) {
  for (const SuiteVariant& v : suite.variants) {
    if (v.external()) continue;  // its inputs are its own business
    const engine::MethodNeeds needs = engine::Registry::Default().Variant(v.name).needs;
    if (needs.rgb) {
      for (const SuiteScene& s : suite.scenes) {
        if (s.description.sensor.rgb) continue;
        throw Error(v.where, v.name + " reads RGB images, and scene " + s.name + " (" + s.where +
                                 ") has a depth-only sensor (sensor.rgb: false): give the RGB "
                                 "method a suite of its own");
      }
    }
    if (needs.training_views && !suite.train) {
      throw Error(v.where, v.name +
                               " learns from training views: give the suite a train: block "
                               "(docs/simulator.md, Splits and targets)");
    }
  }
}

}  // namespace

int Suite::TotalFrames() const {
  int n = 0;
  for (const SuiteScene& s : scenes) n += s.description.frames;
  return n;
}

std::vector<std::string> Suite::ObjectNames() const {
  std::vector<std::pair<int, std::string>> ids;
  for (const SuiteScene& s : scenes) {
    for (const std::string& object : s.description.ModelNames()) {
      const auto& library = datasets::ListLibraryObjects();
      const int id =
          1 + static_cast<int>(std::find_if(library.begin(), library.end(),
                                            [&](const auto& e) { return e.name == object; }) -
                               library.begin());  // obj_ids: 1 + the list index
      if (std::find(ids.begin(), ids.end(), std::pair(id, object)) == ids.end())
        ids.emplace_back(id, object);
    }
  }
  std::sort(ids.begin(), ids.end());
  std::vector<std::string> out;
  for (const auto& [id, object] : ids) out.push_back(object);
  return out;
}

Suite ParseSuiteYaml(const std::string& text, const std::filesystem::path& file_name) {
  const Context ctx(file_name.string());
  const YAML::Node root = yaml::LoadYaml(text, file_name.string());
  Suite suite;
  suite.file = file_name;
  Map top(ctx, root, "");
  if (!top.Has("suite")) top.ThrowMissing("suite", "the suite's name");
  suite.name = top.String("suite", "");
  suite.description = top.String("description", "");
  if (top.Has("seed")) suite.seed = top.Scalar<std::uint64_t>("seed", "a non-negative integer");
  if (top.Has("render")) {
    Map m(ctx, top.Node("render"), "render");
    suite.samples_per_pixel = m.Integer("samples_per_pixel", 1, 1024, suite.samples_per_pixel);
    suite.area_light_rays = m.Integer("area_light_rays", 0, 1024, suite.area_light_rays);
    suite.adaptive = m.Bool("adaptive", suite.adaptive);
    suite.adaptive_threshold = m.Number("adaptive_threshold", 0.0, 255.0, suite.adaptive_threshold);
    m.Finish();
  }
  if (top.Has("estimate")) {
    Map m(ctx, top.Node("estimate"), "estimate");
    if (m.Has("models")) {
      const YAML::Node models = m.Node("models");
      if (!(models.IsScalar() && models.Scalar() == "all"))
        suite.models = StringList(ctx, models, "estimate.models");
    }
    suite.every_model = m.Bool("every_model", suite.every_model);
    if (m.Has("captured_models")) {
      Map c(ctx, m.Node("captured_models"), "estimate.captured_models");
      sim::CaptureOptions o;
      o.voxel_size = 1e-3 * c.Number("voxel_size_mm", 0.2, 20.0, 1e3 * o.voxel_size);
      o.truncation_voxels = c.Number("truncation_voxels", 1.0, 20.0, o.truncation_voxels);
      o.views = c.Integer("views", 3, 360, o.views);
      o.elevation_deg = c.Number("elevation_deg", 0.0, 85.0, o.elevation_deg);
      o.distance = c.Number("distance_m", 0.11, 5.0, o.distance);
      o.scale_error = c.Number("scale_error", -0.49, 0.49, o.scale_error);
      if (c.Has("base")) {
        const std::string base = c.String("base", "open");
        try {
          o.base = sim::ParseCaptureBase(base);
        } catch (const Error&) {
          throw Error(c.Where("base"),
                      "unknown base \"" + base + "\" (known: open, closed, stand)");
        }
      }
      o.stand_margin = 1e-3 * c.Number("stand_margin_mm", 0.0, 200.0, 1e3 * o.stand_margin);
      o.stand_depth = 1e-3 * c.Number("stand_depth_mm", 0.0, 200.0, 1e3 * o.stand_depth);
      o.points = c.Integer("points", 0, 1000000, o.points);
      o.seed = suite.seed;
      c.Finish();
      suite.capture = o;
    }
    m.Finish();
  }
  if (top.Has("models")) {
    yaml::ParseModelFiles(ctx, top.Node("models"), "models", file_name.parent_path(),
                          kFirstFileModelId, &suite.user_models, &suite.user_model_files);
  }
  const YAML::Node sensor = top.Has("sensor") ? top.Node("sensor") : YAML::Node();
  ParseScenes(ctx, top, sensor, &suite);
  ParseLearn(ctx, top, sensor, &suite);
  // estimate.models must name objects of the suite's scenes (they are the dataset's models).
  const std::vector<std::string> objects = suite.ObjectNames();
  for (std::size_t i = 0; i < suite.models.size(); ++i) {
    if (std::find(objects.begin(), objects.end(), suite.models[i]) == objects.end()) {
      std::string names;
      for (const std::string& o : objects) names += (names.empty() ? "" : ", ") + o;
      throw Error(
          ctx.Where(top.Node("estimate")["models"][i],
                    "estimate.models[" + std::to_string(i) + "]"),
          "\"" + suite.models[i] + "\" is in none of the suite's scenes (objects: " + names + ")");
    }
  }
  if (top.Has("train")) {
    suite.train =
        yaml::ParseTrainingViews(ctx, top.Node("train"), "train", sim::TrainingViewGrid{});
    for (const std::string& name : objects) {
      const auto holds =
          std::find_if(suite.scenes.begin(), suite.scenes.end(), [&](const SuiteScene& s) {
            const std::vector<std::string> names = s.description.ModelNames();
            return std::find(names.begin(), names.end(), name) != names.end();
          });
      sim::SceneDescription base = holds->description;
      base.train = suite.train;
      SuiteScene scene;
      scene.description = sim::TrainingSceneOf(base, name);
      scene.scene_id = SceneModels({name}, &suite.user_models).front().id;
      scene.name = "train/" + name;
      scene.where = holds->where;
      suite.train_scenes.push_back(std::move(scene));
    }
  }
  ParseVariants(ctx, top, &suite);
  CheckLearnReferences(suite);
  CheckVariantInputs(suite);
  ParseReports(ctx, top, &suite);
  ParseExpectations(ctx, top, &suite);
  top.Finish();
  return suite;
}

Suite LoadSuiteFile(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw Error(path.string(), "no such suite file");
  return ParseSuiteYaml(datasets::ReadFileToString(path), path);
}

bool IsSuiteFile(const std::filesystem::path& path) {
  const YAML::Node root = yaml::LoadYaml(datasets::ReadFileToString(path), path.string());
  return root.IsMap() && root["suite"].IsDefined();
}

std::string SuiteToJson(const Suite& suite) {
  using J = nlohmann::ordered_json;
  J j;
  j["suite"] = suite.name;
  j["description"] = suite.description;
  j["seed"] = suite.seed;
  j["render"] = {{"samples_per_pixel", suite.samples_per_pixel},
                 {"area_light_rays", suite.area_light_rays},
                 {"adaptive", suite.adaptive},
                 {"adaptive_threshold", suite.adaptive_threshold}};
  j["estimate"] = {{"models", suite.models}, {"every_model", suite.every_model}};
  if (suite.capture) {
    const sim::CaptureOptions& c = *suite.capture;
    j["estimate"]["captured_models"] = {{"voxel_size_m", c.voxel_size},
                                        {"truncation_voxels", c.truncation_voxels},
                                        {"views", c.views},
                                        {"elevation_deg", c.elevation_deg},
                                        {"distance_m", c.distance},
                                        {"scale_error", c.scale_error},
                                        {"base", std::string(sim::ToString(c.base))},
                                        {"stand_margin_m", c.stand_margin},
                                        {"stand_depth_m", c.stand_depth},
                                        {"points", c.points},
                                        {"seed", c.seed}};
  }
  J files = J::array();
  for (std::size_t i = 0; i < suite.user_models.size(); ++i) {
    files.push_back({{"name", suite.user_models[i].name},
                     {"obj_id", suite.user_models[i].id},
                     {"file", suite.user_model_files[i].string()}});
  }
  j["models"] = files;
  if (suite.train) {
    J train = J::array();
    for (const SuiteScene& s : suite.train_scenes)
      train.push_back(
          {{"scene_id", s.scene_id}, {"name", s.name}, {"frames", s.description.frames}});
    j["train"] = train;
  }
  if (!suite.learn.empty()) {
    J learn = J::array();
    for (const SuiteLearn& l : suite.learn) {
      J scenes = J::array();
      for (const SuiteScene& s : l.scenes)
        scenes.push_back({{"scene_id", s.scene_id},
                          {"name", s.name},
                          {"frames", s.description.frames},
                          {"seed", s.description.seed}});
      learn.push_back({{"name", l.name}, {"method", l.method}, {"scenes", scenes}});
    }
    j["learn"] = learn;
  }
  J scenes = J::array();
  for (const SuiteScene& s : suite.scenes) {
    scenes.push_back({{"scene_id", s.scene_id},
                      {"name", s.name},
                      {"factors", s.factors},
                      {"frames", s.description.frames},
                      {"seed", s.description.seed}});
  }
  j["scenes"] = scenes;
  J variants = J::array();
  for (const SuiteVariant& v : suite.variants) {
    J options = J::object();
    for (const engine::OptionSpec& o : v.options.specs()) {
      std::visit([&](const auto& value) { options[o.name] = value; }, v.options.Get(o.name));
    }
    J entry = {{"name", v.name}, {"label", v.label}, {"options", options}};
    if (v.external()) {
      entry["command"] = v.command;
      entry["timeout_s"] = v.timeout_s;
    }
    variants.push_back(entry);
  }
  j["variants"] = variants;
  j["reports"] = {{"title", suite.report.title},
                  {"formats", FormatNames(suite.report.formats)},
                  {"references", suite.report.references},
                  {"overlays", suite.report.overlays},
                  {"sections", suite.report.sections}};
  J expectations = J::array();
  for (const reports::Expectation& e : suite.expectations)
    expectations.push_back(reports::Describe(e));
  j["expectations"] = expectations;
  return j.dump(2);
}

}  // namespace glassbench::scenarios

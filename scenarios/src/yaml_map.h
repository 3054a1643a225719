#pragma once
// Checked reading of YAML maps for the scenarios module's files (scene files, suite files): every
// read marks its key, Finish() rejects the unread ones, and every error names the file, the line
// (1-based) and the key path, e.g. "suite.yaml:7: scenes[0].camera.distance: ...". Private to
// scenarios/src.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "glassbench/datasets/error.h"
#include "glassbench/datasets/object_model.h"
#include "glassbench/simulator/sampler.h"
#include "glassbench/simulator/scene.h"

namespace glassbench::scenarios::yaml {

// Levenshtein distance of two short keys.
inline std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Where a node is: "FILE:LINE: key.path" (yaml-cpp marks are 0-based, messages 1-based).
class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}
  std::string Where(const YAML::Node& node, const std::string& key) const {
    std::string w = file_;
    if (node.IsDefined() && node.Mark().line >= 0) {
      w += ':';
      w += std::to_string(node.Mark().line + 1);
    }
    w += ": ";
    w += key;
    return w;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

inline std::string Show(const YAML::Node& node) {
  if (node.IsScalar()) return "\"" + node.Scalar() + "\"";
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a map";
  return "null";
}

// A mapping whose keys are all checked: Get* marks a key as read; Finish() rejects the others.
class Map {
 public:
  Map(const Context& ctx, const YAML::Node& node, std::string path)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (!node.IsMap())
      throw Error(ctx.Where(node, path_.empty() ? "(top)" : path_),
                  "expected a map (got " + Show(node) + ")");
    // yaml-cpp keeps both of a repeated key and reads the first: a likely slip, an error here.
    std::vector<std::pair<std::string, int>> seen;  // key, 1-based line
    for (auto it = node.begin(); it != node.end(); ++it) {
      // A list or map as a key ({a: 1}: 2, [a, b]: 3) is valid YAML that no glassbench file has;
      // yaml-cpp's key lookups would fail on it with a bare "bad conversion".
      if (!it->first.IsScalar())
        throw Error(ctx.Where(it->first, path_.empty() ? "(top)" : path_),
                    "a key must be a name (got " + Show(it->first) + " as a key)");
      const std::string key = it->first.Scalar();
      const auto first =
          std::find_if(seen.begin(), seen.end(), [&](const auto& k) { return k.first == key; });
      if (first != seen.end()) {
        throw Error(ctx.Where(it->first, Key(key)),
                    "given twice (first on line " + std::to_string(first->second) + ")");
      }
      seen.emplace_back(key, it->first.Mark().line + 1);
    }
  }
  ~Map() = default;

  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool Has(const std::string& key) {
    known_.insert(key);
    return node_[key].IsDefined() && !node_[key].IsNull();
  }
  YAML::Node Node(const std::string& key) {
    known_.insert(key);
    return node_[key];
  }
  std::string Where(const std::string& key) const { return ctx_.Where(node_[key], Key(key)); }

  template <typename T>
  T Scalar(const std::string& key, const char* type_name) {
    const YAML::Node n = Node(key);
    if (!n.IsScalar())
      throw Error(Where(key), std::string("expected ") + type_name + " (got " + Show(n) + ")");
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw Error(Where(key), std::string("expected ") + type_name + " (got " + Show(n) + ")");
    }
  }
  double Number(const std::string& key, double lo, double hi, double fallback) {
    if (!Has(key)) return fallback;
    const double v = Scalar<double>(key, "a number");
    if (!(v >= lo && v <= hi)) {
      std::ostringstream s;
      s << "must lie in [" << lo << ", " << hi << "] (got " << v << ")";
      throw Error(Where(key), s.str());
    }
    return v;
  }
  int Integer(const std::string& key, int lo, int hi, int fallback) {
    if (!Has(key)) return fallback;
    const int v = Scalar<int>(key, "an integer");
    if (v < lo || v > hi) {
      throw Error(Where(key), "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                                  "] (got " + std::to_string(v) + ")");
    }
    return v;
  }
  bool Bool(const std::string& key, bool fallback) {
    if (!Has(key)) return fallback;
    return Scalar<bool>(key, "true or false");
  }
  std::string String(const std::string& key, const std::string& fallback) {
    if (!Has(key)) return fallback;
    return Scalar<std::string>(key, "a string");
  }
  // A list of exactly `n` numbers, each in [lo, hi].
  std::vector<double> Numbers(const std::string& key, std::size_t n, double lo, double hi) {
    const YAML::Node list = Node(key);
    if (!list.IsSequence() || list.size() != n) {
      throw Error(Where(key),
                  "expected a list of " + std::to_string(n) + " numbers (got " + Show(list) + ")");
    }
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      double v = 0.0;
      try {
        v = list[i].as<double>();
      } catch (const YAML::Exception&) {
        throw Error(ctx_.Where(list[i], Key(key) + "[" + std::to_string(i) + "]"),
                    "expected a number (got " + Show(list[i]) + ")");
      }
      if (!(v >= lo && v <= hi)) {
        std::ostringstream s;
        s << "must lie in [" << lo << ", " << hi << "] (got " << v << ")";
        throw Error(ctx_.Where(list[i], Key(key) + "[" + std::to_string(i) + "]"), s.str());
      }
      out.push_back(v);
    }
    return out;
  }
  // The non-empty list at `key` ("expected a non-empty list of WHAT (got ...)" otherwise).
  YAML::Node List(const std::string& key, const std::string& what) {
    const YAML::Node list = Node(key);
    if (!list.IsSequence() || list.size() == 0) {
      throw Error(Where(key), "expected a non-empty list of " + what + " (got " + Show(list) + ")");
    }
    return list;
  }
  // [min, max] with lo <= min <= max <= hi.
  Eigen::Vector2d Range(const std::string& key, double lo, double hi,
                        const Eigen::Vector2d& fallback) {
    if (!Has(key)) return fallback;
    const std::vector<double> v = Numbers(key, 2, lo, hi);
    if (v[0] > v[1])
      throw Error(Where(key), "min must not exceed max (got [" + std::to_string(v[0]) + ", " +
                                  std::to_string(v[1]) + "])");
    return {v[0], v[1]};
  }
  // The error for a required `key` that is absent: "FILE: key: missing (what)", naming a key of
  // the map that looks like a misspelling of it (at most two edits away) with its line.
  [[noreturn]] void ThrowMissing(const std::string& key, const std::string& what) const {
    std::string message = "missing (" + what + ")";
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string other = it->first.Scalar();
      if (other != key && EditDistance(other, key) <= 2) {
        message += "; is '" + other + "' on line " + std::to_string(it->first.Mark().line + 1) +
                   " meant to be '" + key + "'?";
        break;
      }
    }
    throw Error(ctx_.file() + ": " + Key(key), message);
  }

  // Rejects keys nobody read (Mitsuba's rule: a key nobody reads is a typo).
  void Finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (!known_.count(key)) {
        std::string list;
        for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
        throw Error(ctx_.Where(it->first, Key(key)), "unknown key (known: " + list + ")");
      }
    }
  }

 private:
  const Context& ctx_;
  // Const: a non-const operator[] inserts the key it looks up, into nodes other files share.
  const YAML::Node node_;
  std::string path_;
  std::set<std::string> known_;
};

// Letters, digits and '-' (and '.' when `allow_dot`), not empty: names that end up in file and
// method names.
inline bool IsSimpleName(const std::string& text, bool allow_dot) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [&](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           (allow_dot && c == '.');
  });
}

// The object name `node` (at key path `key`) gives: a scalar naming a library object or one of
// `extra` (models from files); an Error listing the known names otherwise.
std::string ObjectName(const Context& ctx, const YAML::Node& node, const std::string& key,
                       const std::set<std::string>& extra);

// A list of models from files (docs/suites.md `models`), paths relative to `base_dir`, obj_ids
// first_id, first_id + 1, ...; appended to `models` (names must differ from the library's and
// from those already there) and `files`.
void ParseModelFiles(const Context& ctx, const YAML::Node& list, const std::string& path,
                     const std::filesystem::path& base_dir, int first_id,
                     std::vector<datasets::ObjectModel>* models,
                     std::vector<std::filesystem::path>* files);

// A `train:` block (sim::TrainingViewGrid) over `base`, in scene files and suites.
sim::TrainingViewGrid ParseTrainingViews(const Context& ctx, const YAML::Node& node,
                                         const std::string& key, sim::TrainingViewGrid base);

// A scene description from the map `node` whose key path is `path` ("" at the top of a scene file,
// "scenes[2]" in a suite): the keys of docs/simulator.md, each checked. With `base`, the keys of
// `node` change a copy of it (objects may then be left out); without, they change the defaults.
// `extra_objects`: names valid beside the library's (a suite's models from files). With
// `file_models` (scene files), a `models` key is read into it (ParseModelFiles, relative to the
// file's folder, obj_ids from 1000) and its names are valid objects; without, it is an unknown key.
sim::SceneDescription ParseSceneMap(const Context& ctx, const YAML::Node& node,
                                    const std::string& path, const sim::SceneDescription* base,
                                    const std::set<std::string>* extra_objects = nullptr,
                                    std::vector<datasets::ObjectModel>* file_models = nullptr);

// Parses YAML text; a syntax error becomes an Error naming the file and line.
YAML::Node LoadYaml(const std::string& text, const std::string& file_name);

}  // namespace glassbench::scenarios::yaml

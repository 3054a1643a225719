#pragma once
// The typed options of one estimation method (issue 14): a table of OptionSpecs (name, type,
// range, help, default) that a configuration language (YAML in scenarios/, the CLI) sets values
// through, and an OptionBinder that ties each spec to one field of the method's own options
// struct, so that a method declares its table once, next to its struct, and nothing outside the
// method's folder names its fields.
//
// Names: an option is named within its method ("max_cost_px"); its full name is
// "METHOD.NAME" ("lysenkov2012.max_cost_px"). MethodOptions::Set accepts both forms.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {

enum class OptionType { kBool, kInt, kDouble, kString, kPath };
std::string_view ToString(OptionType type);

// The value of one option: bool for kBool, int64 for kInt, double for kDouble, string for kString
// and kPath (a path is a string that names a file).
using OptionValue = std::variant<bool, std::int64_t, double, std::string>;

// The canonical text of a value, as `glassbench list options` prints it and content hashes use it
// ("true", "12", "0.1": a double as the shortest text that reads back to it, "a.yaml").
std::string OptionValueText(const OptionValue& value);

struct OptionSpec {
  std::string name;  // within the method, e.g. "max_cost_px": letters, digits, '_'
  OptionType type = OptionType::kDouble;
  double min = 0.0, max = 0.0;  // the closed valid range of kInt and kDouble; unused otherwise
  std::string help;             // one line: meaning and unit
  OptionValue default_value;    // the method's default (of the spec's type)
};

// The values of one method's options: every spec has a value (its default until set). Values are
// checked on the way in, so a MethodOptions always holds valid values of the right types.
class MethodOptions {
 public:
  MethodOptions() = default;
  MethodOptions(std::string method, std::vector<OptionSpec> specs);

  const std::string& method() const { return method_; }
  const std::vector<OptionSpec>& specs() const { return specs_; }
  bool Has(std::string_view name) const;  // name: "NAME" or "METHOD.NAME"

  // Sets one option. Throws Error with where = "METHOD.NAME" for an unknown name (listing the
  // method's options), a value of another type (an int is accepted for a double, a whole double
  // for an int), or a value outside [min, max].
  void Set(std::string_view name, const OptionValue& value);
  // Sets one option from text as a configuration file writes it: "true"/"false" for bools, a
  // number for ints and doubles, anything for strings and paths. Throws Error as Set, and for text
  // that is not of the option's type ("expected a whole number (got 2.5)").
  void SetFromText(std::string_view name, std::string_view text);

  const OptionValue& Get(std::string_view name) const;  // throws Error for an unknown name
  bool GetBool(std::string_view name) const;
  std::int64_t GetInt(std::string_view name) const;
  double GetDouble(std::string_view name) const;
  const std::string& GetString(std::string_view name) const;

  // "name=value;" for every option in table order: the identity of a configuration (hashes).
  std::string CanonicalText() const;

 private:
  const OptionSpec& Spec(std::string_view name) const;  // throws Error for an unknown name

  std::string method_;
  std::vector<OptionSpec> specs_;
  std::map<std::string, OptionValue, std::less<>> values_;
};

// The failure of a Ceres-style validator (`bool IsValid(std::string* error) const`): writes
// `message` ("field must ... (got value)") to *error when `error` is given, and returns false.
bool FailValidation(std::string* error, const std::string& message);
// Throws Error(what, message) when value.IsValid(&message) fails: the options a method is built
// with, the intrinsics of an observation ("NAME options", "NAME observation intrinsics").
template <typename T>
void RequireValid(const T& value, const std::string& what) {
  std::string error;
  if (!value.IsValid(&error)) throw Error(what, error);
}

// Ties OptionSpecs to the fields of a method's options struct T:
//
//   OptionBinder<MyOptions> b;
//   b.Double("max_cost_px", 0, 1000, "recognition threshold, px",
//            [](MyOptions& o) -> double& { return o.max_cost_px; });
//   std::vector<OptionSpec> specs = b.Specs(MyOptions{});   // defaults from the struct
//   MyOptions o; b.Apply(values, &o);                       // values -> fields
template <typename T>
class OptionBinder {
 public:
  OptionBinder& Bool(std::string name, std::string help, std::function<bool&(T&)> field) {
    entries_.push_back({{std::move(name), OptionType::kBool, 0.0, 1.0, std::move(help), false},
                        [field](T& o, const OptionValue& v) { field(o) = std::get<bool>(v); },
                        [field](T& o) -> OptionValue { return field(o); }});
    return *this;
  }
  OptionBinder& Int(std::string name, std::int64_t lo, std::int64_t hi, std::string help,
                    std::function<int&(T&)> field) {
    entries_.push_back(
        {{std::move(name), OptionType::kInt, static_cast<double>(lo), static_cast<double>(hi),
          std::move(help), std::int64_t{0}},
         [field](T& o, const OptionValue& v) {
           field(o) = static_cast<int>(std::get<std::int64_t>(v));
         },
         [field](T& o) -> OptionValue { return static_cast<std::int64_t>(field(o)); }});
    return *this;
  }
  OptionBinder& Double(std::string name, double lo, double hi, std::string help,
                       std::function<double&(T&)> field) {
    entries_.push_back({{std::move(name), OptionType::kDouble, lo, hi, std::move(help), 0.0},
                        [field](T& o, const OptionValue& v) { field(o) = std::get<double>(v); },
                        [field](T& o) -> OptionValue { return field(o); }});
    return *this;
  }
  // kString, or kPath with `path` true.
  OptionBinder& String(std::string name, std::string help, std::function<std::string&(T&)> field,
                       bool path = false) {
    entries_.push_back(
        {{std::move(name), path ? OptionType::kPath : OptionType::kString, 0.0, 0.0,
          std::move(help), std::string()},
         [field](T& o, const OptionValue& v) { field(o) = std::get<std::string>(v); },
         [field](T& o) -> OptionValue { return field(o); }});
    return *this;
  }

  // The specs, each with its default read from `defaults`.
  std::vector<OptionSpec> Specs(T defaults) const {
    std::vector<OptionSpec> specs;
    for (const Entry& e : entries_) {
      OptionSpec s = e.spec;
      s.default_value = e.get(defaults);
      specs.push_back(std::move(s));
    }
    return specs;
  }
  // Writes every bound option of `values` into `options`.
  void Apply(const MethodOptions& values, T* options) const {
    for (const Entry& e : entries_) e.set(*options, values.Get(e.spec.name));
  }

 private:
  struct Entry {
    OptionSpec spec;
    std::function<void(T&, const OptionValue&)> set;
    std::function<OptionValue(T&)> get;
  };
  std::vector<Entry> entries_;
};

}  // namespace glassbench::engine

#include "glassbench/engine/method_options.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {
namespace {

std::string_view Unqualified(std::string_view method, std::string_view name) {
  if (name.size() > method.size() + 1 && name.substr(0, method.size()) == method &&
      name[method.size()] == '.') {
    return name.substr(method.size() + 1);
  }
  return name;
}

std::string RangeText(const OptionSpec& s) {
  std::ostringstream t;
  t << "[" << s.min << ", " << s.max << "]";
  return t.str();
}

}  // namespace

std::string_view ToString(OptionType type) {
  switch (type) {
    case OptionType::kBool:
      return "bool";
    case OptionType::kInt:
      return "int";
    case OptionType::kDouble:
      return "double";
    case OptionType::kString:
      return "string";
    case OptionType::kPath:
      return "path";
  }
  return "unknown";
}

std::string OptionValueText(const OptionValue& value) {
  if (const bool* b = std::get_if<bool>(&value)) return *b ? "true" : "false";
  if (const std::int64_t* i = std::get_if<std::int64_t>(&value)) return std::to_string(*i);
  if (const double* d = std::get_if<double>(&value)) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), *d);  // shortest round trip
    return std::string(buffer, result.ptr);
  }
  return std::get<std::string>(value);
}

MethodOptions::MethodOptions(std::string method, std::vector<OptionSpec> specs)
    : method_(std::move(method)), specs_(std::move(specs)) {
  for (const OptionSpec& s : specs_) {
    values_.emplace(s.name, s.default_value);
  }
  // The defaults go through the same checks as any value.
  for (const OptionSpec& s : specs_) Set(s.name, s.default_value);
}

bool MethodOptions::Has(std::string_view name) const {
  return values_.find(Unqualified(method_, name)) != values_.end();
}

const OptionSpec& MethodOptions::Spec(std::string_view name) const {
  const std::string_view n = Unqualified(method_, name);
  for (const OptionSpec& s : specs_) {
    if (s.name == n) return s;
  }
  std::string known;
  for (const OptionSpec& s : specs_) known += (known.empty() ? "" : ", ") + s.name;
  throw Error(method_ + "." + std::string(n),
              "unknown option of " + method_ +
                  (known.empty() ? " (it has none)" : " (known: " + known + ")"));
}

void MethodOptions::Set(std::string_view name, const OptionValue& value) {
  const OptionSpec& s = Spec(name);
  const std::string where = method_ + "." + s.name;
  OptionValue v = value;
  switch (s.type) {
    case OptionType::kBool:
      if (!std::holds_alternative<bool>(v)) {
        throw Error(where, "expected true or false (got " + OptionValueText(v) + ")");
      }
      break;
    case OptionType::kInt: {
      if (const double* d = std::get_if<double>(&v)) {
        if (*d != std::floor(*d) || !std::isfinite(*d)) {
          throw Error(where, "expected a whole number (got " + OptionValueText(v) + ")");
        }
        // The range first: a double beyond the int64 range does not convert.
        if (!(*d >= s.min && *d <= s.max)) {
          throw Error(where, "must lie in " + RangeText(s) + " (got " + OptionValueText(v) + ")");
        }
        v = static_cast<std::int64_t>(*d);
      }
      if (!std::holds_alternative<std::int64_t>(v)) {
        throw Error(where, "expected a whole number (got " + OptionValueText(v) + ")");
      }
      const double x = static_cast<double>(std::get<std::int64_t>(v));
      if (!(x >= s.min && x <= s.max)) {
        throw Error(where, "must lie in " + RangeText(s) + " (got " + OptionValueText(v) + ")");
      }
      break;
    }
    case OptionType::kDouble: {
      if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) v = static_cast<double>(*i);
      if (!std::holds_alternative<double>(v)) {
        throw Error(where, "expected a number (got " + OptionValueText(v) + ")");
      }
      const double x = std::get<double>(v);
      if (!(x >= s.min && x <= s.max)) {
        throw Error(where, "must lie in " + RangeText(s) + " (got " + OptionValueText(v) + ")");
      }
      break;
    }
    case OptionType::kString:
    case OptionType::kPath:
      if (!std::holds_alternative<std::string>(v)) {
        throw Error(where, "expected text (got " + OptionValueText(v) + ")");
      }
      break;
  }
  values_.find(s.name)->second = std::move(v);
}

void MethodOptions::SetFromText(std::string_view name, std::string_view text) {
  const OptionSpec& s = Spec(name);
  const std::string where = method_ + "." + s.name;
  const std::string t(text);
  switch (s.type) {
    case OptionType::kBool:
      if (t != "true" && t != "false") {
        throw Error(where, "expected true or false (got \"" + t + "\")");
      }
      Set(name, t == "true");
      return;
    case OptionType::kInt:
    case OptionType::kDouble: {
      double x = 0.0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
      if (ec != std::errc() || end != t.data() + t.size() || t.empty()) {
        throw Error(where, std::string(s.type == OptionType::kInt ? "expected a whole number"
                                                                  : "expected a number") +
                               " (got \"" + t + "\")");
      }
      Set(name, x);
      return;
    }
    case OptionType::kString:
    case OptionType::kPath:
      Set(name, t);
      return;
  }
}

const OptionValue& MethodOptions::Get(std::string_view name) const {
  return values_.find(Spec(name).name)->second;
}
bool MethodOptions::GetBool(std::string_view name) const { return std::get<bool>(Get(name)); }
std::int64_t MethodOptions::GetInt(std::string_view name) const {
  return std::get<std::int64_t>(Get(name));
}
double MethodOptions::GetDouble(std::string_view name) const { return std::get<double>(Get(name)); }
const std::string& MethodOptions::GetString(std::string_view name) const {
  return std::get<std::string>(Get(name));
}

bool FailValidation(std::string* error, const std::string& message) {
  if (error != nullptr) *error = message;
  return false;
}

std::string MethodOptions::CanonicalText() const {
  std::string text;
  for (const OptionSpec& s : specs_) {
    text += s.name + "=" + OptionValueText(values_.find(s.name)->second) + ";";
  }
  return text;
}

}  // namespace glassbench::engine

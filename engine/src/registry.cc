#include "glassbench/engine/registry.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "glassbench/datasets/error.h"

namespace glassbench::engine {
namespace {

bool ValidName(std::string_view name, bool allow_dash) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [&](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || (allow_dash && c == '-');
  });
}

std::string VariantName(const MethodEntry& m, const VariantSpec& v) {
  return v.row.empty() ? m.info.name : m.info.name + "/" + v.row;
}

}  // namespace

Registry& Registry::Default() {
  static Registry* registry = [] {
    auto* r = new Registry();
    RegisterBuiltinMethods(r);
    return r;
  }();
  return *registry;
}

void Registry::Register(MethodEntry entry) {
  const std::string where = "method " + entry.info.name;
  if (!ValidName(entry.info.name, false)) {
    throw Error(where,
                "a method name is letters, digits and '_' (got \"" + entry.info.name + "\")");
  }
  if (!entry.factory) throw Error(where, "has no factory");
  if (entry.variants.empty()) entry.variants.push_back({"", entry.info.description, {}, {}});
  std::set<std::string> names;
  for (const OptionSpec& s : entry.options) {
    if (!ValidName(s.name, false) || !names.insert(s.name).second) {
      throw Error(where, "option name \"" + s.name + "\" is malformed or given twice");
    }
  }
  // Checks every default and every row's values against the table.
  MethodOptions defaults(entry.info.name, entry.options);
  std::set<std::string> rows;
  for (const VariantSpec& v : entry.variants) {
    // A row may be a path of names ("oracle-mask-oracle-normals/no-uv": an ablation of a row).
    bool row_ok = true;
    for (std::size_t begin = 0; !v.row.empty() && begin <= v.row.size();) {
      const std::size_t end = std::min(v.row.find('/', begin), v.row.size());
      row_ok = row_ok && ValidName(std::string_view(v.row).substr(begin, end - begin), true);
      begin = end + 1;
    }
    if (!row_ok) {
      throw Error(where, "row name \"" + v.row +
                             "\" is not letters, digits, '-' and '_' (names joined by '/')");
    }
    if (!rows.insert(v.row).second) throw Error(where, "row \"" + v.row + "\" is given twice");
    const std::string full = VariantName(entry, v);
    if (v.oracle.Any() && full.find("oracle") == std::string::npos) {
      throw Error(where,
                  "variant " + full + " reads oracle inputs, so its name must say \"oracle\"");
    }
    MethodOptions o = defaults;
    for (const auto& [name, value] : v.set) o.Set(name, value);
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  if (Find(entry.info.name) != nullptr) throw Error(where, "is registered already");
  methods_.push_back(std::make_unique<MethodEntry>(std::move(entry)));
}

const MethodEntry* Registry::Find(std::string_view method) const {
  for (const auto& m : methods_) {
    if (m->info.name == method) return m.get();
  }
  return nullptr;
}

std::pair<const MethodEntry*, const VariantSpec*> Registry::FindVariant(
    std::string_view variant) const {
  const std::size_t slash = variant.find('/');
  const std::string_view method = variant.substr(0, slash);
  const std::string_view row =
      slash == std::string_view::npos ? std::string_view() : variant.substr(slash + 1);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (const MethodEntry* m = Find(method)) {
    for (const VariantSpec& v : m->variants) {
      if (v.row == row) return {m, &v};
    }
  }
  std::string known;
  for (const auto& m : methods_) {
    for (const VariantSpec& v : m->variants)
      known += (known.empty() ? "" : ", ") + VariantName(*m, v);
  }
  throw Error("variant", "unknown variant \"" + std::string(variant) + "\" (known: " + known + ")");
}

std::vector<VariantInfo> Registry::ListVariants() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<VariantInfo> list;
  for (const auto& m : methods_) {
    for (const VariantSpec& v : m->variants) {
      list.push_back({VariantName(*m, v), m->info.name, v.description, v.oracle,
                      v.needs.value_or(m->info.needs)});
    }
  }
  return list;
}

std::vector<MethodInfo> Registry::ListMethods() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<MethodInfo> list;
  for (const auto& m : methods_) list.push_back(m->info);
  return list;
}

const MethodEntry& Registry::Method(std::string_view method) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (const MethodEntry* m = Find(method)) return *m;
  std::string known;
  for (const auto& m : methods_) known += (known.empty() ? "" : ", ") + m->info.name;
  throw Error("method", "unknown name '" + std::string(method) + "' (known: " + known + ")");
}

VariantInfo Registry::Variant(std::string_view variant) const {
  const auto [m, v] = FindVariant(variant);
  return {VariantName(*m, *v), m->info.name, v->description, v->oracle,
          v->needs.value_or(m->info.needs)};
}

MethodOptions Registry::DefaultOptions(std::string_view variant) const {
  const auto [m, v] = FindVariant(variant);
  MethodOptions options(m->info.name, m->options);
  for (const auto& [name, value] : v->set) options.Set(name, value);
  return options;
}

std::unique_ptr<PoseEstimator> Registry::Create(std::string_view variant,
                                                const MethodOptions& options) const {
  const auto [m, v] = FindVariant(variant);
  if (options.method() != m->info.name) {
    throw Error(std::string(variant), "given the options of method '" + options.method() + "'");
  }
  return m->factory({VariantName(*m, *v), options, v->oracle});
}

std::unique_ptr<PoseEstimator> Registry::Create(std::string_view variant) const {
  return Create(variant, DefaultOptions(variant));
}

}  // namespace glassbench::engine

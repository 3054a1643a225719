#include "json_util.h"

#include <cmath>
#include <limits>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/library_message.h"

namespace glassbench::datasets::json_util {

Json ParseFile(const std::filesystem::path& path) {
  const std::string text = ReadFileToString(path);
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Turn the byte offset into line:column, which is what an editor jumps to.
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string message = e.what();
    if (auto pos = message.find("syntax error"); pos != std::string::npos)
      message = message.substr(pos);
    throw Error(path.string() + ":" + std::to_string(line) + ":" + std::to_string(column),
                "invalid JSON (" + message + ")");
  } catch (const nlohmann::json::exception& e) {
    // A number out of range (1e999) and the like: no position, but the file and the value.
    throw Error(path.string(), "invalid JSON (" + WithoutLibraryTag(e.what()) + ")");
  }
}

void WriteFile(const std::filesystem::path& path, const Json& json) {
  WriteFileAtomically(path, json.dump(2) + "\n");
}

std::string TypeName(const Json& j) {
  if (j.is_number_integer()) return "integer";
  if (j.is_number_float()) {
    const double v = j.get<double>();
    return std::isnan(v) ? "NaN" : "number";
  }
  return j.type_name();
}

void ExpectObject(const Json& j, const Context& ctx) {
  if (!j.is_object()) ctx.Fail("expected an object (got " + TypeName(j) + ")");
}

void ExpectArray(const Json& j, const Context& ctx) {
  if (!j.is_array()) ctx.Fail("expected a list (got " + TypeName(j) + ")");
}

const Json* OptionalField(const Json& object, std::string_view key, const Context& ctx) {
  ExpectObject(object, ctx);
  auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

const Json& Field(const Json& object, std::string_view key, const Context& ctx) {
  const Json* j = OptionalField(object, key, ctx);
  if (j == nullptr) ctx.Fail("missing key '" + std::string(key) + "'");
  return *j;
}

namespace {
double AsFiniteNumber(const Json& j, const Context& ctx) {
  if (!j.is_number()) ctx.Fail("expected a number (got " + TypeName(j) + ")");
  const double v = j.get<double>();
  if (!std::isfinite(v)) ctx.Fail("expected a finite number (got " + std::to_string(v) + ")");
  return v;
}
}  // namespace

double Number(const Json& object, std::string_view key, const Context& ctx) {
  return AsFiniteNumber(Field(object, key, ctx), ctx.At("key '" + std::string(key) + "'"));
}

int Integer(const Json& object, std::string_view key, const Context& ctx) {
  const Context kctx = ctx.At("key '" + std::string(key) + "'");
  const Json& j = Field(object, key, ctx);
  if (j.is_number_integer()) {
    const auto v = j.get<long long>();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      kctx.Fail("integer out of range (got " + std::to_string(v) + ")");
    }
    return static_cast<int>(v);
  }
  // Some writers store ids as 3.0; accept integral floats, nothing else.
  const double v = AsFiniteNumber(j, kctx);
  if (v != std::floor(v) || std::abs(v) > 2e9)
    kctx.Fail("expected an integer (got " + std::to_string(v) + ")");
  return static_cast<int>(v);
}

std::string String(const Json& object, std::string_view key, const Context& ctx) {
  const Json& j = Field(object, key, ctx);
  if (!j.is_string())
    ctx.At("key '" + std::string(key) + "'").Fail("expected a string (got " + TypeName(j) + ")");
  return j.get<std::string>();
}

std::vector<double> Numbers(const Json& object, std::string_view key, std::size_t count,
                            const Context& ctx) {
  const Context kctx = ctx.At("key '" + std::string(key) + "'");
  const Json& j = Field(object, key, ctx);
  if (!j.is_array()) kctx.Fail("expected a list of numbers (got " + TypeName(j) + ")");
  if (count != 0 && j.size() != count) {
    kctx.Fail("expected " + std::to_string(count) + " numbers (got " + std::to_string(j.size()) +
              ")");
  }
  std::vector<double> values;
  values.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i)
    values.push_back(AsFiniteNumber(j[i], kctx.At("element " + std::to_string(i))));
  return values;
}

}  // namespace glassbench::datasets::json_util

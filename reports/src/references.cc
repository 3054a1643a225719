#include "glassbench/reports/references.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>

#include <nlohmann/json.hpp>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/library_message.h"

#ifndef GLASSBENCH_REFERENCES_DIR
#error "GLASSBENCH_REFERENCES_DIR must be defined (reports/CMakeLists.txt sets it)"
#endif

namespace glassbench::reports {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string TypeName(const Json& j) { return j.type_name(); }

// Errors read "<file>: key \"rows\" / \"bank\": what (got X)".
[[noreturn]] void Fail(const fs::path& file, const std::string& key, const std::string& what) {
  throw Error(file.string() + ": key \"" + key + "\"", what);
}

const Json& Required(const Json& object, const std::string& key, const fs::path& file) {
  const auto it = object.find(key);
  if (it == object.end()) Fail(file, key, "missing");
  return *it;
}

std::string RequiredString(const Json& object, const std::string& key, const fs::path& file) {
  const Json& j = Required(object, key, file);
  if (!j.is_string()) Fail(file, key, "expected a string (got " + TypeName(j) + ")");
  return j.get<std::string>();
}

std::string OptionalString(const Json& object, const std::string& key, const fs::path& file) {
  return object.contains(key) ? RequiredString(object, key, file) : "";
}

std::vector<std::string> StringArray(const Json& j, const std::string& key, const fs::path& file) {
  if (!j.is_array()) Fail(file, key, "expected an array of strings (got " + TypeName(j) + ")");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_string()) {
      Fail(file, key,
           "element " + std::to_string(i) + ": expected a string (got " + TypeName(j[i]) + ")");
    }
    out.push_back(j[i].get<std::string>());
  }
  return out;
}

// "fig8" before "fig12": runs of digits compare as numbers, the rest character by character.
bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i_end = i, j_end = j;
      while (i_end < a.size() && std::isdigit(static_cast<unsigned char>(a[i_end]))) ++i_end;
      while (j_end < b.size() && std::isdigit(static_cast<unsigned char>(b[j_end]))) ++j_end;
      const std::string_view run_a = std::string_view(a).substr(i, i_end - i);
      const std::string_view run_b = std::string_view(b).substr(j, j_end - j);
      const std::size_t za = run_a.find_first_not_of('0'), zb = run_b.find_first_not_of('0');
      const std::string_view num_a = za == std::string_view::npos ? "" : run_a.substr(za);
      const std::string_view num_b = zb == std::string_view::npos ? "" : run_b.substr(zb);
      if (num_a.size() != num_b.size()) return num_a.size() < num_b.size();
      if (num_a != num_b) return num_a < num_b;
      if (run_a.size() != run_b.size()) return run_a.size() < run_b.size();
      i = i_end;
      j = j_end;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::string FileNameOf(const std::string& id) {
  std::string name = id;
  std::replace(name.begin(), name.end(), '/', '-');
  return name + ".json";
}

}  // namespace

const ReferenceRow* ReferenceTable::FindRow(const std::string& key) const {
  for (const ReferenceRow& row : rows) {
    if (row.key == key) return &row;
  }
  return nullptr;
}

std::optional<double> ReferenceTable::Number(const std::string& row_key,
                                             const std::string& column) const {
  const ReferenceRow* row = FindRow(row_key);
  const auto it = std::find(columns.begin(), columns.end(), column);
  if (row == nullptr || it == columns.end()) return std::nullopt;
  return row->values[static_cast<std::size_t>(it - columns.begin())].number;
}

fs::path ReferencesDir() {
  const char* env = std::getenv("GLASSBENCH_REFERENCES_DIR");
  if (env != nullptr && *env != '\0') return fs::path(env);
  return fs::path(GLASSBENCH_REFERENCES_DIR);
}

std::vector<std::string> ListReferenceTables() {
  const fs::path dir = ReferencesDir();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(dir.string(),
                "the reference tables folder does not exist (set GLASSBENCH_REFERENCES_DIR)");
  }
  std::vector<std::string> ids;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".json") continue;
    // The file name is the id with '/' spelled '-' (ids themselves contain no '-').
    std::string id = entry.path().stem().string();
    std::replace(id.begin(), id.end(), '-', '/');
    ids.push_back(std::move(id));
  }
  std::sort(ids.begin(), ids.end(), NaturalLess);
  return ids;
}

ReferenceTable LoadReferenceTable(const std::string& id) {
  const fs::path file = ReferencesDir() / FileNameOf(id);
  if (!fs::exists(file)) {
    std::string known;
    try {
      for (const std::string& k : ListReferenceTables()) known += (known.empty() ? "" : ", ") + k;
    } catch (const Error&) {
      known = "none";
    }
    throw Error(file.string(), "no reference table \"" + id + "\" (known: " + known + ")");
  }
  ReferenceTable table = LoadReferenceTableFile(file);
  if (table.id != id)
    Fail(file, "id", "expected \"" + id + "\" as the file name says (got \"" + table.id + "\")");
  return table;
}

ReferenceTable LoadReferenceTableFile(const fs::path& path) {
  const std::string content = datasets::ReadFileToString(path);
  Json json;
  try {
    json = Json::parse(content);
  } catch (const nlohmann::json::exception& e) {
    throw Error(path.string(), "not valid JSON: " + WithoutLibraryTag(e.what()));
  }
  if (!json.is_object())
    throw Error(path.string(), "expected a JSON object (got " + TypeName(json) + ")");

  static const std::set<std::string> kKnownKeys = {"id",        "paper",   "title", "source",
                                                   "row_label", "columns", "rows",  "units",
                                                   "decimals",  "note"};
  for (const auto& [key, value] : json.items()) {
    if (!kKnownKeys.count(key))
      Fail(path, key, "unknown key (a misspelt key would be silently ignored)");
  }

  ReferenceTable table;
  table.file = path;
  table.id = RequiredString(json, "id", path);
  table.paper = RequiredString(json, "paper", path);
  table.title = OptionalString(json, "title", path);
  table.source = RequiredString(json, "source", path);
  table.row_label = OptionalString(json, "row_label", path);
  table.note = OptionalString(json, "note", path);
  table.columns = StringArray(Required(json, "columns", path), "columns", path);
  if (table.columns.empty()) Fail(path, "columns", "expected at least one column (got none)");
  const std::size_t n = table.columns.size();

  table.units = StringArray(Required(json, "units", path), "units", path);
  if (table.units.size() != n) {
    Fail(path, "units",
         "expected one unit per column, " + std::to_string(n) + " (got " +
             std::to_string(table.units.size()) + ")");
  }

  table.decimals.assign(n, 2);
  if (json.contains("decimals")) {
    const Json& decimals = json["decimals"];
    if (!decimals.is_array() || decimals.size() != n) {
      Fail(path, "decimals",
           "expected an array of " + std::to_string(n) + " integers (got " +
               (decimals.is_array() ? std::to_string(decimals.size()) + " elements"
                                    : TypeName(decimals)) +
               ")");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!decimals[i].is_number_integer() || decimals[i].get<int>() < 0 ||
          decimals[i].get<int>() > 6) {
        Fail(path, "decimals",
             "element " + std::to_string(i) + ": expected an integer in [0, 6] (got " +
                 decimals[i].dump() + ")");
      }
      table.decimals[i] = decimals[i].get<int>();
    }
  }

  const Json& rows = Required(json, "rows", path);
  if (!rows.is_object())
    Fail(path, "rows", "expected an object {row key: [values]} (got " + TypeName(rows) + ")");
  if (rows.empty()) Fail(path, "rows", "expected at least one row (got none)");
  for (const auto& [key, values] : rows.items()) {
    const std::string where = "rows\" / \"" + key;
    if (!values.is_array() || values.size() != n) {
      Fail(path, where,
           "expected an array of " + std::to_string(n) + " values, one per column (got " +
               (values.is_array() ? std::to_string(values.size()) + " values" : TypeName(values)) +
               ")");
    }
    ReferenceRow row;
    row.key = key;
    for (std::size_t i = 0; i < n; ++i) {
      const Json& v = values[i];
      ReferenceValue value;
      value.decimals = table.decimals[i];
      if (v.is_number()) {
        value.number = v.get<double>();
      } else if (v.is_object()) {
        // {"value": 8.25, "decimals": 2}: a cell that the paper prints with more digits than its
        // column.
        const std::string cell_where = where + "\" / value " + std::to_string(i) + " / \"";
        for (const auto& [cell_key, cell_value] : v.items()) {
          if (cell_key != "value" && cell_key != "decimals")
            Fail(path, cell_where + cell_key, "unknown key");
        }
        if (!v.contains("value")) Fail(path, cell_where + "value", "missing");
        const Json& number = v["value"];
        if (!number.is_number()) {
          Fail(path, cell_where + "value", "expected a number (got " + TypeName(number) + ")");
        }
        value.number = number.get<double>();
        if (v.contains("decimals")) {
          const Json& d = v["decimals"];
          if (!d.is_number_integer() || d.get<int>() < 0 || d.get<int>() > 6) {
            Fail(path, cell_where + "decimals",
                 "expected an integer in [0, 6] (got " + d.dump() + ")");
          }
          value.decimals = d.get<int>();
        }
      } else if (v.is_string()) {
        value.text = v.get<std::string>();
        if (value.text.empty())
          Fail(path, where, "value " + std::to_string(i) + ": empty string (use null)");
      } else if (!v.is_null()) {
        Fail(path, where,
             "value " + std::to_string(i) +
                 ": expected a number, {\"value\", \"decimals\"}, null or a string (got " +
                 TypeName(v) + ")");
      }
      row.values.push_back(std::move(value));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

Table ReferenceAsTable(const ReferenceTable& reference) {
  Table table;
  table.id = reference.id;
  std::replace(table.id.begin(), table.id.end(), '/', '-');
  table.title = reference.title.empty() ? reference.id : reference.title;
  table.caption = "Published in " + reference.paper + ", " + reference.source;
  // The source often ends with a quoted caption ("...clutter.'"): no second full stop after it.
  const std::size_t last = table.caption.find_last_not_of("'\"");
  if (table.caption[last] != '.') table.caption += '.';
  if (!reference.note.empty()) table.caption += " Note: " + reference.note;
  table.columns.push_back(reference.row_label);
  for (std::size_t c = 0; c < reference.columns.size(); ++c) {
    const std::string& unit = reference.units[c];
    const bool dimensionless = unit.empty() || unit == "fraction" || unit == "count";
    table.columns.push_back(dimensionless ? reference.columns[c]
                                          : reference.columns[c] + " [" + unit + "]");
  }
  for (const ReferenceRow& row : reference.rows) {
    std::vector<Cell> cells{Cell::Text(row.key)};
    for (std::size_t c = 0; c < row.values.size(); ++c) {
      const ReferenceValue& value = row.values[c];
      if (value.number) {
        cells.push_back(Cell::Published(*value.number, value.decimals));
      } else {
        Cell cell = Cell::Text(value.text);
        cell.published = !value.text.empty();
        cells.push_back(cell);
      }
    }
    table.rows.push_back(std::move(cells));
  }
  return table;
}

}  // namespace glassbench::reports

#include "glassbench/datasets/csv.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/utf8.h"

namespace glassbench::datasets {
namespace {

// '\r' too: a field may end in one when a file mixes line breaks.
constexpr const char* kBlank = " \t\r";

std::string Trim(std::string_view s) {
  const auto begin = s.find_first_not_of(kBlank);
  if (begin == std::string_view::npos) return "";
  const auto end = s.find_last_not_of(kBlank);
  return std::string(s.substr(begin, end - begin + 1));
}

std::vector<std::string> SplitFields(std::string_view line) {
  std::vector<std::string> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = line.find(',', begin);
    fields.push_back(Trim(line.substr(begin, end == std::string_view::npos ? end : end - begin)));
    if (end == std::string_view::npos) return fields;
    begin = end + 1;
  }
}

std::string Join(const std::vector<std::string>& fields) {
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
  return out;
}

}  // namespace

CsvReader::CsvReader(const std::filesystem::path& path, const CsvReadOptions& options)
    : path_(path.string()), text_(ReadFileToString(path)) {
  GB_CHECK(!options.headers.empty());
  // Fields end up in JSON and HTML reports, which hold UTF-8 only: a bad byte is refused here,
  // where the file and line are known.
  RequireUtf8(text_, path_, "CSV");
  std::string expected = "'" + options.headers[0] + "'";
  for (std::size_t h = 1; h < options.headers.size(); ++h)
    expected += " or '" + options.headers[h] + "'";
  // A method that found nothing writes the header alone; an empty file is a broken run.
  if (std::all_of(text_.begin(), text_.end(), [](unsigned char c) { return std::isspace(c); }))
    throw Error(path_, "empty file (expected the header " + expected + ")");
  std::string line;
  NextLine(&line);  // there is one: the text is not all white space
  if (options.header_optional) {
    const std::string first_column = options.headers[0].substr(0, options.headers[0].find(','));
    if (Trim(line).empty()) return;
    if (line.find(first_column) != std::string::npos) {
      header_ = 0;
    } else {
      first_ = {line_, path_ + ":" + std::to_string(line_), SplitFields(line)};
      pending_ = true;
    }
    return;
  }
  const auto it =
      std::find(options.headers.begin(), options.headers.end(), Join(SplitFields(line)));
  if (it == options.headers.end())
    throw Error(path_ + ":1", "expected the header " + expected + " (got '" + line + "')");
  header_ = static_cast<std::size_t>(it - options.headers.begin());
}

bool CsvReader::NextLine(std::string* line) {
  if (position_ >= text_.size()) return false;
  const std::size_t end = std::min(text_.find('\n', position_), text_.size());
  line->assign(text_, position_, end - position_);
  position_ = end + 1;
  ++line_;
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

bool CsvReader::Next(CsvRow* row) {
  if (pending_) {
    pending_ = false;
    ++rows_;
    *row = std::move(first_);
    return true;
  }
  std::string line;
  while (NextLine(&line)) {
    if (line.find_first_not_of(kBlank) == std::string::npos) continue;
    if (++rows_ > kMaxCsvRows) {
      throw Error(path_ + ":" + std::to_string(line_),
                  "more than " + std::to_string(kMaxCsvRows) +
                      " data rows, the limit for a CSV file (split the file)");
    }
    row->line = line_;
    row->where = path_ + ":" + std::to_string(line_);
    row->fields = SplitFields(line);
    return true;
  }
  return false;
}

void CheckCsvFieldCount(const CsvRow& row, std::size_t count, std::string_view columns) {
  if (row.fields.size() == count) return;
  throw Error(row.where, "expected " + std::to_string(count) + " comma-separated fields " +
                             (columns.empty() ? "" : "(" + std::string(columns) + ") ") + "(got " +
                             std::to_string(row.fields.size()) + ")");
}

int ParseCsvInt(const std::string& text, const std::string& where, std::string_view field) {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
    throw Error(where, "field " + std::string(field) + ": '" + text + "' is not an integer");
  return value;
}

double ParseCsvDouble(const std::string& text, const std::string& where, std::string_view field,
                      NonFinite non_finite) {
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
    throw Error(where, "field " + std::string(field) + ": '" + text + "' is not a number");
  if (non_finite == NonFinite::kReject && !std::isfinite(value))
    throw Error(where, "field " + std::string(field) + ": '" + text + "' is not a finite number");
  return value;
}

double ParseCsvNonNegative(const std::string& text, const std::string& where,
                           std::string_view field) {
  const double value = ParseCsvDouble(text, where, field, NonFinite::kAccept);
  if (!std::isfinite(value) || value < 0.0) {
    throw Error(where, "field " + std::string(field) + ": expected a finite number >= 0 (got '" +
                           text + "')");
  }
  return value;
}

std::vector<double> ParseCsvNumbers(const std::string& text, std::size_t count,
                                    const std::string& where, std::string_view field,
                                    NonFinite non_finite) {
  std::vector<std::string> parts;
  for (std::size_t begin = text.find_first_not_of(kBlank); begin != std::string::npos;) {
    const std::size_t end = std::min(text.find_first_of(kBlank, begin), text.size());
    parts.push_back(text.substr(begin, end - begin));
    begin = text.find_first_not_of(kBlank, end);
  }
  if (parts.size() != count) {
    throw Error(where, "field " + std::string(field) + ": expected " + std::to_string(count) +
                           " space-separated numbers (got " + std::to_string(parts.size()) + ")");
  }
  std::vector<double> values;
  values.reserve(count);
  for (const std::string& p : parts) values.push_back(ParseCsvDouble(p, where, field, non_finite));
  return values;
}

std::string NumberText(double value) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  GB_CHECK(ec == std::errc());
  return std::string(buffer, ptr);
}

std::string NumbersText(std::span<const double> values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ' ';
    out += NumberText(values[i]);
  }
  return out;
}

}  // namespace glassbench::datasets

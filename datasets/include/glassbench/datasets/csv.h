#pragma once
// The one CSV reader of glassbench's files (the BOP results file, its side files and the
// evaluation folder's tables). One rule for all of them, the results file's, which is the more
// forgiving and the BOP toolkit's: a trailing '\r' is dropped, lines of only spaces and tabs are
// skipped, fields are split on ',' (no quoting: no glassbench field holds a ',') and trimmed of
// spaces and tabs, and a list of numbers in one field is split on runs of spaces. Numbers are
// written as the shortest text that parses back to exactly the same double (std::to_chars), so
// every file reads back bit for bit.

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace glassbench::datasets {

// The most data rows one CSV file may have (results, side files, evaluation tables;
// docs/datasets.md Limits): ten times the largest BOP results file of the BOP challenges, and what
// 2 GiB of memory holds as estimates. CsvReader::Next throws Error naming FILE:LINE beyond it.
inline constexpr std::size_t kMaxCsvRows = 10'000'000;

struct CsvReadOptions {
  // The headers the file may have (compared field by field after trimming); not empty.
  std::vector<std::string> headers;
  // false: line 1 must be one of `headers`. true: line 1 is the header when it holds the name of
  // the first column of headers[0] (e.g. "scene_id", the BOP results rule), whatever its other
  // columns, and a data row otherwise.
  bool header_optional = false;
};

// One data row.
struct CsvRow {
  int line = 0;                     // 1-based line number in the file
  std::string where;                // "FILE:LINE", the `where` of every error about the row
  std::vector<std::string> fields;  // split on ',', each trimmed of spaces and tabs
};

// Reads a CSV file row by row (the file is read whole when constructed).
class CsvReader {
 public:
  // header() when header_optional and line 1 is no header.
  static constexpr std::size_t kNoHeader = static_cast<std::size_t>(-1);

  // Reads `path` and checks its header. Throws Error naming the path when it cannot be read or
  // has nothing but white space ("empty file (expected the header 'H')"), and naming FILE:1 when
  // line 1 is not one of options.headers ("expected the header 'H' or 'H2' (got 'LINE')").
  CsvReader(const std::filesystem::path& path, const CsvReadOptions& options);

  // Which of options.headers the file has (an index), or kNoHeader.
  std::size_t header() const { return header_; }

  // The next data row after the header, blank lines skipped; false after the last.
  bool Next(CsvRow* row);

 private:
  bool NextLine(std::string* line);  // the next line without its line break; false at the end

  std::string path_;
  std::string text_;
  std::size_t position_ = 0;
  int line_ = 0;
  std::size_t rows_ = 0;  // data rows returned by Next
  std::size_t header_ = kNoHeader;
  bool pending_ = false;  // line 1 was a data row (header_optional): Next returns it first
  CsvRow first_;
};

// Throws Error(row.where, "expected N comma-separated fields (COLUMNS) (got M)") unless the row
// has `count` fields; "(COLUMNS)" is left out when `columns` is empty.
void CheckCsvFieldCount(const CsvRow& row, std::size_t count, std::string_view columns = {});

// Whether a double field may be inf or nan: the results file's may not, the evaluation folder's
// errors may (+inf is "no match", written as "inf").
enum class NonFinite { kReject, kAccept };

// A whole field as an int. Throws Error(where, "field NAME: 'TEXT' is not an integer").
int ParseCsvInt(const std::string& text, const std::string& where, std::string_view field);

// A whole field as a double. Throws Error(where, "field NAME: 'TEXT' is not a number"), and with
// NonFinite::kReject "field NAME: 'TEXT' is not a finite number" for inf and nan.
double ParseCsvDouble(const std::string& text, const std::string& where, std::string_view field,
                      NonFinite non_finite = NonFinite::kReject);

// A whole field as a finite double >= 0 (a duration, a mean distance). Throws ParseCsvDouble's
// "is not a number" and Error(where, "field NAME: expected a finite number >= 0 (got 'TEXT')").
double ParseCsvNonNegative(const std::string& text, const std::string& where,
                           std::string_view field);

// A field of exactly `count` numbers separated by runs of spaces (or tabs). Throws Error(where,
// "field NAME: expected COUNT space-separated numbers (got N)") and ParseCsvDouble's errors.
std::vector<double> ParseCsvNumbers(const std::string& text, std::size_t count,
                                    const std::string& where, std::string_view field,
                                    NonFinite non_finite = NonFinite::kReject);

// The shortest text that parses back to exactly `value` (std::to_chars); "inf", "-inf" and "nan"
// for the non-finite values.
std::string NumberText(double value);

// NumberText of each value, separated by single spaces (what ParseCsvNumbers reads).
std::string NumbersText(std::span<const double> values);

}  // namespace glassbench::datasets

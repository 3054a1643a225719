#include "glassbench/datasets/bop_results.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/error.h"

namespace glassbench::datasets {
namespace {

constexpr const char* kHeader = "scene_id,im_id,obj_id,score,R,t,time";

std::vector<std::string> SplitBy(const std::string& text, char separator, bool skip_empty) {
  std::vector<std::string> parts;
  std::string current;
  for (char c : text) {
    if (c == separator) {
      if (!skip_empty || !current.empty()) parts.push_back(current);
      current.clear();
    } else {
      current += c;
    }
  }
  if (!skip_empty || !current.empty()) parts.push_back(current);
  return parts;
}

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

double ParseDouble(const std::string& token, const std::string& where, const std::string& field) {
  const std::string t = Trim(token);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
    throw Error(where, "field " + field + ": '" + t + "' does not parse as a number");
  }
  if (!std::isfinite(value)) throw Error(where, "field " + field + ": not finite (got " + t + ")");
  return value;
}

int ParseInt(const std::string& token, const std::string& where, const std::string& field) {
  const std::string t = Trim(token);
  int value = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (t.empty() || ec != std::errc() || ptr != t.data() + t.size()) {
    throw Error(where, "field " + field + ": '" + t + "' does not parse as an integer");
  }
  return value;
}

std::vector<double> ParseNumbers(const std::string& token, std::size_t count,
                                 const std::string& where, const std::string& field) {
  const std::vector<std::string> parts = SplitBy(Trim(token), ' ', /*skip_empty=*/true);
  if (parts.size() != count) {
    throw Error(where, "field " + field + ": expected " + std::to_string(count) +
                           " space-separated numbers (got " + std::to_string(parts.size()) + ")");
  }
  std::vector<double> values;
  for (const std::string& p : parts) values.push_back(ParseDouble(p, where, field));
  return values;
}

// The shortest text that parses back to exactly `v`.
std::string Shortest(double v) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), v);
  GB_CHECK(ec == std::errc());
  return std::string(buffer, ptr);
}

}  // namespace

std::vector<Estimate> ReadBopResults(const std::filesystem::path& path,
                                     const ResultsReadOptions& options) {
  const std::string text = ReadFileToString(path);
  // A method that found nothing writes the header alone; an empty file is a broken run.
  if (std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isspace(c); }))
    throw Error(path.string(), std::string("empty (expected the header ") + kHeader + ")");
  std::vector<Estimate> estimates;
  std::map<std::pair<int, int>, std::pair<double, int>>
      image_time;  // (scene, im) -> (time, first line)
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    if (line_number == 1 && line.find("scene_id") != std::string::npos) continue;  // the header
    const std::string where = path.string() + ":" + std::to_string(line_number);
    const std::vector<std::string> fields = SplitBy(line, ',', /*skip_empty=*/false);
    if (fields.size() != 7) {
      throw Error(where, "expected 7 comma-separated fields (" + std::string(kHeader) + ") (got " +
                             std::to_string(fields.size()) + ")");
    }
    Estimate e;
    e.scene_id = ParseInt(fields[0], where, "scene_id");
    e.im_id = ParseInt(fields[1], where, "im_id");
    e.obj_id = ParseInt(fields[2], where, "obj_id");
    if (e.scene_id < 0 || e.im_id < 0 || e.obj_id <= 0)
      throw Error(where, "ids must be non-negative, obj_id positive");
    e.score = ParseDouble(fields[3], where, "score");
    const std::vector<double> r = ParseNumbers(fields[4], 9, where, "R");
    for (int i = 0; i < 9; ++i) e.cam_from_obj.rotation(i / 3, i % 3) = r[i];
    if (!IsRotation(e.cam_from_obj.rotation, options.rotation_tolerance)) {
      throw Error(where, "field R: not a rotation matrix (R^T R != I or det != 1)");
    }
    if (!options.known_images.empty() && !options.known_images.contains({e.scene_id, e.im_id})) {
      throw Error(where, "scene " + std::to_string(e.scene_id) + " image " +
                             std::to_string(e.im_id) + " is not in the dataset");
    }
    if (!options.known_obj_ids.empty() && !options.known_obj_ids.contains(e.obj_id)) {
      throw Error(where,
                  "field obj_id: " + std::to_string(e.obj_id) + " has no model in the dataset");
    }
    const std::vector<double> t = ParseNumbers(fields[5], 3, where, "t");
    e.cam_from_obj.translation = {MillimetresToMetres(t[0]), MillimetresToMetres(t[1]),
                                  MillimetresToMetres(t[2])};
    e.time_s = ParseDouble(fields[6], where, "time");
    const auto key = std::make_pair(e.scene_id, e.im_id);
    const auto [it, inserted] = image_time.emplace(key, std::make_pair(e.time_s, line_number));
    if (!inserted && it->second.first != e.time_s) {
      throw Error(where, "field time: " + std::to_string(e.time_s) + " differs from the time " +
                             std::to_string(it->second.first) + " of the same image on line " +
                             std::to_string(it->second.second) + " (BOP needs one time per image)");
    }
    estimates.push_back(e);
  }
  return estimates;
}

void WriteBopResults(const std::filesystem::path& path, const std::vector<Estimate>& estimates) {
  std::ostringstream out;
  out << kHeader << "\n";
  for (const Estimate& e : estimates) {
    out << e.scene_id << "," << e.im_id << "," << e.obj_id << "," << Shortest(e.score) << ",";
    for (int i = 0; i < 9; ++i)
      out << (i ? " " : "") << Shortest(e.cam_from_obj.rotation(i / 3, i % 3));
    out << ",";
    for (int i = 0; i < 3; ++i)
      out << (i ? " " : "") << Shortest(MetresToMillimetres(e.cam_from_obj.translation[i]));
    out << "," << Shortest(e.time_s) << "\n";
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace glassbench::datasets

#include "glassbench/datasets/bop_results.h"

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/csv.h"
#include "glassbench/datasets/error.h"

namespace glassbench::datasets {
namespace {

constexpr const char* kHeader = "scene_id,im_id,obj_id,score,R,t,time";
constexpr const char* kStagesHeader = "scene_id,im_id,stage,seconds";
constexpr double kImageTimeTolerance_s = 1e-3;

std::string ImageText(int scene_id, int im_id) {
  return "scene " + std::to_string(scene_id) + " image " + std::to_string(im_id);
}

}  // namespace

std::vector<Estimate> ReadBopResults(const std::filesystem::path& path,
                                     const ResultsReadOptions& options) {
  CsvReader csv(path, {.headers = {kHeader}, .header_optional = true});
  std::vector<Estimate> estimates;
  std::map<std::pair<int, int>, std::pair<double, int>>
      image_time;  // (scene, im) -> (time, first line)
  CsvRow row;
  while (csv.Next(&row)) {
    const std::string& where = row.where;
    CheckCsvFieldCount(row, 7, kHeader);
    const std::vector<std::string>& fields = row.fields;
    Estimate e;
    e.scene_id = ParseCsvInt(fields[0], where, "scene_id");
    e.im_id = ParseCsvInt(fields[1], where, "im_id");
    e.obj_id = ParseCsvInt(fields[2], where, "obj_id");
    if (e.scene_id < 0 || e.im_id < 0 || e.obj_id <= 0)
      throw Error(where, "ids must be non-negative, obj_id positive");
    e.score = ParseCsvDouble(fields[3], where, "score");
    const std::vector<double> r = ParseCsvNumbers(fields[4], 9, where, "R");
    for (int i = 0; i < 9; ++i) e.cam_from_obj.rotation(i / 3, i % 3) = r[i];
    if (!IsRotation(e.cam_from_obj.rotation, options.rotation_tolerance)) {
      throw Error(where, "field R: not a rotation matrix (R^T R != I or det != 1)");
    }
    if (!options.known_images.empty() && !options.known_images.contains({e.scene_id, e.im_id})) {
      throw Error(where, ImageText(e.scene_id, e.im_id) + " is not in the dataset");
    }
    if (!options.known_obj_ids.empty() && !options.known_obj_ids.contains(e.obj_id)) {
      throw Error(where,
                  "field obj_id: " + std::to_string(e.obj_id) + " has no model in the dataset");
    }
    const std::vector<double> t = ParseCsvNumbers(fields[5], 3, where, "t");
    e.cam_from_obj.translation = {MillimetresToMetres(t[0]), MillimetresToMetres(t[1]),
                                  MillimetresToMetres(t[2])};
    e.time_s = ParseCsvDouble(fields[6], where, "time");
    const auto key = std::make_pair(e.scene_id, e.im_id);
    const auto [it, inserted] = image_time.emplace(key, std::make_pair(e.time_s, row.line));
    // The BOP toolkit's rule: the times of one image may differ by at most 1 ms (a method that
    // prints its time per estimate rounds it); the first is kept.
    if (!inserted && !(std::abs(it->second.first - e.time_s) <= kImageTimeTolerance_s)) {
      throw Error(where, "field time: " + std::to_string(e.time_s) + " differs from the time " +
                             std::to_string(it->second.first) + " of the same image on line " +
                             std::to_string(it->second.second) +
                             " by more than 1 ms (BOP needs one time per image)");
    }
    estimates.push_back(e);
  }
  return estimates;
}

void WriteBopResults(const std::filesystem::path& path, const std::vector<Estimate>& estimates) {
  std::ostringstream out;
  out << kHeader << "\n";
  for (const Estimate& e : estimates) {
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = e.cam_from_obj.rotation;
    const Eigen::Vector3d& t = e.cam_from_obj.translation;
    const double t_mm[3] = {MetresToMillimetres(t[0]), MetresToMillimetres(t[1]),
                            MetresToMillimetres(t[2])};
    out << e.scene_id << "," << e.im_id << "," << e.obj_id << "," << NumberText(e.score) << ","
        << NumbersText({r.data(), 9}) << "," << NumbersText(t_mm) << "," << NumberText(e.time_s)
        << "\n";
  }
  WriteFileAtomically(path, out.str());
}

std::vector<StageTime> ReadStageTimes(const std::filesystem::path& path,
                                      const std::set<std::pair<int, int>>& known_images) {
  CsvReader csv(path, {.headers = {kStagesHeader}});
  std::vector<StageTime> times;
  CsvRow row;
  while (csv.Next(&row)) {
    CheckCsvFieldCount(row, 4);
    StageTime t;
    t.scene_id = ParseCsvInt(row.fields[0], row.where, "scene_id");
    t.im_id = ParseCsvInt(row.fields[1], row.where, "im_id");
    t.stage = row.fields[2];
    if (t.stage.empty()) throw Error(row.where, "field stage: expected a stage name (got '')");
    t.seconds = ParseCsvNonNegative(row.fields[3], row.where, "seconds");
    if (!known_images.empty() && !known_images.contains({t.scene_id, t.im_id}))
      throw Error(row.where, ImageText(t.scene_id, t.im_id) + " is not an image of the dataset");
    times.push_back(std::move(t));
  }
  return times;
}

void WriteStageTimes(const std::filesystem::path& path, const std::vector<StageTime>& times) {
  std::ostringstream out;
  out << kStagesHeader << "\n";
  for (const StageTime& t : times) {
    GB_CHECK_MSG(!t.stage.empty() && t.stage.find_first_of(",\r\n") == std::string::npos &&
                     t.stage.find_first_of(" \t") != 0 &&
                     t.stage.find_last_of(" \t") != t.stage.size() - 1,
                 "stage name '" << t.stage << "'");
    out << t.scene_id << ',' << t.im_id << ',' << t.stage << ',' << NumberText(t.seconds) << "\n";
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace glassbench::datasets

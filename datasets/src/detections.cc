#include "glassbench/datasets/detections.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

#include "glassbench/datasets/atomic_file.h"
#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/csv.h"
#include "glassbench/datasets/error.h"

namespace glassbench::datasets {
namespace {

constexpr double kMaxBoxPixels = 1e6;
constexpr long kMaxMaskPixels = 4096L * 4096L;  // far beyond any camera; keeps the int cast defined
constexpr const char* kHeader = "scene_id,im_id,obj_id,label,score,box,position,mask";

bool ValidLabel(std::string_view label) {
  return std::all_of(label.begin(), label.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.' || c == ' ';
  });
}

// The mask field's numbers: ParseCsvInt's rule for one number.
long ParseRun(const std::string& t, const std::string& where) {
  const int run = ParseCsvInt(t, where, "mask");
  return static_cast<long>(run);
}

}  // namespace

std::string EncodeMaskRuns(const cv::Mat& mask) {
  GB_CHECK(mask.type() == CV_8UC1);
  std::string text = std::to_string(mask.cols) + "x" + std::to_string(mask.rows) + ":";
  bool set = false;
  long run = 0;
  bool first = true;
  auto flush = [&] {
    if (!first) text += ' ';
    text += std::to_string(run);
    first = false;
  };
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* row = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < mask.cols; ++x) {
      if ((row[x] != 0) != set) {
        flush();
        set = !set;
        run = 0;
      }
      ++run;
    }
  }
  flush();
  return text;
}

cv::Mat DecodeMaskRuns(std::string_view text, const std::string& where, cv::Size expected) {
  const std::size_t colon = text.find(':');
  const std::size_t x = text.find('x');
  if (colon == std::string_view::npos || x == std::string_view::npos || x > colon) {
    throw Error(where, "field mask: expected WxH:RUNS (got '" +
                           std::string(text.substr(0, std::min<std::size_t>(text.size(), 20))) +
                           "')");
  }
  const int w = ParseCsvInt(std::string(text.substr(0, x)), where, "mask width");
  const int h = ParseCsvInt(std::string(text.substr(x + 1, colon - x - 1)), where, "mask height");
  if (w <= 0 || h <= 0) throw Error(where, "field mask: the size must be positive");
  // A size is allocated before the runs are read: 40000x30000 took 1.2 GB (found by
  // tests/fuzz/image_fuzz.cc). No camera glassbench reads comes near the cap.
  if (static_cast<long>(w) * h > kMaxMaskPixels) {
    throw Error(where, "field mask: " + std::to_string(w) + "x" + std::to_string(h) +
                           " is more than " + std::to_string(kMaxMaskPixels) +
                           " pixels (4096 x 4096), the limit for a mask");
  }
  if (!expected.empty() && cv::Size(w, h) != expected) {
    throw Error(where, "field mask: " + std::to_string(w) + "x" + std::to_string(h) +
                           " differs from the image size " + std::to_string(expected.width) + "x" +
                           std::to_string(expected.height));
  }
  cv::Mat mask = cv::Mat::zeros(h, w, CV_8UC1);
  const long total = static_cast<long>(w) * h;
  long at = 0;
  bool set = false;
  std::istringstream runs{std::string(text.substr(colon + 1))};
  for (std::string p; runs >> p;) {
    const long run = ParseRun(p, where);
    if (run < 0 || at + run > total) {
      throw Error(where, "field mask: the runs exceed " + std::to_string(w) + "x" +
                             std::to_string(h) + " pixels");
    }
    if (set) {
      for (long i = at; i < at + run; ++i) mask.data[i] = 255;
    }
    at += run;
    set = !set;
  }
  if (at != total) {
    throw Error(where, "field mask: the runs cover " + std::to_string(at) + " of " +
                           std::to_string(total) + " pixels");
  }
  return mask;
}

void WriteDetections(const std::filesystem::path& path, const std::vector<Detection>& detections) {
  std::ostringstream out;
  out << kHeader << "\n";
  for (const Detection& d : detections) {
    if (!ValidLabel(d.label)) {
      throw Error(path.string(),
                  "label '" + d.label + "': use letters, digits, '_', '-', '.' and spaces only");
    }
    out << d.scene_id << "," << d.im_id << "," << d.obj_id << "," << d.label << ","
        << NumberText(d.score) << ",";
    if (d.box.w >= 0) out << d.box.x << " " << d.box.y << " " << d.box.w << " " << d.box.h;
    out << ",";
    if (d.position_in_cam) {
      for (int i = 0; i < 3; ++i)
        out << (i ? " " : "") << NumberText(MetresToMillimetres((*d.position_in_cam)[i]));
    }
    out << ",";
    if (!d.mask.empty()) out << EncodeMaskRuns(d.mask);
    out << "\n";
  }
  WriteFileAtomically(path, out.str());
}

std::vector<Detection> ReadDetections(const std::filesystem::path& path,
                                      const std::set<std::pair<int, int>>& known_images) {
  CsvReader reader(path, {{kHeader}, false});
  std::vector<Detection> detections;
  for (CsvRow row; reader.Next(&row);) {
    CheckCsvFieldCount(row, 8, kHeader);
    const std::vector<std::string>& f = row.fields;
    const std::string& where = row.where;
    Detection d;
    d.scene_id = ParseCsvInt(f[0], where, "scene_id");
    d.im_id = ParseCsvInt(f[1], where, "im_id");
    d.obj_id = ParseCsvInt(f[2], where, "obj_id");
    if (d.scene_id < 0 || d.im_id < 0 || d.obj_id < 0) {
      throw Error(where, "ids must be non-negative (obj_id 0: no object)");
    }
    if (!known_images.empty() && !known_images.contains({d.scene_id, d.im_id})) {
      throw Error(where, "scene " + std::to_string(d.scene_id) + " image " +
                             std::to_string(d.im_id) + " is not in the dataset");
    }
    d.label = f[3];
    if (!ValidLabel(d.label)) {
      throw Error(where, "field label: '" + d.label +
                             "' holds characters other than letters, digits, '_', '-', '.', ' '");
    }
    d.score = ParseCsvDouble(f[4], where, "score");
    if (!f[5].empty()) {
      const std::vector<double> box = ParseCsvNumbers(f[5], 4, where, "box");
      for (double v : box) {
        if (v != std::floor(v)) throw Error(where, "field box: expected whole pixels");
        // Beyond int the cast below is undefined (found by tests/fuzz/results_csv_fuzz.cc).
        if (std::abs(v) > kMaxBoxPixels) {
          throw Error(where, "field box: expected pixels within +-" +
                                 std::to_string(static_cast<int>(kMaxBoxPixels)) + " (got " +
                                 NumberText(v) + ")");
        }
      }
      if (box[2] < 0 || box[3] < 0) throw Error(where, "field box: negative width or height");
      d.box = {static_cast<int>(box[0]), static_cast<int>(box[1]), static_cast<int>(box[2]),
               static_cast<int>(box[3])};
    }
    if (!f[6].empty()) {
      const std::vector<double> p = ParseCsvNumbers(f[6], 3, where, "position");
      d.position_in_cam = Eigen::Vector3d(MillimetresToMetres(p[0]), MillimetresToMetres(p[1]),
                                          MillimetresToMetres(p[2]));
    }
    if (!f[7].empty()) d.mask = DecodeMaskRuns(f[7], where);
    detections.push_back(std::move(d));
  }
  return detections;
}

}  // namespace glassbench::datasets

#include "glassbench/reports/detection_labels.h"

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <set>
#include <tuple>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "glassbench/datasets/bop_format.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/ground_truth.h"

namespace glassbench::reports {
namespace {

double BoxIou(const datasets::PixelBox& a, const datasets::PixelBox& b) {
  if (a.w <= 0 || a.h <= 0 || b.w <= 0 || b.h <= 0) return 0.0;
  const cv::Rect ra(a.x, a.y, a.w, a.h), rb(b.x, b.y, b.w, b.h);
  const double inter = (ra & rb).area();
  return inter / (ra.area() + rb.area() - inter);
}

double MaskIou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b);
  const double uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 0.0;
}

std::string ClassName(const EvaluationData& data, int obj_id) {
  const auto it = data.objects.find(obj_id);
  return it == data.objects.end() ? "unknown"
                                  : std::string(datasets::ToString(it->second.material_class));
}

}  // namespace

std::vector<DetectionMatch> MatchDetections(const datasets::AnnotatedDataset& annotated,
                                            const EvaluationData& data,
                                            const DetectionMatchOptions& options) {
  const datasets::BopDataset& dataset = annotated.dataset();
  std::vector<DetectionMatch> matches;
  // The ground truth of each image: indices into data.gt.
  std::map<std::pair<int, int>, std::vector<std::size_t>> image_gt;
  for (std::size_t g = 0; g < data.gt.size(); ++g)
    image_gt[{data.gt[g].scene_id, data.gt[g].im_id}].push_back(g);
  std::map<std::size_t, cv::Mat> masks;  // visible masks read so far, by index into data.gt
  auto visible_mask = [&](std::size_t g) -> const cv::Mat& {
    auto it = masks.find(g);
    if (it != masks.end()) return it->second;
    const GtRecord& r = data.gt[g];
    const std::filesystem::path path = dataset.MaskFile(r.scene_id, "mask_visib", r.im_id, r.gt_id);
    cv::Mat mask;
    if (std::filesystem::exists(path)) mask = datasets::ReadGrayImage(path, &r.intrinsics);
    return masks.emplace(g, mask).first->second;
  };
  auto visible_box = [&](const GtRecord& r) {
    const datasets::SceneAnnotations& scene = annotated.annotations(r.scene_id);
    const auto info = scene.gt_info.find(r.im_id);
    if (info == scene.gt_info.end() || r.gt_id >= static_cast<int>(info->second.size()))
      return datasets::PixelBox{};
    return info->second[static_cast<std::size_t>(r.gt_id)].bbox_visib;
  };
  for (const MethodResults& method : data.methods) {
    // Per image, the detections by decreasing score (ties: det_id).
    std::map<std::pair<int, int>, std::vector<int>> image_detections;
    for (std::size_t d = 0; d < method.detections.size(); ++d) {
      const datasets::Detection& det = method.detections[d];
      image_detections[{det.scene_id, det.im_id}].push_back(static_cast<int>(d));
    }
    std::vector<DetectionMatch> method_matches;
    for (auto& [image, ids] : image_detections) {
      std::stable_sort(ids.begin(), ids.end(), [&](int a, int b) {
        return method.detections[static_cast<std::size_t>(a)].score >
               method.detections[static_cast<std::size_t>(b)].score;
      });
      std::set<std::size_t> taken;
      const std::vector<std::size_t> none;
      const auto gt_it = image_gt.find(image);
      const std::vector<std::size_t>& candidates = gt_it == image_gt.end() ? none : gt_it->second;
      for (const int d : ids) {
        const datasets::Detection& det = method.detections[static_cast<std::size_t>(d)];
        DetectionMatch m{method.name, det.scene_id, det.im_id, d, -1, 0.0};
        double best = -std::numeric_limits<double>::infinity();
        std::size_t best_g = 0;
        for (const std::size_t g : candidates) {
          const GtRecord& r = data.gt[g];
          if (taken.count(g) || (det.obj_id != 0 && det.obj_id != r.obj_id)) continue;
          double overlap = 0.0;
          bool enough = false;
          if (!det.mask.empty()) {
            const cv::Mat& gt_mask = visible_mask(g);
            if (!gt_mask.empty() && gt_mask.size() != det.mask.size()) {
              throw Error(
                  method.name + ": scene " + std::to_string(det.scene_id) + " image " +
                      std::to_string(det.im_id),
                  "detection " + std::to_string(d) + "'s mask differs in size from the image");
            }
            // Without the instance's mask file, the boxes stand in for the masks.
            const cv::Rect box = cv::boundingRect(det.mask);
            overlap = gt_mask.empty()
                          ? BoxIou({box.x, box.y, box.width, box.height}, visible_box(r))
                          : MaskIou(det.mask, gt_mask);
            enough = overlap >= options.min_iou;
          } else if (det.box.w >= 0) {
            overlap = BoxIou(det.box, visible_box(r));
            enough = overlap >= options.min_iou;
          } else if (det.position_in_cam) {
            overlap = -(*det.position_in_cam - r.cam_from_obj.translation).norm();
            enough = -overlap <= options.max_distance_m;
          }
          if (enough && overlap > best) {
            best = overlap;
            best_g = g;
          }
        }
        if (best > -std::numeric_limits<double>::infinity()) {
          taken.insert(best_g);
          m.gt_id = data.gt[best_g].gt_id;
          m.overlap = best;
        }
        method_matches.push_back(m);
      }
    }
    std::sort(method_matches.begin(), method_matches.end(),
              [](const DetectionMatch& a, const DetectionMatch& b) {
                return std::tie(a.scene_id, a.im_id, a.det_id) <
                       std::tie(b.scene_id, b.im_id, b.det_id);
              });
    matches.insert(matches.end(), method_matches.begin(), method_matches.end());
  }
  return matches;
}

DetectionLabelScore ScoreDetectionLabels(const EvaluationData& data, const std::string& method) {
  const auto m = std::find_if(data.methods.begin(), data.methods.end(),
                              [&](const MethodResults& r) { return r.name == method; });
  if (m == data.methods.end()) throw Error("ScoreDetectionLabels", "no method '" + method + "'");
  // The label each ground-truth instance was given.
  std::map<std::tuple<int, int, int>, std::string> label_of;
  for (const DetectionMatch& match : data.detection_matches) {
    if (match.method != method || match.gt_id < 0) continue;
    label_of[{match.scene_id, match.im_id, match.gt_id}] =
        m->detections.at(static_cast<std::size_t>(match.det_id)).label;
  }
  DetectionLabelScore score;
  score.method = method;
  std::map<std::string, std::pair<int, int>> counts;  // class -> (right, instances)
  int right = 0;
  for (const GtRecord& r : data.gt) {
    const std::string cls = ClassName(data, r.obj_id);
    const auto it = label_of.find({r.scene_id, r.im_id, r.gt_id});
    const std::string outcome = it == label_of.end() ? "missed" : it->second;
    ++score.confusion[cls][outcome];
    ++counts[cls].second;
    if (outcome == cls) {
      ++counts[cls].first;
      ++right;
    }
  }
  for (const auto& [cls, c] : counts) score.accuracy[cls] = MakeRate(c.first, c.second);
  score.overall = MakeRate(right, static_cast<int>(data.gt.size()));
  return score;
}

Table DetectionLabelTable(const std::vector<DetectionLabelScore>& scores) {
  Table t;
  t.id = "detection_labels";
  t.title = "Labels of pose-free detections";
  t.caption =
      "Every ground-truth instance takes the label of the detection matched to it (mask or box IoU "
      ">= 0.5, or within 5 cm by position; greedy by score per image), or 'missed'. Labelled "
      "right: the label names the instance's material class; Wilson 95 % intervals. The other "
      "columns count the instances of the row's class by the label they were given.";
  std::set<std::string> outcomes;
  for (const DetectionLabelScore& s : scores) {
    for (const auto& [cls, row] : s.confusion)
      for (const auto& [outcome, n] : row) outcomes.insert(outcome);
  }
  t.columns = {"method", "class", "instances", "labelled right"};
  for (const std::string& o : outcomes) t.columns.push_back(o);
  for (const DetectionLabelScore& s : scores) {
    auto add = [&](const std::string& cls, const Rate& rate) {
      std::vector<Cell> row = {Cell::Text(s.method), Cell::Text(cls), Cell::Number(rate.trials, 0),
                               Cell::Rate(rate.value, rate.ci)};
      for (const std::string& o : outcomes) {
        int n = 0;
        if (cls == "all") {
          for (const auto& [c, r] : s.confusion) n += r.count(o) ? r.at(o) : 0;
        } else if (s.confusion.count(cls) && s.confusion.at(cls).count(o)) {
          n = s.confusion.at(cls).at(o);
        }
        row.push_back(Cell::Number(n, 0));
      }
      t.rows.push_back(std::move(row));
    };
    for (const auto& [cls, rate] : s.accuracy) add(cls, rate);
    add("all", s.overall);
  }
  return t;
}

}  // namespace glassbench::reports

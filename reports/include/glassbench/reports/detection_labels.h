#pragma once
// Pose-free detections (issue 14.3): the findings of methods that label, segment or locate objects
// without (or beside) a 6D pose (datasets::Detection, a results file's .detections.csv). As for
// poses, matches are computed and saved first (MatchDetections, the evaluation folder's
// detection_matches.csv) and scored separately (ScoreDetectionLabels).
//
// Matching, per image and method: detections in decreasing score order each take the unmatched
// ground-truth instance they overlap most, when the overlap clears the bar:
//  - a detection with a mask: its IoU with the instance's visible mask (mask_visib/) >= min_iou;
//  - else one with a box: its IoU with the instance's visible box (bbox_visib) >= min_iou;
//  - else one with a position: its distance to the instance's origin <= max_distance_m (the
//    overlap recorded is then -distance, so that larger is better throughout);
//  - a detection with an obj_id matches only instances of that object.
// Scoring: every ground-truth instance is labelled by its matched detection's label, or "missed";
// the label is right when it names the instance's material class (transparent, partly_transparent,
// opaque: papers/001 Table 1, papers/003).

#include <map>
#include <string>
#include <vector>

#include "glassbench/datasets/ground_truth.h"
#include "glassbench/reports/criteria.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/report_document.h"

namespace glassbench::reports {

struct DetectionMatchOptions {
  double min_iou = 0.5;          // mask or box IoU a match needs (papers/001's 0.5 [D])
  double max_distance_m = 0.05;  // 3D distance a match by position may have, metres
};

// Matches of every method's detections in `data` (MethodResults::detections) against the
// ground truth of `dataset`, in method order, then (scene, image, det_id). Unmatched detections
// are listed with gt_id -1. Throws Error for an unreadable mask file, or a detection mask whose
// size is not its image's.
std::vector<DetectionMatch> MatchDetections(const datasets::AnnotatedDataset& dataset,
                                            const EvaluationData& data,
                                            const DetectionMatchOptions& options = {});

// The labels a method gave the ground-truth instances, per material class of the instances.
struct DetectionLabelScore {
  std::string method;
  // class -> instances labelled with their own class (a Rate with its Wilson interval)
  std::map<std::string, Rate> accuracy;
  Rate overall;  // over every instance
  // class -> outcome (a label, or "missed") -> instances
  std::map<std::string, std::map<std::string, int>> confusion;
};
// Scores a method that has detections; every ground-truth instance of `data` counts.
DetectionLabelScore ScoreDetectionLabels(const EvaluationData& data, const std::string& method);

// "Labels of pose-free detections": method | class | instances | labelled right [Wilson] | then one
// column per outcome seen (labels, "missed").
Table DetectionLabelTable(const std::vector<DetectionLabelScore>& scores);

}  // namespace glassbench::reports

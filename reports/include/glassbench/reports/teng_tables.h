#pragma once
// papers/004 (Teng & Xiao 2014) tables: Table I (objects as rows: instances, correct pose, wrong
// pose, missing, mean fitness in mm) with the published numbers beside, and the segment-labelling
// precision and recall against k of Fig. 8-9 from teng_surface's segment side file.
//
// Table I, here:
//  - an instance is a ground-truth instance with visib_fract >= 0.1 (the BOP targets);
//  - "correct" = ADD < 0.1 d (the paper judged visually; these boxes are not symmetric, and ADD-S
//    accepts a box upside down), ADD-S < 0.1 d and MSSD < 0.1 d counted beside;
//  - wrong = the instance's assigned estimate has a pose that is not correct; missing = none
//    (ScoreDetection's association, criteria.h);
//  - mean fitness (eq. 1, mm) over the correct instances: the method's fitness side values when
//    it gave them, else, for teng_surface's variants (results named "teng-surface..."), the
//    fitness its score encodes (score = 1 / (1 + fitness / mm), engine/methods/teng_surface/).
// Fig. 8-9, here: every detection whose label starts with "segment" is one surface segment with
// its mask and its labels at k = 1, 3, ... ("segment k1 L k3 L ..."; L an obj_id, 0 background).
// Its true label is the object whose visible mask covers >= 50 % of it, else background.
// Per object and k: precision = right / labelled as the object, recall = right / segments of the
// object, each with a Wilson 95 % interval.

#include <filesystem>
#include <optional>
#include <vector>

#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/references.h"
#include "glassbench/reports/report_document.h"

namespace glassbench::reports {

// Table I for every method of `data`, with the published rows of `published` (papers/004/table1)
// when given.
Table TengTable1(const EvaluationData& data, const std::optional<ReferenceTable>& published);

// Segment-labelling precision and recall against k (Fig. 8-9) for every method with segment
// detections, reading the visible masks of `dataset_root` (test split). Empty rows when no method
// has segment detections. Throws Error for a malformed segment label or an unreadable mask.
Table TengSegmentLabelTable(const EvaluationData& data, const std::filesystem::path& dataset_root,
                            std::vector<LinePlot>* plots = nullptr);

// The section "papers/004 Table I" (key teng) holding both, added to `doc` when `references`
// holds papers/004/table1 or a method has segment detections; else nothing.
void AddTengSection(const EvaluationData& data, const std::vector<ReferenceTable>& references,
                    const std::filesystem::path& dataset_root, ReportDocument* doc);

}  // namespace glassbench::reports

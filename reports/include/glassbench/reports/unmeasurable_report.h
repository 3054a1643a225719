#pragma once
// papers/003 (specs/003.md section 5): the classification success of pose-free detections on the
// 3 x 3 grid of Fig. 12. Success (own; the paper defines none): the detection nearest the object's
// axis in the table plane (world z = 0 when the dataset gives camera poses, else the camera
// frame's 3D distance), within max_axis_distance_m, has the instance's material class; no
// detection there is a failure; the other detections of the image are counted as extra.

#include <string>
#include <vector>

#include "glassbench/reports/criteria.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/references.h"
#include "glassbench/reports/report_document.h"

namespace glassbench::reports {

struct ClassificationOptions {
  double max_axis_distance_m = 0.10;  // spec 5: "within 0.10 m"
};

// One judged instance per ground-truth instance of `data` (value = the axis distance of the
// nearest detection, metres, NaN when the image has none). `labels` receives, parallel, the label
// of that detection ("" when none within the distance). Throws Error for an unknown method.
std::vector<JudgedInstance> ScoreClassification(const EvaluationData& data,
                                                const std::string& method,
                                                const ClassificationOptions& options = {},
                                                std::vector<std::string>* labels = nullptr);

// The papers/003 section (only when a method has detections and the scenes carry grid_row and
// grid_col): per method three heat maps (one per material class) and the 3 x 9 table of cells
// with Wilson intervals, with the published cells of papers/003/fig12 beside it when `references`
// holds it. Appended to `doc`; nothing when not applicable.
void AddUnmeasurableSection(const EvaluationData& data,
                            const std::vector<ReferenceTable>& references, ReportDocument* doc);

}  // namespace glassbench::reports

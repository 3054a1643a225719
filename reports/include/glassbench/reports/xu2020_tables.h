#pragma once
// papers/002 (Xu et al. 2020) tables: Table 1 / Table 3 as the paper prints them (objects as rows,
// ADD-S < 0.1 d in %), every method of the run as a column with its Wilson 95 % interval beside
// the published columns, and the 3DoF rotation accuracy of section 4.5 (ADD-S < 0.1 d with the
// estimated translation replaced by the ground truth's, PoseErrors::adds_rotation) with the ADD-S
// AUC over 0-0.10 m per method.

#include <vector>

#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/references.h"
#include "glassbench/reports/report_document.h"

namespace glassbench::reports {

// Objects (rows: "cup", ..., "all") x (the published columns of `published`, if any, then one
// column per method): ADD-S < 0.1 d in %, Wilson 95 % intervals on ours.
Table Xu2020AccuracyTable(const EvaluationData& data, const ReferenceTable* published,
                          const std::string& id);

// Per method, all objects: ADD-S < 0.1 d, the rotation-only ADD-S < 0.1 d (3DoF) and the ADD-S
// AUC over 0-0.10 m.
Table Xu2020RotationTable(const EvaluationData& data);

// The section "papers/002 Tables 1 and 3" (key xu2020), added when `references` holds
// papers/002/table1 or papers/002/table3 or `wanted` (the report names the section).
void AddXu2020Section(const EvaluationData& data, const std::vector<ReferenceTable>& references,
                      bool wanted, ReportDocument* doc);

}  // namespace glassbench::reports

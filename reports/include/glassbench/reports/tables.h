#pragma once
// Presentation of scores (scores.h) and the papers' criteria (criteria.h) as report_document.h
// values: tables, line plots, heat maps and bar charts. Nothing here computes a metric; every
// number comes from the result structs. Column names say what a number is and its unit ("mean abs
// te, successes (cm)"). Rates are printed with their Wilson 95 % interval; NaN and empty sets print
// as missing cells.
//
// Rows are ordered as the results are given (methods) and by obj_id; every per-object table has a
// text column "object" (ObjectInfo::name, or "obj_000001"), and its pooled row is "all", so that
// published numbers can be placed beside ours with AppendPublishedColumn.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "glassbench/reports/criteria.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/report_document.h"
#include "glassbench/reports/scores.h"

namespace glassbench::reports {

using ObjectInfos = std::map<int, ObjectInfo>;  // EvaluationData::objects (names)

// papers/000 Fig. 8 per method and object: instances, found, success rate (te < 2 cm) with
// interval, mean absolute and relative translation error over the successes and over all found
// instances (cm). Per method one row "all" (pooled over instances) and one "mean" (unweighted mean
// of the object rows, as the paper's "mean" row).
Table PoseAccuracyTable(const std::vector<LysenkovResult>& results, const ObjectInfos& objects);

// BOP19 per method: a row "all" (the pooled AR) and one per object: targets, AR_MSSD, AR_MSPD and
// their mean (BOP19's AR also averages AR_VSD, which glassbench does not compute).
Table Bop19Table(const std::vector<Bop19Summary>& results, const ObjectInfos& objects);

// BOP24 per method: a row "all" (mAP) and one per object (AP averaged over the thresholds):
// targets, (m)AP_MSSD, (m)AP_MSPD.
Table Bop24Table(const std::vector<Bop24Summary>& results, const ObjectInfos& objects);

enum class ConfusionValues { kCounts, kRowNormalized };
// A confusion matrix as a heat map: rows actual, columns predicted (+ "none"); counts (0 decimals)
// or row- normalised fractions (2 decimals, colour scale [0, 1], NaN for rows without instances).
Heatmap ConfusionHeatmap(const ConfusionMatrix& matrix, ConfusionValues values, std::string id,
                         std::string title);

// papers/001 Table 1 per method: transparent instances, accuracy, opaque instances, miss.
Table TransparencyRecognitionTable(const std::vector<TransparencyRecognition>& results);

// papers/002 Tables 1 and 3 per method and object (+ "all"): instances, accuracy ADD-S < 0.1 d with
// interval, AUC of the accuracy-threshold curve over 0-0.10 m.
Table AddSAccuracyTable(const std::vector<AddSResult>& results, const ObjectInfos& objects);

// papers/002 Fig. 8: accuracy against the ADD-S threshold (m), one series per method named "METHOD
// (AUC 0.85)"; all objects pooled, or one object when obj_id is given.
LinePlot AccuracyThresholdPlot(const std::vector<AddSResult>& results,
                               std::optional<int> obj_id = std::nullopt,
                               std::string id = "adds_accuracy_threshold",
                               std::string title = "Accuracy-threshold curve (ADD-S)");

// papers/004 Table I per method and object (+ "all"): instances, correct pose, wrong pose, missing,
// correct rate with interval, mean fitness (mm).
Table DetectionTable(const std::vector<DetectionResult>& results, const ObjectInfos& objects);

// papers/002 Table 2 per method: rows "per image", "per instance" and "stage: NAME"; count, mean,
// median, min, max (s).
Table TimingTable(const std::vector<TimingSummary>& results);

// Success rate per value of factor `key` (FactorValue): categories in NaturalLess order, one series
// per method (order of first appearance), Wilson intervals.
BarChart FactorBarChart(const std::vector<JudgedInstance>& instances, const std::string& key,
                        const FactorOptions& options, std::string id, std::string title);

// Success rate per object (rows, per method) and value of factor `key` (columns, NaturalLess
// order), with Wilson intervals, a last column pooling every value; papers/000 Fig. 12's layout
// (object x background). An object without instances at a value has an empty cell.
Table ObjectFactorTable(const std::vector<JudgedInstance>& instances, const std::string& key,
                        const FactorOptions& options, std::string id, std::string title);

// papers/003 Fig. 12: success rate per grid cell from the factors "grid_row" (rows) and "grid_col"
// (columns), values as found in the data (NaturalLess order), NaN for a cell without instances;
// colour scale [0, 1]. Instances without both factors are left out; only `method`'s when it is not
// empty.
Heatmap GridSuccessHeatmap(const std::vector<JudgedInstance>& instances, std::string id,
                           std::string title, const std::string& method = "");

// Appends a column `column` of published numbers (Cell::Published) to `table`: each row gets
// values[key] where key is the row's text in column `key_column`; rows without a value get a
// missing cell. Throws Error when the table has no column `key_column`.
void AppendPublishedColumn(Table& table, const std::string& column,
                           const std::map<std::string, double>& values,
                           const std::string& key_column = "object", int decimals = 2);

}  // namespace glassbench::reports

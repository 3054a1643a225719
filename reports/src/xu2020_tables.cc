#include "glassbench/reports/xu2020_tables.h"

#include <string>

#include "glassbench/reports/criteria.h"

namespace glassbench::reports {
namespace {

Cell Percent(const Rate& r) {
  if (r.trials == 0) return Cell::Text("");
  return Cell::Rate(100.0 * r.value, Interval{100.0 * r.ci.lo, 100.0 * r.ci.hi}, 1);
}

std::string ObjectName(const EvaluationData& data, int obj_id) {
  const auto it = data.objects.find(obj_id);
  return it == data.objects.end() || it->second.name.empty() ? "obj_" + std::to_string(obj_id)
                                                             : it->second.name;
}

}  // namespace

Table Xu2020AccuracyTable(const EvaluationData& data, const ReferenceTable* published,
                          const std::string& id) {
  Table table;
  table.id = id;
  table.title = published ? published->title + ": ours beside the published"
                          : "ADD-S < 0.1 d per object (papers/002 Table 1 layout)";
  table.caption =
      "ADD-S < 10 % of the diameter, in %, missing estimates failing; ours with the Wilson 95 % "
      "interval, published numbers in italics (their source: the reference file " +
      std::string(published ? published->id : "none") + ").";
  table.columns = {"object"};
  if (published) {
    for (const std::string& c : published->columns) table.columns.push_back(c + " (published)");
  }
  std::vector<AddSResult> scores;
  for (const MethodResults& m : data.methods) {
    table.columns.push_back(m.name);
    scores.push_back(ScoreAddS(data, m.name));
  }
  std::vector<std::pair<std::string, std::optional<int>>> rows;
  for (const auto& [obj_id, info] : data.objects)
    rows.emplace_back(ObjectName(data, obj_id), obj_id);
  rows.emplace_back("all", std::nullopt);
  for (const auto& [name, obj_id] : rows) {
    bool has = !obj_id.has_value();
    for (const AddSResult& s : scores) has = has || s.per_object.count(*obj_id) > 0;
    if (!has) continue;
    std::vector<Cell> row = {Cell::Text(name)};
    if (published) {
      for (std::size_t c = 0; c < published->columns.size(); ++c) {
        const std::optional<double> v = published->Number(name, published->columns[c]);
        row.push_back(v ? Cell::Published(*v, 1) : Cell::Text(""));
      }
    }
    for (const AddSResult& s : scores) {
      if (!obj_id) {
        row.push_back(Percent(s.overall));
        continue;
      }
      const auto it = s.per_object.find(*obj_id);
      row.push_back(it == s.per_object.end() ? Cell::Text("") : Percent(it->second));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

Table Xu2020RotationTable(const EvaluationData& data) {
  Table table;
  table.id = "xu2020_rotation";
  table.title = "3DoF rotation accuracy and AUC (papers/002 section 4.5, Fig. 8-9)";
  table.caption =
      "All objects. ADD-S < 0.1 d and, rotation only, the same with the estimated translation "
      "replaced by the ground truth's (the paper's 3DoF figures: 95.2 % full, 83.9 % w/o normal, "
      "92.0 % w/o plane), in % with Wilson 95 % intervals; AUC of the ADD-S accuracy over "
      "absolute thresholds 0-0.10 m (published: 0.89 full, 0.86 w/o normal, 0.86 w/o plane, 0.76 "
      "w/o UV).";
  table.columns = {"method", "instances", "ADD-S < 0.1 d [%]",
                   "3DoF: rotation-only ADD-S < 0.1 d [%]", "AUC (ADD-S 0-0.10 m)"};
  AddSOptions rotation;
  rotation.rotation_only = true;
  for (const MethodResults& m : data.methods) {
    const AddSResult full = ScoreAddS(data, m.name);
    const AddSResult rot = ScoreAddS(data, m.name, rotation);
    table.rows.push_back({Cell::Text(m.name), Cell::Number(full.overall.trials, 0),
                          Percent(full.overall), Percent(rot.overall),
                          Cell::Number(full.overall_curve.auc, 3)});
  }
  return table;
}

void AddXu2020Section(const EvaluationData& data, const std::vector<ReferenceTable>& references,
                      bool wanted, ReportDocument* doc) {
  const ReferenceTable* table1 = nullptr;
  const ReferenceTable* table3 = nullptr;
  for (const ReferenceTable& r : references) {
    if (r.id == "papers/002/table1") table1 = &r;
    if (r.id == "papers/002/table3") table3 = &r;
  }
  if (!table1 && !table3 && !wanted) return;
  Section section;
  section.title = "papers/002 Tables 1 and 3 (Xu 2020)";
  section.text =
      "Our variants as columns beside the published ones. Variants named oracle read ground truth "
      "(instance masks, normals or ideal depth) in place of the paper's trained networks: their "
      "numbers are upper bounds of the paper's system, so compare orderings and differences "
      "between columns, not absolute values.";
  if (table1) section.tables.push_back(Xu2020AccuracyTable(data, table1, "xu2020_table1"));
  if (table3) section.tables.push_back(Xu2020AccuracyTable(data, table3, "xu2020_table3"));
  if (!table1 && !table3)
    section.tables.push_back(Xu2020AccuracyTable(data, nullptr, "xu2020_accuracy"));
  section.tables.push_back(Xu2020RotationTable(data));
  doc->sections.push_back(std::move(section));
}

}  // namespace glassbench::reports

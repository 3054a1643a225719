#include "glassbench/reports/unmeasurable_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <fstream>
#include <nlohmann/json.hpp>
#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/csv.h"

#include "glassbench/datasets/error.h"
#include "glassbench/reports/report_writers.h"
#include "glassbench/reports/tables.h"

namespace glassbench::reports {
namespace {

// The rows and columns of papers/003/fig12 ("front left" ...: grid_row 0 = front, grid_col 0 =
// left as seen from the sensor).
const char* kRowNames[] = {"front", "middle", "back"};
const char* kColNames[] = {"left", "centre", "right"};

// The reference's row key of a material class.
std::string ReferenceRowOf(datasets::MaterialClass c) {
  switch (c) {
    case datasets::MaterialClass::kOpaque:
      return "non-transparent";
    case datasets::MaterialClass::kPartlyTransparent:
      return "partly transparent";
    case datasets::MaterialClass::kTransparent:
      return "transparent";
  }
  return "";
}

bool HasGrid(const EvaluationData& data) {
  return std::any_of(data.gt.begin(), data.gt.end(), [](const GtRecord& g) {
    return g.factors.contains("grid_row") && g.factors.contains("grid_col");
  });
}

// papers/003 Fig. 6 analog from a learned table (OUT/learn/NAME/table.csv beside the run's
// dataset): mean g left and right per R2 bin of 0.1 m for R1 bins of +-0.15 m about 0.9, 1.2, 1.5,
// 1.8 m, |theta| < 5 deg; the analytic (n + 1) min(w + 4, n / 2), w = f b R2 / (R1 (R1 + R2)) at
// the bin's R1 (f of the dataset, b = 0.075 m: the Kinect v1 preset) overlaid.
std::optional<LinePlot> ShadowTablePlot(const std::filesystem::path& table, double f_px,
                                        const std::string& name) {
  if (!std::filesystem::exists(table)) return std::nullopt;
  datasets::CsvReader reader(
      table,
      {{"r1_m,r2_m,theta_deg,window_px,g_left_px,g_right_px,sigma_left_px,sigma_right_px"}, false});
  struct Row {
    double r1, r2, theta, g_left, g_right;
  };
  std::vector<Row> rows;
  int window = 24;
  datasets::CsvRow row;
  while (reader.Next(&row)) {
    datasets::CheckCsvFieldCount(row, 8);
    Row r;
    r.r1 = datasets::ParseCsvDouble(row.fields[0], row.where, "r1_m");
    r.r2 = datasets::ParseCsvDouble(row.fields[1], row.where, "r2_m");
    r.theta = datasets::ParseCsvDouble(row.fields[2], row.where, "theta_deg");
    window = datasets::ParseCsvInt(row.fields[3], row.where, "window_px");
    r.g_left = datasets::ParseCsvDouble(row.fields[4], row.where, "g_left_px");
    r.g_right = row.fields[5].empty()
                    ? std::nan("")
                    : datasets::ParseCsvDouble(row.fields[5], row.where, "g_right_px");
    rows.push_back(r);
  }
  LinePlot plot;
  plot.id = "fig6_" + IdSafe(name);
  plot.title = "Fig. 6 analog: unmeasured pixels g against R2 (" + name + ")";
  plot.x_label = "R2 (m)";
  plot.y_label = "g (px)";
  const double bin = 0.1;
  for (const double r1 : {0.9, 1.2, 1.5, 1.8}) {
    std::map<int, std::pair<double, int>> left, right;
    for (const Row& r : rows) {
      if (std::abs(r.r1 - r1) > 0.15 || std::abs(r.theta) >= 5.0) continue;
      const int k = static_cast<int>(std::floor(r.r2 / bin));
      left[k].first += r.g_left;
      ++left[k].second;
      if (std::isfinite(r.g_right)) {
        right[k].first += r.g_right;
        ++right[k].second;
      }
    }
    char label[64];
    std::snprintf(label, sizeof(label), "R1 %.1f m", r1);
    Series l{std::string("learned left, ") + label, {}, {}};
    Series rr{std::string("learned right, ") + label, {}, {}};
    Series a{std::string("analytic left, ") + label, {}, {}};
    for (const auto& [k, v] : left) {
      l.x.push_back((k + 0.5) * bin);
      l.y.push_back(v.first / v.second);
    }
    for (const auto& [k, v] : right) {
      rr.x.push_back((k + 0.5) * bin);
      rr.y.push_back(v.first / v.second);
    }
    for (int k = 0; k < 14; ++k) {
      const double r2 = (k + 0.5) * bin;
      const double w = f_px * 0.075 * r2 / (r1 * (r1 + r2));
      a.x.push_back(r2);
      a.y.push_back((window + 1) * std::min(w + (w > 1.0 ? 4.0 : 0.0), window / 2.0));
    }
    if (!l.x.empty()) plot.series.push_back(std::move(l));
    if (!rr.x.empty()) plot.series.push_back(std::move(rr));
    plot.series.push_back(std::move(a));
  }
  return plot;
}

// The occupancy grids of a run (OUT/occupancy/LABEL/SCENE.json beside its dataset, written by
// unmeasurable_area/multiview) against the ground-truth solid: voxel centres within r_outer(z) of
// the object's profile of revolution (the largest vertex radius about its up axis in 2 mm slabs),
// placed by the scene's first image (world_from_cam x cam_from_obj).
void AddOccupancy(const EvaluationData& data, Section* section) {
  const std::filesystem::path root =
      std::filesystem::path(data.dataset).parent_path() / "occupancy";
  if (!std::filesystem::is_directory(root)) return;
  std::vector<std::filesystem::path> files;
  for (const auto& label : std::filesystem::directory_iterator(root)) {
    if (!label.is_directory()) continue;
    for (const auto& f : std::filesystem::directory_iterator(label.path()))
      if (f.path().extension() == ".json") files.push_back(f.path());
  }
  if (files.empty()) return;
  std::sort(files.begin(), files.end());
  std::optional<datasets::BopDataset> dataset;
  try {
    dataset = datasets::BopDataset::Open(data.dataset);
  } catch (const Error&) {
    return;
  }
  Table table;
  table.id = "fig13_occupancy";
  table.title = "Fig. 13 analog: the occupancy grid against the ground-truth solid";
  table.caption =
      "IoU of the transparent voxels (P > 0.5, a candidate in >= min_candidate_views views) with "
      "the solid after k views, and the distance in the table plane from their centroid to the "
      "object's axis after all views (mm).";
  const std::vector<int> ks = {1, 2, 3, 4, 6, 12};
  table.columns = {"method", "scene", "views"};
  for (int k : ks) table.columns.push_back("IoU k=" + std::to_string(k));
  table.columns.insert(table.columns.end(),
                       {"voxels found", "voxels solid", "centroid error (mm)", "revised"});
  LinePlot plot;
  plot.id = "fig13_iou_views";
  plot.title = "Occupancy IoU against the number of views";
  plot.x_label = "views";
  plot.y_label = "IoU";
  plot.y_min = 0.0;
  plot.y_max = 1.0;
  for (const std::filesystem::path& file : files) {
    nlohmann::json j;
    std::ifstream(file) >> j;
    const int scene = j.at("scene_id").get<int>();
    const auto gt = std::find_if(data.gt.begin(), data.gt.end(),
                                 [&](const GtRecord& g) { return g.scene_id == scene; });
    if (gt == data.gt.end() || !gt->world_from_cam) continue;
    const datasets::Rigid3d world_from_obj = *gt->world_from_cam * gt->cam_from_obj;
    const datasets::Rigid3d obj_from_world = world_from_obj.Inverse();
    const datasets::ObjectModel model = dataset->LoadModel(gt->obj_id);
    const Eigen::Vector3d up = model.up_axis_in_obj.normalized();
    const double slab = 0.002;
    std::map<int, double> r_outer;
    for (const Eigen::Vector3d& v : model.mesh.vertices) {
      const double h = v.dot(up);
      const double r = (v - h * up).norm();
      const int s = static_cast<int>(std::floor(h / slab));
      r_outer[s] = std::max(r_outer[s], r);
    }
    const Eigen::Vector3d origin(j.at("origin")[0].get<double>(), j.at("origin")[1].get<double>(),
                                 j.at("origin")[2].get<double>());
    const double voxel = j.at("voxel_m").get<double>();
    const int nx = j.at("dims")[0].get<int>(), ny = j.at("dims")[1].get<int>(),
              nz = j.at("dims")[2].get<int>();
    auto centre = [&](int i) {
      return Eigen::Vector3d(
          origin + voxel * Eigen::Vector3d(i % nx + 0.5, (i / nx) % ny + 0.5, i / (nx * ny) + 0.5));
    };
    std::vector<char> solid(static_cast<std::size_t>(nx) * ny * nz, 0);
    int solid_n = 0;
    for (int i = 0; i < nx * ny * nz; ++i) {
      const Eigen::Vector3d p = obj_from_world * centre(i);
      const double h = p.dot(up);
      const auto it = r_outer.find(static_cast<int>(std::floor(h / slab)));
      if (it != r_outer.end() && (p - h * up).norm() <= it->second) {
        solid[static_cast<std::size_t>(i)] = 1;
        ++solid_n;
      }
    }
    auto iou = [&](const nlohmann::json& list) {
      int inter = 0, n = 0;
      for (const auto& v : list) {
        ++n;
        inter += solid[v.get<std::size_t>()];
      }
      const int uni = n + solid_n - inter;
      return uni == 0 ? std::nan("") : static_cast<double>(inter) / uni;
    };
    const std::string label = file.parent_path().filename().string();
    std::vector<Cell> row = {Cell::Text(label), Cell::Number(scene, 0),
                             Cell::Number(j.at("views").get<int>(), 0)};
    Series series{label + " scene " + std::to_string(scene), {}, {}};
    for (int k : ks) {
      const std::string key = std::to_string(k);
      if (j.at("transparent_after_views").contains(key)) {
        const double value = iou(j.at("transparent_after_views").at(key));
        row.push_back(Cell::Number(value));
        series.x.push_back(k);
        series.y.push_back(value);
      } else {
        row.push_back(Cell::Text(""));
      }
    }
    const nlohmann::json& found = j.at("transparent");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& v : found) sum += centre(v.get<int>());
    const Eigen::Vector3d axis = world_from_obj.translation;
    row.push_back(Cell::Number(static_cast<double>(found.size()), 0));
    row.push_back(Cell::Number(solid_n, 0));
    row.push_back(
        found.empty()
            ? Cell::Text("none")
            : Cell::Number(
                  1000.0 * (sum / static_cast<double>(found.size()) - axis).head<2>().norm(), 1));
    row.push_back(Cell::Number(j.at("revised_partly_to_opaque").get<int>(), 0));
    table.rows.push_back(std::move(row));
    plot.series.push_back(std::move(series));
  }
  if (table.rows.empty()) return;
  section->tables.push_back(std::move(table));
  section->line_plots.push_back(std::move(plot));
}

}  // namespace

std::vector<JudgedInstance> ScoreClassification(const EvaluationData& data,
                                                const std::string& method,
                                                const ClassificationOptions& options,
                                                std::vector<std::string>* labels) {
  const auto m = std::find_if(data.methods.begin(), data.methods.end(),
                              [&](const MethodResults& r) { return r.name == method; });
  if (m == data.methods.end()) throw Error("ScoreClassification", "unknown method " + method);
  std::map<std::pair<int, int>, std::vector<const datasets::Detection*>> by_image;
  for (const datasets::Detection& d : m->detections) {
    if (d.position_in_cam) by_image[{d.scene_id, d.im_id}].push_back(&d);
  }
  std::vector<JudgedInstance> out;
  if (labels) labels->clear();
  for (const GtRecord& g : data.gt) {
    JudgedInstance j;
    j.outcome.method = method;
    j.outcome.gt = g;
    j.outcome.object_name = ObjectLabel(data, g.obj_id);
    const auto info = data.objects.find(g.obj_id);
    if (info != data.objects.end()) j.outcome.diameter = info->second.diameter;
    const Eigen::Vector3d axis_in_cam = g.cam_from_obj.translation;
    double best = std::numeric_limits<double>::infinity();
    const datasets::Detection* nearest = nullptr;
    for (const datasets::Detection* d : by_image[{g.scene_id, g.im_id}]) {
      double distance = 0.0;
      if (g.world_from_cam) {
        const Eigen::Vector3d a = *g.world_from_cam * axis_in_cam;
        const Eigen::Vector3d b = *g.world_from_cam * *d->position_in_cam;
        distance = std::hypot(a.x() - b.x(), a.y() - b.y());  // in the table plane z = 0
      } else {
        distance = (axis_in_cam - *d->position_in_cam).norm();
      }
      if (distance < best) {
        best = distance;
        nearest = d;
      }
    }
    std::string label;
    if (nearest != nullptr) j.value = best;
    if (nearest != nullptr && best <= options.max_axis_distance_m) {
      label = nearest->label;
      j.success =
          info != data.objects.end() && label == datasets::ToString(info->second.material_class);
    }
    if (labels) labels->push_back(label);
    out.push_back(std::move(j));
  }
  return out;
}

void AddUnmeasurableSection(const EvaluationData& data,
                            const std::vector<ReferenceTable>& references, ReportDocument* doc) {
  if (!HasGrid(data)) {
    Section occupancy{"Classification per grid cell (papers/003): multi-view occupancy",
                      "papers/003 section VI, eq. 2: the transparent region of the multi-view "
                      "occupancy grid against the ground-truth solid.",
                      {},
                      {},
                      {},
                      {},
                      {}};
    AddOccupancy(data, &occupancy);
    if (!occupancy.tables.empty()) doc->sections.push_back(std::move(occupancy));
    return;
  }
  const ReferenceTable* published = nullptr;
  for (const ReferenceTable& r : references) {
    if (r.id == "papers/003/fig12") published = &r;
  }
  Section section{
      "Classification per grid cell (papers/003, Fig. 12)",
      "Success: the detection nearest the object's axis in the table plane, within 0.10 m, has "
      "the object's material class (own criterion: the paper defines none); no detection there "
      "is a failure. Rows front (nearest the sensor) to back, columns left to right as seen "
      "from the sensor; rates with Wilson 95 % intervals. Published cells (papers/003/fig12) are "
      "the three statements of the paper's text; the rest of its bar graphs is unreadable.",
      {},
      {},
      {},
      {},
      {}};
  const datasets::MaterialClass classes[] = {datasets::MaterialClass::kOpaque,
                                             datasets::MaterialClass::kPartlyTransparent,
                                             datasets::MaterialClass::kTransparent};
  for (const MethodResults& m : data.methods) {
    if (m.detections.empty()) continue;
    std::vector<std::string> labels;
    const std::vector<JudgedInstance> judged = ScoreClassification(data, m.name, {}, &labels);
    Table table;
    table.id = "fig12_" + IdSafe(m.name);
    table.title = "Fig. 12 cells: " + m.name;
    table.caption =
        "Success rate per cell and object class [Wilson 95 %]; 'published' rows: the paper's "
        "text.";
    table.columns = {"class"};
    for (const char* r : kRowNames)
      for (const char* c : kColNames) table.columns.push_back(std::string(r) + " " + c);
    for (const datasets::MaterialClass cls : classes) {
      std::vector<JudgedInstance> of_class;
      for (const JudgedInstance& j : judged) {
        const auto info = data.objects.find(j.outcome.gt.obj_id);
        if (info != data.objects.end() && info->second.material_class == cls) of_class.push_back(j);
      }
      if (of_class.empty()) continue;
      Heatmap h = GridSuccessHeatmap(
          of_class, "fig12_" + IdSafe(m.name) + "_" + std::string(datasets::ToString(cls)),
          "Success per cell, " + ReferenceRowOf(cls) + ": " + m.name, m.name);
      section.heatmaps.push_back(std::move(h));
      std::vector<Cell> row = {Cell::Text(ReferenceRowOf(cls))};
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
          int successes = 0, trials = 0;
          for (const JudgedInstance& j : of_class) {
            const auto& f = j.outcome.gt.factors;
            if (f.contains("grid_row") && f.contains("grid_col") &&
                f.at("grid_row") == std::to_string(r) && f.at("grid_col") == std::to_string(c)) {
              ++trials;
              successes += j.success ? 1 : 0;
            }
          }
          const Rate rate = MakeRate(successes, trials);
          row.push_back(trials == 0 ? Cell::Text("") : Cell::Rate(rate.value, rate.ci));
        }
      }
      table.rows.push_back(std::move(row));
      if (published) {
        if (const ReferenceRow* ref = published->FindRow(ReferenceRowOf(cls))) {
          std::vector<Cell> prow = {Cell::Text(ReferenceRowOf(cls) + " (published)")};
          for (const ReferenceValue& v : ref->values) {
            Cell cell = v.number ? Cell::Published(*v.number, v.decimals) : Cell::Text(v.text);
            cell.published = v.number.has_value() || !v.text.empty();
            prow.push_back(cell);
          }
          prow.resize(table.columns.size(), Cell::Text(""));
          table.rows.push_back(std::move(prow));
        }
      }
    }
    // What the detections nearest the axis said, per class (the confusion behind the rates).
    Table confusion;
    confusion.id = "fig12_labels_" + IdSafe(m.name);
    confusion.title = "Labels of the detection nearest the axis: " + m.name;
    confusion.caption =
        "Instances per object class and label ('none': no detection within 0.10 m).";
    confusion.columns = {"class",       "instances", "opaque", "partly_transparent",
                         "transparent", "none"};
    for (const datasets::MaterialClass cls : classes) {
      std::map<std::string, int> counts;
      int n = 0;
      for (std::size_t i = 0; i < judged.size(); ++i) {
        const auto info = data.objects.find(judged[i].outcome.gt.obj_id);
        if (info == data.objects.end() || info->second.material_class != cls) continue;
        ++n;
        ++counts[labels[i].empty() ? "none" : labels[i]];
      }
      if (n == 0) continue;
      std::vector<Cell> row = {Cell::Text(ReferenceRowOf(cls)), Cell::Number(n, 0)};
      for (const char* l : {"opaque", "partly_transparent", "transparent", "none"})
        row.push_back(Cell::Number(counts[l], 0));
      confusion.rows.push_back(std::move(row));
    }
    section.tables.push_back(std::move(table));
    section.tables.push_back(std::move(confusion));
  }
  AddOccupancy(data, &section);
  if (section.tables.empty()) return;
  // The learned tables of the run (learn stages) beside its dataset: the Fig. 6 analog.
  const std::filesystem::path learn = std::filesystem::path(data.dataset).parent_path() / "learn";
  if (std::filesystem::is_directory(learn) && !data.gt.empty()) {
    std::vector<std::filesystem::path> tables;
    for (const auto& entry : std::filesystem::directory_iterator(learn))
      if (std::filesystem::exists(entry.path() / "table.csv")) tables.push_back(entry.path());
    std::sort(tables.begin(), tables.end());
    for (const std::filesystem::path& t : tables) {
      if (auto plot = ShadowTablePlot(t / "table.csv", data.gt.front().intrinsics.fx,
                                      t.filename().string()))
        section.line_plots.push_back(std::move(*plot));
    }
  }
  doc->sections.push_back(std::move(section));
}

}  // namespace glassbench::reports

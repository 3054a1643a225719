#include <algorithm>
#include <iomanip>
#include <memory>
#include <ostream>
#include <vector>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/error.h"
#include "glassbench/datasets/kd_tree.h"
#include "glassbench/datasets/mesh_ops.h"
#include "glassbench/datasets/object_library.h"
#include "glassbench/scenarios/commands.h"

namespace glassbench::scenarios {

int ModelsList(std::ostream& out) {
  out << std::left << std::setw(4) << "id" << std::setw(20) << "name" << std::setw(12) << "paper"
      << std::setw(20) << "class" << std::setw(13) << "diameter_mm"
      << "description\n";
  for (const datasets::ObjectLibraryEntry& entry : datasets::ListLibraryObjects()) {
    const datasets::ObjectModel model = datasets::MakeLibraryObject(entry.name);
    out << std::left << std::setw(4) << model.id << std::setw(20) << entry.name << std::setw(12)
        << entry.paper << std::setw(20) << datasets::ToString(model.material_class) << std::setw(13)
        << std::fixed << std::setprecision(1) << model.diameter * 1000.0 << entry.description
        << "\n";
  }
  return 0;
}

int ModelsExport(const std::filesystem::path& dir, const std::vector<std::string>& names,
                 std::ostream& out) {
  std::vector<std::string> chosen = names;
  if (chosen.empty()) {
    for (const datasets::ObjectLibraryEntry& entry : datasets::ListLibraryObjects())
      chosen.push_back(entry.name);
  }
  // Build every model before writing any file: a typo in the last name must not leave a partial
  // export.
  std::vector<datasets::ObjectModel> models;
  for (const std::string& name : chosen) {
    if (std::count(chosen.begin(), chosen.end(), name) > 1)
      throw Error(name, "given twice (each object is exported once)");
    models.push_back(datasets::MakeLibraryObject(name));
  }
  datasets::WriteModels(dir, models);
  out << "exported " << models.size() << " models to " << (dir / "models").string()
      << " (models_info.json, "
      << "models_glassbench.json) and " << (dir / "models_eval").string() << "\n";
  return 0;
}

namespace {

// Distances from each of `queries` to the nearest of `points`, metres; with `skip_self` (queries
// are the points themselves) to the nearest other point: the spacing of a cloud.
std::vector<double> NearestDistances(const std::vector<Eigen::Vector3d>& queries,
                                     const std::vector<Eigen::Vector3d>& points,
                                     bool skip_self = false) {
  datasets::PointsAdaptor<3> adaptor{&points};
  datasets::KdTree<3> tree(3, adaptor);
  const std::size_t k = skip_self ? 2 : 1;
  std::vector<double> d;
  d.reserve(queries.size());
  for (const Eigen::Vector3d& q : queries) {
    std::uint32_t index[2] = {0, 0};
    double squared[2] = {0.0, 0.0};
    if (tree.knnSearch(q.data(), k, index, squared) == k) d.push_back(std::sqrt(squared[k - 1]));
  }
  return d;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

}  // namespace

int ModelsCapture(const ModelsCaptureOptions& options, std::ostream& out) {
  if (options.names.empty()) throw Error("models capture", "name at least one object");
  std::string why;
  if (!options.capture.IsValid(&why)) throw Error("models capture", why);
  const sim::SensorRig sensor = sim::MakeSensorPreset(options.sensor);
  std::vector<datasets::ObjectModel> exact, captured;
  for (const std::string& name : options.names) {
    if (std::count(options.names.begin(), options.names.end(), name) > 1)
      throw Error(name, "given twice (each object is captured once)");
    exact.push_back(datasets::MakeLibraryObject(name));
  }
  out << "object               triangles  points  spacing_mm p10/p50/p90  diameter_mm (exact)  "
         "capture->exact mean/p95 mm  exact->capture mean/p95 mm  exact within 2 voxels\n";
  for (const datasets::ObjectModel& model : exact) {
    sim::CaptureReport report;
    captured.push_back(sim::CaptureModel(model, sensor, options.capture, &report));
    const datasets::ObjectModel& c = captured.back();
    // The exact surface densely sampled (0.2 mm spacing on a 100 cm^2 object), so that point
    // distances stand for surface distances well below a voxel.
    const std::vector<Eigen::Vector3d> surface = datasets::SampleSurface(model.mesh, 200000, 1);
    const std::vector<double> to_exact = NearestDistances(c.mesh.vertices, surface);
    const std::vector<double> to_capture = NearestDistances(
        datasets::SampleSurface(model.mesh, 20000, 2), datasets::SampleSurface(c.mesh, 200000, 3));
    const double near = 2.0 * options.capture.voxel_size;
    const double covered = static_cast<double>(std::count_if(to_capture.begin(), to_capture.end(),
                                                             [&](double d) { return d <= near; })) /
                           static_cast<double>(to_capture.size());
    const std::vector<double> spacing = NearestDistances(c.mesh.vertices, c.mesh.vertices, true);
    out << std::left << std::setw(21) << model.name << std::setw(11) << report.triangles
        << std::setw(8) << report.points << std::fixed << std::setprecision(2)
        << Percentile(spacing, 0.1) * 1e3 << " / " << Percentile(spacing, 0.5) * 1e3 << " / "
        << std::setw(9) << Percentile(spacing, 0.9) * 1e3 << std::setprecision(1) << std::setw(6)
        << c.diameter * 1e3 << "(" << std::setw(6) << model.diameter * 1e3 << ")       "
        << std::setprecision(2) << std::setw(5) << Mean(to_exact) * 1e3 << " / " << std::setw(20)
        << Percentile(to_exact, 0.95) * 1e3 << std::setw(5) << Mean(to_capture) * 1e3 << " / "
        << std::setw(20) << Percentile(to_capture, 0.95) * 1e3 << std::setprecision(3) << covered
        << "\n";
  }
  datasets::WriteModels(options.out, captured);
  out << "captured " << captured.size() << " models (" << options.capture.views << " views"
      << (options.capture.base == sim::CaptureBase::kClosed ? " x 2 rings" : "") << ", "
      << options.capture.voxel_size * 1e3 << " mm voxels, base "
      << sim::ToString(options.capture.base) << ", scale error " << options.capture.scale_error
      << (options.capture.points > 0
              ? ", resampled to " + std::to_string(options.capture.points) + " points"
              : std::string())
      << ", sensor " << options.sensor << ") to " << (options.out / "models").string() << "\n";
  return 0;
}

}  // namespace glassbench::scenarios

#include <algorithm>
#include <iomanip>
#include <ostream>

#include "glassbench/datasets/bop_dataset.h"
#include "glassbench/datasets/error.h"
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

}  // namespace glassbench::scenarios

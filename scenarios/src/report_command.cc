#include <ostream>

#include "glassbench/datasets/error.h"
#include "glassbench/reports/evaluation.h"
#include "glassbench/reports/report_writers.h"
#include "glassbench/reports/standard_report.h"
#include "glassbench/scenarios/commands.h"

namespace glassbench::scenarios {

int ReportCommand(const ReportCommandOptions& options, std::ostream& out) {
  // Parse everything the user typed before reading anything.
  const std::vector<reports::ReportFormat> formats = reports::ParseReportFormats(options.formats);
  if (options.overlays < 0)
    throw Error("--overlays", "must be >= 0 (got " + std::to_string(options.overlays) + ")");
  const reports::EvaluationData data = reports::ReadEvaluation(options.evaluation);
  reports::StandardReportOptions report_options;
  report_options.references = options.references;
  report_options.overlays = options.overlays;
  report_options.title = options.title;
  report_options.sections = options.sections;
  const reports::ReportDocument document = reports::BuildStandardReport(data, report_options);
  const std::filesystem::path dir =
      options.out.empty() ? options.evaluation / "report" : options.out;
  reports::WriteReport(document, dir, formats);
  out << "wrote the report of " << data.methods.size() << " method(s) to " << dir.string() << " (";
  for (std::size_t i = 0; i < formats.size(); ++i)
    out << (i ? ", " : "") << reports::ToString(formats[i]);
  out << ")\n";
  return 0;
}

}  // namespace glassbench::scenarios

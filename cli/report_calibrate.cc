// The report body of a calibrate run (being written: this first version shows the inputs only).
#include "cli/report_kinds.h"

namespace tdb::cli::report {

KindReport CalibrateReport(const std::filesystem::path& /*folder*/, const Study& study, const Json& summary) {
  KindReport report;
  if (summary.empty()) report.missing.push_back("summary.json (the run did not finish)");
  report.body = "<h2>Inputs</h2>\n" + InputsHtml(study);
  return report;
}

}  // namespace tdb::cli::report

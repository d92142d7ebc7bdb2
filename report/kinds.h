// The body of each study kind's design-review report, built from what its run wrote in the folder. Each one
// lists in `missing` what an interrupted run did not write and shows what it did; none throws for a missing
// file (only PlotError when gnuplot is absent).
#ifndef TDB_REPORT_KINDS_H_
#define TDB_REPORT_KINDS_H_

#include <filesystem>
#include <string>
#include <vector>

#include "report/gnuplot.h"
#include "report/html.h"
#include "cli/study_loader.h"

namespace tdb::report {

struct KindReport {
  std::string body;                  // HTML sections (<h2>...) between the title block and the provenance
  int plots = 0;                     // SVG plots in the body
  std::vector<std::string> missing;  // files the run did not write, each with what that costs the report
};

// The paper's six panels of one drop (Figures 5 and 6) from its timeseries.csv: (a) z, (b) axial force,
// (c) orbit with the clearance circle, (d) radial force, (e) rotor/ring/whirl speeds, (f) temperatures (when
// the thermal model was on: five panels without it).
std::vector<std::string> DropPlots(const Table& series, double radial_clearance_m);

// The clearance circle for an orbit plot [mm], dashed red.
PlotSeries ClearanceCircle(double radial_clearance_m);

// `summary` is the run's summary.json, or an empty object when it is missing (then `missing` names it).
KindReport SimulateReport(const std::filesystem::path& folder, const Study& study, const Json& summary);
KindReport SweepReport(const std::filesystem::path& folder, const Study& study, const Json& summary);
KindReport OptimizeReport(const std::filesystem::path& folder, const Study& study, const Json& summary);
KindReport CalibrateReport(const std::filesystem::path& folder, const Study& study, const Json& summary);

}  // namespace tdb::report

#endif  // TDB_REPORT_KINDS_H_

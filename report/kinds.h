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

// The panels of one drop from its timeseries.csv: the paper's six (Figures 5 and 6) (a) z, (b) axial force,
// (c) orbit in the bore (relative to the inner ring) with the clearance circle, (d) radial force, (e)
// rotor/ring/whirl speeds, (f) temperatures with the lubricant's limit (when the thermal model was on); then
// (c') the excursion from the housing axis against the gaps the study gives (docs/MODEL.md §13), (g) the
// largest raceway pressure and (h) P0/C0 of the bearing set against their limits (docs/MODEL.md §12).
std::vector<std::string> DropPlots(const Table& series, const Study& study);

// The journal centre relative to the inner ring (x - ring_x, y - ring_y) [mm] at `rows` of a drop's time series:
// the orbit in the bore, which the clearance circle bounds (the ring moves with the compliant support).
PlotSeries OrbitInBore(const Table& series, const std::vector<std::size_t>& rows, const std::string& title,
                       const std::string& style);

// The clearance circle for an orbit plot [mm], dashed red.
PlotSeries ClearanceCircle(double radial_clearance_m);

// One channel over the whole drop in `bins` equal stretches of time: per stretch its last value, and the least and
// largest value in it (from the envelope columns NAME_min, NAME_max where a row has them, the value otherwise),
// so that a peak of a few samples shows however long the drop. Stretches without a row are left out.
// `time_scale` scales t (s -> min), `scale` and `offset` the channel. (The whole drop of report/simulate.cc and the
// overlaid drops of report/compare.cc.)
struct Binned {
  std::vector<double> t, value, lo, hi;
};
Binned BinChannel(const Table& series, const std::string& name, double time_scale, double scale, double offset,
                  std::size_t bins);

// `summary` is the run's summary.json, or an empty object when it is missing (then `missing` names it).
KindReport SimulateReport(const std::filesystem::path& folder, const Study& study, const Json& summary);
KindReport SweepReport(const std::filesystem::path& folder, const Study& study, const Json& summary);
KindReport OptimizeReport(const std::filesystem::path& folder, const Study& study, const Json& summary);
// The Pareto section of an optimize report ("" when the run computed no front); adds its plots to `plots`.
std::string ParetoHtml(const Study& study, const Json& optimize, int* plots);
KindReport CalibrateReport(const std::filesystem::path& folder, const Study& study, const Json& summary);
// How a calibrate report shows a channel of SI unit `si`: its values (a displacement in µm, a force in kN, a
// temperature in °C, a time in ms) and its differences (residuals, offsets, RMS: no temperature offset, forces in N,
// where the sensor noise is). Other units as they stand.
DisplayUnit ValueUnit(const std::string& si);
DisplayUnit DifferenceUnit(const std::string& si);
// The "Leave-one-drop-out validation" section of a calibrate report from summary.json's "calibrate" object and
// validation.csv ("" when the summary has no validation); adds its plots to `plots`, a missing validation.csv to
// `missing` (report/calibrate_validation.cc).
std::string CalibrateValidationHtml(const std::filesystem::path& folder, const Json& calibrate, int* plots,
                                    std::vector<std::string>* missing);

}  // namespace tdb::report

#endif  // TDB_REPORT_KINDS_H_

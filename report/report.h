// The design-review report: DIR/report.html, one self-contained file (plots inline as SVG, no external fonts,
// scripts or links, print-friendly) built from what a run wrote in DIR, so that `tdb report DIR` rebuilds it
// for a finished or an interrupted run.
#ifndef TDB_REPORT_REPORT_H_
#define TDB_REPORT_REPORT_H_

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace tdb::cli {
struct Comparison;  // cli/compare_run.h
}

namespace tdb::report {

// The PDF of the report could not be printed (Chromium missing or failing); report.html itself is written.
class PdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReportOutcome {
  std::filesystem::path path;         // DIR/report.html
  std::vector<std::string> missing;   // what the run did not write (the report says so in its text too)
  int plots = 0;                      // SVG plots in the report
};

// The paper report.html is laid out on in print and report.pdf is printed on: A4 (210 × 297 mm) or US Letter.
enum class Paper { kA4, kLetter };

// Builds and writes DIR/report.html (atomically) for a run of any kind, finished or interrupted, its print layout
// on `paper`. Throws PlotError when gnuplot is missing (naming the package), InputError when DIR holds no run at
// all (no study.yaml).
ReportOutcome BuildReport(const std::filesystem::path& run_folder, Paper paper = Paper::kA4);

// Builds and writes OUT/report.html (atomically) of `tdb compare`: the runs side by side (cli/compare_run.h),
// the drops overlaid from their time series. Throws PlotError when gnuplot is missing.
ReportOutcome BuildCompareReport(const cli::Comparison& comparison, const std::filesystem::path& out,
                                 Paper paper = Paper::kA4);

// Prints report.html to report.pdf beside it through headless Chromium, on the paper and with the page header and
// numbers of its @page rule (BuildReport); returns the PDF's path. Throws PdfError.
bool PdfPrinterAvailable();
std::filesystem::path PrintReportPdf(const std::filesystem::path& report_html);

}  // namespace tdb::report

#endif  // TDB_REPORT_REPORT_H_

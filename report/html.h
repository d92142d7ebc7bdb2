// Building blocks of the design-review report shared by every study kind: reading what a run wrote, HTML
// escaping and number formatting, the verdict table, the inputs table, time-series files and the page frame.
// Each kind's body lives in its own file (simulate.cc, sweep.cc, optimize.cc, calibrate.cc); report.cc puts the
// page together. The reports are the edge's too: they read what the command line wrote, with its vocabulary.
#ifndef TDB_REPORT_HTML_H_
#define TDB_REPORT_HTML_H_

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/study_loader.h"
#include "report/report.h"

namespace tdb::report {

using namespace ::tdb::cli;
using Json = nlohmann::json;

// The whole file, or nothing when it cannot be opened.
std::optional<std::string> ReadText(const std::filesystem::path& path);

// summary.json (or any JSON file) parsed; nothing when missing or not JSON (an interrupted run).
std::optional<Json> ReadJson(const std::filesystem::path& path);

// Lower-case hex SHA-256 of a text, for the report's provenance.
std::string Sha256Hex(const std::string& text);

// Text for HTML: & < > " escaped.
std::string Escape(std::string_view text);

// A number for a table: 4 significant digits after scaling, "n/a" for null or non-finite.
std::string Number(const Json& value, double scale = 1.0);
std::string Number(double value, double scale = 1.0);

// A numeric JSON member, NaN when absent or null.
double NumberOr(const Json& object, const std::string& name);

// A CSV as the run writes it (timeseries.csv, evaluations.csv, fit traces): a header of `name [unit]` (the
// unit dropped from the name), then rows of numbers; '#' lines are skipped, text cells read as NaN.
struct Table {
  std::vector<std::string> names;
  std::vector<std::string> units;  // the header's unit of each column ("" when it gives none)
  std::vector<std::vector<double>> columns;
  const std::vector<double>* Column(const std::string& name) const;
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};
Table ParseCsv(const std::string& text);

// A column scaled (e.g. m -> mm) and offset, at the kept rows (see Thin in gnuplot.h).
std::vector<double> Pick(const std::vector<double>& column, const std::vector<std::size_t>& rows, double scale,
                         double offset = 0.0);

// A quantity as the report shows it: shown = SI * scale + offset, labelled `name` ("mm", "r/min", "°C").
struct DisplayUnit {
  std::string name;
  double scale = 1.0;
  double offset = 0.0;
  double Shown(double si) const { return si * scale + offset; }
};

// The display form of a study-file unit (study/units.h: "mm", "um", "rpm", "kN", "MPa", "ms", "degC", ...),
// labelled as a reader writes it (µm, r/min, °C); throws std::logic_error for a name units.h does not know.
DisplayUnit ShownIn(std::string_view unit);

// A DisplayUnit for an SI unit name as it stands ("N/m", "" -> "-"): scale 1.
DisplayUnit AsSi(std::string_view si_unit);

// The value of a model key in a study (SI), NaN for a key that is not numeric.
double StudyValue(const Study& study, const std::string& key);

enum class Verdict { kPass, kWarn, kFail, kUnknown };
const char* VerdictText(Verdict verdict);  // "pass", "review", "fail", "not judged" (also the cell's CSS class)

// Escaped text whose key names (materials.max_end_face_power_density) may break after each '.' and '_' that a
// lowercase letter follows, so that a narrow column wraps them there.
std::string EscapeWithNameBreaks(const std::string& text);

struct Check {
  std::string what, value, limit;
  Verdict verdict;
  std::string note;
};
std::string ChecksHtml(const std::vector<Check>& checks);

// The rows of a "verdicts" array as the run wrote it (study/verdicts.h, cli/json_codec.h): the report judges
// nothing itself. Empty when `verdicts` is not an array (a folder of an earlier version).
std::vector<Check> ChecksOfVerdicts(const Json& verdicts);

// Every model key with its value, unit and where it came from (the study, or the default's source).
std::string InputsHtml(const Study& study);

// <figure>s in a flex box, one per SVG.
std::string PlotsHtml(const std::vector<std::string>& svgs);

// The box an incomplete run's report opens with, listing what is missing; "" when nothing is.
std::string MissingHtml(const std::vector<std::string>& missing);

// The provenance table: tool version and git revision, study.yaml hash, run date, command line, build date.
std::string ProvenanceHtml(const Json& summary, const std::string& study_text);

// A text as a CSS string, quoted: quotes, backslashes, control characters and '<' escaped.
std::string CssString(std::string_view text);

// What the printed report shows around its pages: the paper, and the running header of every page (left and
// right: the study and the run's date); the footer numbers the pages ("page 2 of 9").
struct PrintedPage {
  Paper paper = Paper::kA4;
  std::string header_left, header_right;
};

// The @page rule of `page`: its size, margins and the margin boxes with the header and the page numbers.
std::string PageStyle(const PrintedPage& page);

// The complete page around a body: DOCTYPE, inline print-friendly CSS, no external resource.
std::string PageHtml(const std::string& title, const std::string& body, const PrintedPage& page = {});

}  // namespace tdb::report

#endif  // TDB_REPORT_HTML_H_

#include "cli/report.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <openssl/evp.h>

#include "cli/atomic_file.h"
#include "cli/gnuplot.h"
#include "cli/study_loader.h"
#include "cli/study_schema.h"

namespace tdb::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::optional<std::string> ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string Escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A number for a table: 4 significant digits, "n/a" for null or non-finite.
std::string Number(const Json& value, double scale = 1.0) {
  if (!value.is_number()) return "n/a";
  const double v = value.get<double>() * scale;
  return std::isfinite(v) ? fmt::format("{:.4g}", v) : "n/a";
}

// timeseries.csv as written by the run: a header of `name [unit]`, then numbers.
struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  const std::vector<double>* Column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return &columns[i];
    return nullptr;
  }
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};

Table ParseTimeSeries(const std::string& text) {
  Table table;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return table;
  std::istringstream header(line);
  std::string cell;
  while (std::getline(header, cell, ',')) table.names.push_back(cell.substr(0, cell.find(" [")));
  table.columns.resize(table.names.size());
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::vector<double> values;
    while (std::getline(row, cell, ',')) values.push_back(std::strtod(cell.c_str(), nullptr));
    if (values.size() != table.names.size()) break;  // a torn last line cannot happen (atomic), but be safe
    for (std::size_t c = 0; c < values.size(); ++c) table.columns[c].push_back(values[c]);
  }
  return table;
}

// A column scaled (e.g. m -> mm) and thinned to the plotted rows.
std::vector<double> Pick(const std::vector<double>& column, const std::vector<std::size_t>& rows, double scale,
                         double offset = 0.0) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (std::size_t r : rows) out.push_back(column[r] * scale + offset);
  return out;
}

enum class Verdict { kPass, kWarn, kFail, kUnknown };

struct Check {
  std::string what, value, limit;
  Verdict verdict;
  std::string note;
};

const char* VerdictText(Verdict v) {
  switch (v) {
    case Verdict::kPass: return "pass";
    case Verdict::kWarn: return "review";
    case Verdict::kFail: return "fail";
    case Verdict::kUnknown: return "n/a";
  }
  return "n/a";
}

double StudyValue(const Study& study, const std::string& key) {
  const KeySpec* spec = FindKey(key);
  const KeyValue value = spec ? spec->get(study.parameters) : std::nullopt;
  return value ? *value : std::nan("");
}

std::vector<Check> SimulateChecks(const Study& study, const Json& summary) {
  std::vector<Check> checks;
  const Json& m = summary.value("metrics", Json::object());
  auto number = [&](const char* name) { return m.contains(name) && m[name].is_number() ? m[name].get<double>() : std::nan(""); };

  const double stress = number("peak_contact_stress_Pa");
  const double allowable = StudyValue(study, "materials.allowable_contact_stress");
  checks.push_back({"peak contact stress", fmt::format("{:.4g} MPa", stress / 1e6), fmt::format("≤ {:.4g} MPa (materials.allowable_contact_stress)", allowable / 1e6),
                    !std::isfinite(stress) ? Verdict::kUnknown : stress <= allowable ? Verdict::kPass : Verdict::kFail,
                    "Hertz line contact of journal in bore at the peak radial force, or the end-face pressure at the peak axial force"});

  const double limit = StudyValue(study, "thermal.runaway_temperature");
  double hottest = std::nan("");
  std::string node;
  if (m.contains("max_temperature_K") && m["max_temperature_K"].is_object()) {
    for (const auto& [name, value] : m["max_temperature_K"].items())
      if (value.is_number() && !(value.get<double>() <= hottest)) hottest = value.get<double>(), node = name;
  }
  checks.push_back({"highest temperature", std::isfinite(hottest) ? fmt::format("{:.1f} °C ({})", hottest - 273.15, node) : "n/a (thermal model off)",
                    fmt::format("≤ {:.1f} °C (thermal.runaway_temperature)", limit - 273.15),
                    !std::isfinite(hottest) ? Verdict::kUnknown : hottest <= limit ? Verdict::kPass : Verdict::kFail, ""});

  const bool runaway = m.value("thermal_runaway", false);
  checks.push_back({"thermal runaway", runaway ? fmt::format("detected at {} s", Number(m.value("thermal_runaway_time_s", Json()))) : "none", "none",
                    runaway ? Verdict::kFail : Verdict::kPass,
                    "a node at its limit, or the inner ring heating faster and faster while the thermally induced load carries >= 10 % of the bearing load"});

  const std::string whirl = m.value("whirl_state", std::string("n/a"));
  const Verdict whirl_verdict = whirl == "synchronous_whirl" ? Verdict::kPass
                                : whirl == "subsynchronous_whip" || whirl == "backward_whirl" ? Verdict::kFail
                                                                                                : Verdict::kWarn;
  checks.push_back({"settled whirl state", whirl, "synchronous_whirl", whirl_verdict,
                    "whip slides continuously: larger radial force and heat (paper §3)"});

  const double residual = number("energy_residual");
  checks.push_back({"energy audit residual", fmt::format("{:.2g}", residual), "≤ 1e-6",
                    !std::isfinite(residual) ? Verdict::kUnknown : residual <= 1e-6 ? Verdict::kPass : Verdict::kWarn,
                    "E_kin + E_pot + E_elastic + dissipated work against E(0), over the energy the drop brings"});
  return checks;
}

std::string ChecksHtml(const std::vector<Check>& checks) {
  std::string html = "<table class=\"checks\"><tr><th>check</th><th>value</th><th>limit</th><th>verdict</th><th>note</th></tr>\n";
  for (const Check& c : checks)
    html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"{}\">{}</td><td class=\"note\">{}</td></tr>\n",
                        Escape(c.what), Escape(c.value), Escape(c.limit), VerdictText(c.verdict), VerdictText(c.verdict),
                        Escape(c.note));
  return html + "</table>\n";
}

std::string HeadlineHtml(const Json& m) {
  struct Row { const char* label; const char* key; double scale; const char* unit; };
  const Row rows[] = {
      {"first axial impact", "first_axial_impact_s", 1e3, "ms"},
      {"peak axial contact force", "peak_axial_force_N", 1e-3, "kN"},
      {"… at", "peak_axial_force_time_s", 1e3, "ms"},
      {"peak radial contact force", "peak_radial_force_N", 1e-3, "kN"},
      {"… at", "peak_radial_force_time_s", 1e3, "ms"},
      {"settled radial force (mean)", "settled_radial_force_N", 1e-3, "kN"},
      {"settled orbit radius", "orbit_radius_m", 1e3, "mm"},
      {"settled whirl speed", "whirl_speed_rad_s", 1.0, "rad/s"},
      {"settled rotor speed", "rotor_speed_rad_s", 1.0, "rad/s"},
      {"whirl ratio", "whirl_ratio", 1.0, ""},
      {"directivity index", "directivity_index", 1.0, ""},
      {"radial contact fraction", "radial_contact_fraction", 1.0, ""},
      {"ring spin-up time (from first impact)", "ring_spinup_time_s", 1e3, "ms"},
      {"peak radial contact stress", "peak_radial_contact_stress_Pa", 1e-6, "MPa"},
      {"peak end-face pressure", "peak_axial_contact_pressure_Pa", 1e-6, "MPa"},
      {"inner-ring heating rate (settle window)", "inner_ring_heating_rate_K_per_s", 1.0, "K/s"},
      {"peak thermally induced load", "peak_thermal_load_N", 1e-3, "kN"},
  };
  std::string html = "<table><tr><th>metric</th><th>value</th><th>unit</th></tr>\n";
  for (const Row& r : rows)
    html += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n", Escape(r.label),
                        Number(m.value(r.key, Json()), r.scale), r.unit);
  html += fmt::format("<tr><td>whirl state</td><td class=\"num\">{}</td><td></td></tr>\n",
                      Escape(m.value("whirl_state", std::string("n/a"))));
  return html + "</table>\n";
}

std::string EnergyHtml(const Json& m) {
  std::string html = "<table><tr><th>mechanism</th><th>dissipated [J]</th></tr>\n";
  if (m.contains("dissipated_energy_J"))
    for (const auto& [name, value] : m["dissipated_energy_J"].items())
      html += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td></tr>\n", Escape(name), Number(value));
  if (m.contains("temperature_rise_K")) {
    html += "</table>\n<table><tr><th>node</th><th>temperature rise [K]</th><th>highest [°C]</th></tr>\n";
    for (const auto& [name, value] : m["temperature_rise_K"].items())
      html += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n", Escape(name),
                          Number(value), m["max_temperature_K"].contains(name) && m["max_temperature_K"][name].is_number()
                                             ? fmt::format("{:.1f}", m["max_temperature_K"][name].get<double>() - 273.15)
                                             : "n/a");
  }
  return html + "</table>\n";
}

// Every model key with its value, unit and where it came from: the study (differs from the default) or the
// default's own source, as the key registry states it.
std::string InputsHtml(const Study& study) {
  std::string html = "<table class=\"inputs\"><tr><th>key</th><th>value</th><th>unit</th><th>source</th></tr>\n";
  for (const KeySpec& spec : ModelKeys()) {
    const KeyValue value = spec.get(study.parameters);
    const bool user = value != spec.Default();
    const std::string source = user ? "study (differs from the default)" : "default: " + spec.meaning;
    html += fmt::format("<tr{}><td>{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"note\">{}</td></tr>\n",
                        user ? " class=\"user\"" : "", Escape(spec.key), Escape(FormatValue(spec, value)),
                        Escape(std::string(spec.SiUnit())), Escape(source));
  }
  return html + "</table>\n";
}

std::string SolverHtml(const Json& m) {
  std::string html = "<table><tr><th>solver statistic</th><th>value</th></tr>\n";
  if (m.contains("solver"))
    for (const auto& [name, value] : m["solver"].items())
      html += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td></tr>\n", Escape(name), Number(value));
  return html + "</table>\n";
}

// The paper's six panels (Figures 5 and 6) from the time series.
std::vector<std::string> SimulatePlots(const Table& series, const Study& study) {
  std::vector<std::string> svgs;
  const std::vector<double>* t = series.Column("t");
  if (!t || t->empty()) return svgs;
  const std::vector<std::size_t> rows = Thin(series.rows(), 3000);
  const std::vector<double> time = Pick(*t, rows, 1.0);
  auto line = [&](const std::string& name, double scale, const std::string& title) {
    const std::vector<double>* column = series.Column(name);
    PlotSeries s;
    if (column) s.columns = {time, Pick(*column, rows, scale)};
    s.title = title;
    return s;
  };
  auto render = [&](Plot plot) { svgs.push_back(RenderSvg(plot)); };

  render({"(a) rotor axial displacement", "t [s]", "z [mm]", {line("z", 1e3, "journal z")}, "", 640, 380});
  render({"(b) axial contact force on the inner ring", "t [s]", "F_a [kN]", {line("axial_force", 1e-3, "axial force")}, "", 640, 380});

  // (c) orbit with the clearance circle
  {
    Plot orbit{"(c) radial orbit of the journal centre", "x [mm]", "y [mm]", {}, "set size ratio -1", 520, 480};
    PlotSeries path;
    if (series.Column("x") && series.Column("y"))
      path.columns = {Pick(*series.Column("x"), rows, 1e3), Pick(*series.Column("y"), rows, 1e3)};
    path.title = "journal centre";
    path.style = "lines lw 0.8";
    PlotSeries circle;
    const double c = StudyValue(study, "tdb.radial_clearance") * 1e3;
    std::vector<double> cx, cy;
    for (int k = 0; k <= 180; ++k) cx.push_back(c * std::cos(k * M_PI / 90)), cy.push_back(c * std::sin(k * M_PI / 90));
    circle.columns = {cx, cy};
    circle.title = fmt::format("radial clearance {:.3g} mm", c);
    circle.style = "lines lw 1.5 dt 2 lc rgb '#cc0000'";
    orbit.series = {path, circle};
    render(orbit);
  }
  render({"(d) radial contact force on the inner ring", "t [s]", "F_r [kN]", {line("radial_force", 1e-3, "radial force")}, "", 640, 380});
  {
    PlotSeries whirl = line("whirl_speed", 1.0, "whirl");
    whirl.style = "lines lw 0.8";
    render({"(e) rotation speeds", "t [s]", "speed [rad/s]",
            {line("rotor_speed", 1.0, "rotor"), line("ring_speed", 1.0, "inner ring"), whirl}, "set key bottom right", 640, 380});
  }
  if (series.Column("T_inner_ring")) {
    Plot temperatures{"(f) temperatures of the heat network", "t [s]", "temperature [°C]", {}, "set key top left", 640, 380};
    for (const char* node : {"rotor", "inner_ring", "balls", "outer_ring", "housing"})
      temperatures.series.push_back(line(std::string("T_") + node, 1.0, node));
    for (PlotSeries& s : temperatures.series)
      for (double& v : s.columns[1]) v -= 273.15;
    render(temperatures);
  }
  return svgs;
}

std::string Now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  return text;
}

const char* kStyle = R"(
body { font-family: Helvetica, Arial, sans-serif; color: #222; max-width: 1100px; margin: 2em auto; padding: 0 1em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { font-size: 1.25em; border-bottom: 1px solid #bbb; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; } th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.num { text-align: right; font-variant-numeric: tabular-nums; } td.note { color: #555; font-size: 0.92em; }
td.pass { background: #d8f0d8; font-weight: bold; } td.fail { background: #f6d0d0; font-weight: bold; } td.review { background: #fbeec8; font-weight: bold; }
tr.user td { background: #eef4ff; } .plots { display: flex; flex-wrap: wrap; gap: 8px; } figure { margin: 0; flex: 1 1 520px; } .plots svg { width: 100%; height: auto; }
.missing { background: #fbeec8; border: 1px solid #e0c060; padding: 0.5em 1em; } .meta { color: #555; }
@media print { body { margin: 0; max-width: none; } h2 { page-break-after: avoid; } .plots svg { page-break-inside: avoid; } table { page-break-inside: auto; } tr { page-break-inside: avoid; } }
)";

}  // namespace

std::string Sha256Hex(const std::string& text) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(text.data(), text.size(), digest, &length, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

ReportOutcome BuildReport(const fs::path& folder) {
  ReportOutcome outcome;
  outcome.path = folder / "report.html";
  const std::optional<std::string> study_text = ReadText(folder / "study.yaml");
  if (!study_text) throw InputError((folder / "study.yaml").string() + ": cannot open: no run in this folder");
  const Study study = LoadStudyFile((folder / "study.yaml").string());
  if (study.kind != StudyKind::kSimulate)
    throw ReportUnavailable(std::string("the design-review report of a ") + StudyKindName(study.kind) +
                            " study is not in this version yet (simulate runs have theirs)");

  const std::optional<std::string> summary_text = ReadText(folder / "summary.json");
  Json summary = Json::object();
  if (summary_text) summary = Json::parse(*summary_text, nullptr, false);
  if (!summary_text || summary.is_discarded()) {
    outcome.missing.push_back("summary.json (the run did not finish: no metrics, no verdicts)");
    summary = Json::object();
  }
  const std::optional<std::string> series_text = ReadText(folder / "timeseries.csv");
  if (!series_text) outcome.missing.push_back("timeseries.csv (no plots)");
  const Json metrics = summary.value("metrics", Json::object());

  std::string body;
  body += fmt::format("<h1>Touchdown drop: {}</h1>\n<p class=\"meta\">{}</p>\n", Escape(study.name), Escape(study.description));
  body += fmt::format("<p>Kind: <b>{}</b> · status: <b>{}</b>{}</p>\n", StudyKindName(study.kind),
                      Escape(summary.value("status", std::string("unfinished"))),
                      summary.value("message", std::string()).empty() ? "" : " · " + Escape(summary.value("message", std::string())));
  if (!outcome.missing.empty()) {
    body += "<div class=\"missing\"><b>This run is incomplete.</b> Missing:<ul>";
    for (const std::string& m : outcome.missing) body += "<li>" + Escape(m) + "</li>";
    body += "</ul>What is shown below is what the run wrote.</div>\n";
  }
  body += "<h2>Verdicts</h2>\n";
  body += metrics.empty() ? std::string("<p>No verdicts: the run wrote no metrics.</p>\n") : ChecksHtml(SimulateChecks(study, summary));
  if (!metrics.empty()) body += "<h2>Headline results</h2>\n" + HeadlineHtml(metrics);
  if (series_text) {
    const std::vector<std::string> svgs = SimulatePlots(ParseTimeSeries(*series_text), study);
    outcome.plots = static_cast<int>(svgs.size());
    body += "<h2>Drop history (the paper's Figures 5 and 6)</h2>\n<div class=\"plots\">\n";
    for (const std::string& svg : svgs) body += "<figure>" + svg + "</figure>\n";
    body += "</div>\n";
  }
  if (!metrics.empty()) body += "<h2>Where the energy went, and the heat</h2>\n" + EnergyHtml(metrics);
  body += "<h2>Inputs</h2>\n<p>Every key of the effective study, SI units. Highlighted rows differ from the default.</p>\n" +
          InputsHtml(study);
  if (!metrics.empty()) body += "<h2>Solver</h2>\n" + SolverHtml(metrics);
  const Json tool = summary.value("tool", Json::object());
  body += "<h2>Provenance</h2>\n<table>\n";
  body += fmt::format("<tr><td>tool</td><td>tdb {} (git {})</td></tr>\n", Escape(tool.value("version", std::string("?"))),
                      Escape(tool.value("git", std::string("?"))));
  body += fmt::format("<tr><td>input (study.yaml) SHA-256</td><td><code>{}</code></td></tr>\n", Sha256Hex(*study_text));
  body += fmt::format("<tr><td>run date</td><td>{}</td></tr>\n", Escape(summary.value("date", std::string("not recorded"))));
  body += fmt::format("<tr><td>command line</td><td><code>{}</code></td></tr>\n", Escape(summary.value("command_line", std::string("not recorded"))));
  body += fmt::format("<tr><td>report built</td><td>{}</td></tr>\n</table>\n", Now());

  const std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>tdb report: " +
                           Escape(study.name) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n" + body +
                           "</body>\n</html>\n";
  WriteFileAtomically(outcome.path, html);
  return outcome;
}

}  // namespace tdb::cli

// The report of `tdb compare` (cli/compare_run.h): finished runs side by side, the page a design review puts on
// the screen. Per group of drops: which drops they are and their verdict, the inputs that differ (or that all are
// equal), every verdict side by side, every metric with its difference against the first drop, and the drops
// overlaid (radial and axial force, the orbit in the bore, rotor and ring speed, temperatures). A decimated long
// drop is drawn as the band from least to largest over equal stretches of time with its value, its orbit over the
// impact phase, which it keeps at full resolution.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cli/atomic_file.h"
#include "cli/compare_run.h"
#include "cli/version.h"
#include "report/kinds.h"
#include "report/report.h"

namespace tdb::report {
namespace {

namespace fs = std::filesystem;

constexpr double kZeroCelsius = 273.15;  // [K]

// one colour per drop, the first (the reference) grey
const char* const kColours[] = {"#6b7280", "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2"};
const char* Colour(std::size_t drop) { return kColours[drop % (sizeof kColours / sizeof kColours[0])]; }

// A unit as the report's prose spells it.
std::string Spelt(const std::string& unit) {
  if (unit == "degC") return "°C";
  if (unit == "MPa*m/s") return "MPa·m/s";
  if (unit == "MW/m^2") return "MW/m²";
  if (unit == "N*m") return "N·m";
  return unit;
}

// "0.3 mm", "20 degC (balls)" as the report spells them: each unit word respelt
std::string SpeltValue(const std::string& text) {
  std::string out, word;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && text[i] != ' ') {
      word += text[i];
      continue;
    }
    out += Spelt(word) + (i < text.size() ? " " : "");
    word.clear();
  }
  return out;
}

const char* StateClass(const std::string& state) {
  if (state == "pass") return "pass";
  if (state == "review") return "review";
  if (state == "fail") return "fail";
  return "";
}

std::string StateText(const std::string& state) {
  if (state.empty()) return "–";
  return state == "not_judged" ? "not judged" : state;
}

std::string RunsHtml(const cli::Comparison& c) {
  std::string html = "<table><tr><th>folder</th><th>kind</th><th>study</th><th>status</th><th>what is compared</th></tr>\n";
  for (const cli::ComparedRun& r : c.runs)
    html += fmt::format("<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                        Escape(r.folder.generic_string()), Escape(r.kind), Escape(r.study), Escape(r.status),
                        Escape(r.compared));
  html += "</table>\n";
  for (const std::string& note : c.notes) html += "<p class=\"note\">" + Escape(note) + ".</p>\n";
  return html;
}

// The drops of a group, each with its colour in the plots (and its letter, when the tables head by letters).
std::string DropsHtml(const study::GroupComparison& g) {
  const bool letters = study::HeadingsAreLetters(g.group);
  const std::vector<std::string> heads = study::ColumnHeadings(g.group);
  std::string html = std::string("<table><tr>") + (letters ? "<th>column</th>" : "") +
                     "<th>drop</th><th>what it is</th><th>verdict</th></tr>\n";
  for (std::size_t i = 0; i < g.group.drops.size(); ++i) {
    const study::ComparedDrop& d = g.group.drops[i];
    html += fmt::format("<tr>{}<td><b style=\"color:{}\">■</b> {}</td><td>{}</td><td class=\"{}\">{}</td></tr>\n",
                        letters ? "<td><b>" + Escape(heads[i]) + "</b></td>" : "", Colour(i), Escape(d.label),
                        Escape(d.source), StateClass(d.verdict), Escape(StateText(d.verdict)));
  }
  return html + "</table>\n";
}

std::string HeaderCells(const study::GroupComparison& g) {
  std::string cells;
  for (const std::string& h : study::ColumnHeadings(g.group)) cells += "<th>" + Escape(h) + "</th>";
  return cells;
}

std::string InputsHtml(const study::GroupComparison& g) {
  if (g.inputs.empty())
    return "<p><b>All inputs are equal</b>: every model key and simulation option has the same value in every "
           "drop.</p>\n";
  std::string html = fmt::format("<p>{} input{} differ{} (engineering units; SI beside; <i>derived</i>: the default "
                                 "derived from keys that differ):</p>\n",
                                 g.inputs.size(), g.inputs.size() == 1 ? "" : "s", g.inputs.size() == 1 ? "s" : "");
  html += "<table class=\"inputs\"><tr><th>key</th>" + HeaderCells(g) + "<th>SI [unit]</th></tr>\n";
  for (const study::InputDifference& d : g.inputs) {
    html += "<tr><td>" + Escape(d.key) + (d.derived ? " <i>derived</i>" : "") + "</td>";
    for (const std::string& v : d.values) html += "<td class=\"num\">" + Escape(SpeltValue(v)) + "</td>";
    std::string si;
    for (const std::string& v : d.si) si += (si.empty() ? "" : " / ") + v;
    html += "<td class=\"note\">" + Escape(si) + " [" + Escape(d.si_unit) + "]</td></tr>\n";
  }
  return html + "</table>\n";
}

std::string VerdictsHtml(const study::GroupComparison& g) {
  std::string html = "<table class=\"checks\"><tr><th>verdict</th>" + HeaderCells(g) + "<th>limit</th></tr>\n";
  html += "<tr><td><b>worst</b></td>";
  for (const study::ComparedDrop& d : g.group.drops)
    html += fmt::format("<td class=\"{}\">{}</td>", StateClass(d.verdict), Escape(StateText(d.verdict)));
  html += "<td></td></tr>\n";
  for (const study::VerdictComparison& v : g.verdicts) {
    html += "<tr><td>" + Escape(v.title) + (v.differs ? " <b>(differs)</b>" : "") + "</td>";
    for (std::size_t i = 0; i < v.state.size(); ++i)
      html += fmt::format("<td class=\"{}\">{}<br><span class=\"value\">{}</span></td>", StateClass(v.state[i]),
                          Escape(StateText(v.state[i])), Escape(SpeltValue(v.value_text[i])));
    html += "<td class=\"note\">" + Escape(SpeltValue(v.limit_text)) + "</td></tr>\n";
  }
  return html + "</table>\n";
}

// The metrics of the group that are (`headline`) or are not headline metrics, side by side: the first drop's
// value, then each later drop's with its difference against the first (and in %) in one cell, so that a table of
// several drops stays as wide as the page.
std::string MetricsHtml(const study::GroupComparison& g, bool headline) {
  const std::vector<std::string> heads = study::ColumnHeadings(g.group);
  // three drops or more: smaller, and a difference may wrap before its percentage (never inside a number)
  std::string html = std::string("<table class=\"metrics") + (heads.size() > 2 ? " many" : "") +
                     "\"><tr><th>metric</th><th>unit</th><th>" + Escape(heads.front()) + "</th>";
  for (std::size_t i = 1; i < heads.size(); ++i)
    html += "<th>" + Escape(heads[i]) + "</th><th>" + Escape(heads[i]) + " − " + Escape(heads.front()) + "</th>";
  html += "</tr>\n";
  for (const study::MetricComparison& m : g.metrics) {
    if (m.headline != headline) continue;
    html += fmt::format("<tr{}><td title=\"{}\">{}</td><td>{}</td><td class=\"num\">{}</td>", m.differs ? " class=\"user\"" : "",
                        Escape(m.meaning), EscapeWithNameBreaks(m.name), Escape(Spelt(m.unit)),
                        EscapeWithNameBreaks(m.text.front()));
    for (std::size_t i = 1; i < heads.size(); ++i) {
      if (m.categorical) {
        html += fmt::format("<td class=\"num\">{}</td><td>{}</td>", EscapeWithNameBreaks(m.text[i]),
                            m.text[i] == m.text.front() ? "same" : "<b>changed</b>");
        continue;
      }
      std::string percent = study::ComparePercent(m.percent[i]);
      percent = std::isfinite(m.percent[i]) ? " (" + percent.replace(percent.find(' '), 1, "&nbsp;") + ")" : "";
      html += fmt::format("<td class=\"num\">{}</td><td class=\"num\">{}{}</td>", Escape(m.text[i]),
                          Escape(study::CompareDifference(m.difference[i])), percent);
    }
    html += "</tr>\n";
  }
  return html + "</table>\n";
}

// ---- the drops overlaid

struct Trace {
  std::string label;
  const char* colour = "";
  Table series;
  bool decimated = false;  // a long drop: rows past the impact phase stand for a stretch (full_resolution 0)
  double clearance_m = std::nan("");
};

double Value(const StudyParameters& parameters, const char* key) {
  const KeySpec* spec = FindKey(key);
  const KeyValue value = spec ? spec->get(parameters) : std::nullopt;
  return value ? *value : std::nan("");
}

constexpr std::size_t kBins = 1500;       // equal stretches of time of a decimated drop
constexpr std::size_t kThinRows = 3000;   // rows kept of a drop at full resolution

// One channel of every drop against time: a full-resolution drop as its line, a decimated one as its value over
// equal stretches of time and, with `band` (a force, which changes from one whirl period to the next), the band
// from least to largest in each stretch. A smooth channel (a speed, a temperature) gets no band: over a long
// stretch it would only show the rise within it.
std::vector<PlotSeries> Overlaid(const std::vector<Trace>& traces, const std::string& channel, double scale, double offset,
                                 const std::string& dash, const std::string& suffix, bool band = false) {
  std::vector<PlotSeries> curves;
  for (const Trace& trace : traces) {
    const std::string title = trace.label + suffix;
    // the first drop (the reference) wider, so that a drop on top of it leaves it visible
    const std::string line = fmt::format("lines lw {} {} lc rgb '{}'", &trace == &traces.front() ? 2.5 : 1.2, dash, trace.colour);
    if (!trace.series.Column(channel)) continue;
    if (trace.decimated) {
      const Binned b = BinChannel(trace.series, channel, 1.0, scale, offset, kBins);
      if (band) {
        PlotSeries range;
        range.columns = {b.t, b.lo, b.hi};
        range.using_clause = "1:2:3";
        range.style = fmt::format("filledcurves fs transparent solid 0.25 noborder lc rgb '{}'", trace.colour);
        curves.push_back(range);
      }
      PlotSeries value;
      value.columns = {b.t, b.value};
      value.style = line;
      value.title = title + (band ? " (band: least to largest)" : "");
      curves.push_back(value);
      continue;
    }
    const std::vector<std::size_t> rows = Thin(trace.series.rows(), kThinRows);
    PlotSeries s;
    s.columns = {Pick(*trace.series.Column("t"), rows, 1.0), Pick(*trace.series.Column(channel), rows, scale, offset)};
    s.style = line;
    s.title = title;
    curves.push_back(s);
  }
  return curves;
}

// The rows of a drop's orbit: every row of a drop at full resolution (thinned), the impact phase of a decimated one
// (the rows before its first decimated row: the later ones are a stretch's end values, no path).
std::vector<std::size_t> OrbitRows(const Trace& trace) {
  if (!trace.decimated) return Thin(trace.series.rows(), kThinRows);
  const std::vector<double>& full = *trace.series.Column("full_resolution");
  std::size_t end = 0;
  while (end < full.size() && full[end] >= 0.5) ++end;
  std::vector<std::size_t> rows;
  for (const std::size_t r : Thin(end, kThinRows)) rows.push_back(r);
  return rows;
}

std::vector<std::string> OverlaidPlots(const study::GroupComparison& g, std::vector<std::string>* missing) {
  std::vector<Trace> traces;
  for (std::size_t i = 0; i < g.group.drops.size(); ++i) {
    const study::ComparedDrop& d = g.group.drops[i];
    const std::optional<std::string> text = d.timeseries.empty() ? std::nullopt : ReadText(d.timeseries);
    if (!text) {
      missing->push_back(fmt::format("the time series of {} ({}): not in the plots", d.label, d.source));
      continue;
    }
    Trace t{d.label, Colour(i), ParseCsv(*text), false, Value(d.parameters, "tdb.radial_clearance")};
    if (!t.series.Column("t") || t.series.rows() == 0) {
      missing->push_back(fmt::format("the time series of {} ({}): empty, not in the plots", d.label, d.source));
      continue;
    }
    t.decimated = t.series.Column("full_resolution") != nullptr;
    traces.push_back(std::move(t));
  }
  std::vector<std::string> svgs;
  if (traces.empty()) return svgs;
  const bool any_decimated = std::any_of(traces.begin(), traces.end(), [](const Trace& t) { return t.decimated; });
  const std::string bands = any_decimated ? " (a long drop: its band from least to largest over equal stretches)" : "";

  svgs.push_back(RenderSvg({"radial contact force" + bands, "t [s]", "F_r [kN]",
                            Overlaid(traces, "radial_force", 1e-3, 0, "", "", true), "", kPlotWidthPx, kPlotHeightPx}));
  svgs.push_back(RenderSvg({"axial contact force" + bands, "t [s]", "F_a [kN]",
                            Overlaid(traces, "axial_force", 1e-3, 0, "", "", true), "", kPlotWidthPx, kPlotHeightPx}));
  {
    Plot orbit{std::string("orbit of the journal centre in the bore (relative to the inner ring)") +
                   (any_decimated ? ", a long drop over its impact phase" : ""),
               "x - x_ring [mm]", "y - y_ring [mm]", {}, "set size ratio -1", kPlotWidthPx, kOrbitHeightPx};
    for (const Trace& t : traces)
      orbit.series.push_back(OrbitInBore(t.series, OrbitRows(t), t.label, fmt::format("lines lw 0.7 lc rgb '{}'", t.colour)));
    // one circle per clearance: the same clearance once, in red; different ones in their drop's colour
    std::vector<double> drawn;
    const bool one = std::all_of(traces.begin(), traces.end(), [&](const Trace& t) { return t.clearance_m == traces.front().clearance_m; });
    for (const Trace& t : traces) {
      if (!std::isfinite(t.clearance_m) || std::find(drawn.begin(), drawn.end(), t.clearance_m) != drawn.end()) continue;
      drawn.push_back(t.clearance_m);
      PlotSeries circle = ClearanceCircle(t.clearance_m);
      if (!one) {
        circle.title = t.label + ": " + circle.title;
        circle.style = fmt::format("lines lw 1.5 dt 2 lc rgb '{}'", t.colour);
      }
      orbit.series.push_back(circle);
    }
    svgs.push_back(RenderSvg(orbit));
  }
  {
    std::vector<PlotSeries> curves = Overlaid(traces, "rotor_speed", 1.0 / kRpm, 0, "", " rotor");
    for (PlotSeries& s : Overlaid(traces, "ring_speed", 1.0 / kRpm, 0, "dt 2", " inner ring")) curves.push_back(s);
    svgs.push_back(RenderSvg({"rotor (solid) and inner-ring (dashed) speed", "t [s]", "speed [r/min]", curves,
                              "", kPlotWidthPx, kPlotHeightPx}));
  }
  const bool thermal = std::any_of(traces.begin(), traces.end(), [](const Trace& t) { return t.series.Column("T_inner_ring") != nullptr; });
  if (thermal) {
    std::vector<PlotSeries> curves = Overlaid(traces, "T_inner_ring", 1.0, -kZeroCelsius, "", " inner ring");
    for (PlotSeries& s : Overlaid(traces, "T_balls", 1.0, -kZeroCelsius, "dt 2", " balls")) curves.push_back(s);
    const double lubricant = Value(g.group.drops.front().parameters, "thermal.lubricant_max_temperature");
    const std::vector<double>& t0 = *traces.front().series.Column("t");
    double t_end = t0.back();
    for (const Trace& t : traces) t_end = std::max(t_end, t.series.Column("t")->back());
    // the limit only where a drop comes near it: a line far above the curves would flatten them
    double hottest = -1e300;
    for (const PlotSeries& s : curves)
      if (s.columns.size() >= 2)
        for (const double v : s.columns.back()) hottest = std::max(hottest, v);
    if (std::isfinite(lubricant) && hottest > 0.5 * (lubricant - kZeroCelsius)) {
      PlotSeries limit;
      limit.columns = {{t0.front(), t_end}, {lubricant - kZeroCelsius, lubricant - kZeroCelsius}};
      limit.style = "lines lw 1.5 dt 3 lc rgb '#cc0000'";
      limit.title = fmt::format("lubricant limit {:.0f} °C", lubricant - kZeroCelsius);
      curves.push_back(limit);
    }
    svgs.push_back(RenderSvg({"inner-ring (solid) and ball (dashed) temperature", "t [s]", "temperature [°C]",
                              curves, "", kPlotWidthPx, kPlotHeightPx}));
  }
  return svgs;
}

// page-specific style: the verdicts' values under their state, smaller
const char* kCompareStyle =
    "<style>td .value { font-weight: normal; font-size: 0.85em; color: #333; } table.metrics td { padding: 2px 6px; } table.metrics.many { font-size: 0.8em; }</style>\n";

}  // namespace

ReportOutcome BuildCompareReport(const cli::Comparison& comparison, const fs::path& out, Paper paper) {
  ReportOutcome outcome;
  outcome.path = out / "report.html";
  std::string labels;
  for (const cli::ComparedRun& r : comparison.runs) labels += (labels.empty() ? "" : ", ") + r.folder.generic_string();
  std::string body = kCompareStyle;
  body += "<h1>Comparison of runs</h1>\n<p class=\"meta\">" + Escape(labels) + "</p>\n";
  body += RunsHtml(comparison);
  for (const study::GroupComparison& g : comparison.groups) {
    std::string drops;
    for (const study::ComparedDrop& d : g.group.drops) drops += (drops.empty() ? "" : ", ") + d.label;
    body += fmt::format("<h2>{}: {}</h2>\n", Escape(g.group.title), Escape(drops));
    body += DropsHtml(g);
    body += "<h3>Inputs that differ</h3>\n" + InputsHtml(g);
    body += "<h3>Verdicts</h3>\n" + VerdictsHtml(g);
    body += fmt::format("<h3>Headline metrics</h3>\n<p>Each drop against <b>{}</b>: the difference in the unit shown "
                        "and in % of its value (a difference of °C is one of K); highlighted: the values differ. "
                        "<code>tdb metrics</code> says what each metric is.</p>\n",
                        Escape(g.group.drops.front().label)) +
            MetricsHtml(g, true);
    const std::vector<std::string> svgs = OverlaidPlots(g, &outcome.missing);
    outcome.plots += static_cast<int>(svgs.size());
    if (!svgs.empty())
      body += "<h3>The drops overlaid</h3>\n<p>Each drop in its colour of the table above.</p>\n" + PlotsHtml(svgs);
    body += "<h3>Every other metric</h3>\n" + MetricsHtml(g, false);
  }
  // what a run did not write, before anything else
  if (!outcome.missing.empty()) {
    std::string items;
    for (const std::string& m : outcome.missing) items += "<li>" + Escape(m) + "</li>";
    body = "<div class=\"missing\"><b>Not everything could be compared.</b><ul>" + items + "</ul></div>\n" + body;
  }
  // the provenance of the comparison itself; each run's own is in its folder's report
  const std::string command = cli::CommandLine();
  body += fmt::format("<h2>Provenance</h2>\n<table>\n<tr><td>tool</td><td>tdb {} (git {})</td></tr>\n"
                      "<tr><td>compared</td><td>{}</td></tr>\n<tr><td>command line</td><td><code>{}</code></td></tr>\n"
                      "<tr><td>the same content as data</td><td><code>compare.json</code> beside this page</td></tr>\n</table>\n",
                      Escape(cli::ToolVersion()), Escape(cli::GitRevision()), Escape(cli::RunStartDate()),
                      Escape(command.empty() ? std::string("not recorded") : command));
  const PrintedPage page{paper, "tdb compare: " + labels, "compared " + cli::RunStartDate()};
  WriteFileAtomically(outcome.path, PageHtml("tdb compare: " + labels, body, page));
  return outcome;
}

}  // namespace tdb::report

// The Pareto section of an optimize report (summary.json "optimize.pareto", optim/pareto.h): the front of the
// objective's first metric against the second, with the baseline and the proposed knee, and the table of the
// solves with their designs and the local trade-off.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "report/kinds.h"
#include "study/metric_catalog.h"
#include "study/model_keys.h"

namespace tdb::report {
namespace {

// How a metric is shown: its catalogue unit as the report reads it (m as mm, N as kN, Pa as MPa).
DisplayUnit MetricDisplay(const std::string& metric) {
  const study::MetricInfo* info = study::FindMetricInfo(metric);
  const std::string unit = info ? info->unit : "-";
  if (unit == "m") return ShownIn("mm");
  if (unit == "N") return ShownIn("kN");
  if (unit == "Pa") return ShownIn("MPa");
  if (unit == "K" && metric.rfind("max_temperature_K", 0) == 0) return ShownIn("degC");
  return AsSi(unit == "-" ? "" : unit);
}

// The first metric's value at a point of the run's summary: the first objective term's aggregate.
double FirstTerm(const Json& point, const std::string& metric) {
  return NumberOr(point.value("objective_terms", Json::object()), metric);
}

}  // namespace

std::string ParetoHtml(const Study& study, const Json& o, int* plots) {
  const Json pareto = o.value("pareto", Json::object());
  if (pareto.empty()) return "";
  const std::string first = pareto.value("first_metric", std::string()), second = pareto.value("second_metric", std::string());
  const DisplayUnit u1 = MetricDisplay(first), u2 = MetricDisplay(second);
  const Json points = pareto.value("points", Json::array());
  const int knee = pareto.value("knee", Json()).is_number() ? pareto.value("knee", Json()).get<int>() : -1;

  std::string html = fmt::format(
      "<p>The trade-off between <b>{}</b> ({} of the scenarios) and <b>{}</b> ({} of the scenarios), by the "
      "epsilon-constraint method: the objective minimized again under the study's constraints and {} ≤ ε, for ε "
      "evenly between the two anchors (each objective at its own minimum), each solve warm-started from the best "
      "design known for it. {}. The knee — the point farthest from the line through the front's ends, both "
      "objectives scaled to their ranges; it is the run's optimum in the rest of "
      "this report. {} designs ({} simulated) in {:.1f} s.</p>\n",
      Escape(first), Escape(pareto.value("first_aggregate", std::string("max"))), Escape(second),
      Escape(pareto.value("second_aggregate", std::string("max"))), Escape(second),
      Escape(pareto.value("message", std::string())), Number(pareto.value("evaluations", Json())),
      Number(pareto.value("simulated", Json())), NumberOr(pareto, "wall_time_s"));

  // the plot: the front (sorted along the second objective), the solves off it, the baseline and the knee
  PlotSeries front, off, base, chosen;
  front.columns = off.columns = base.columns = chosen.columns = {{}, {}};
  std::vector<std::pair<double, double>> on;
  for (const Json& p : points) {
    const double x = u2.Shown(NumberOr(p, "second")), y = u1.Shown(NumberOr(p, "first"));
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    if (p.value("on_front", false)) on.emplace_back(x, y);
    else off.columns[0].push_back(x), off.columns[1].push_back(y);
    if (p.value("knee", false)) chosen.columns[0].push_back(x), chosen.columns[1].push_back(y);
  }
  std::sort(on.begin(), on.end());
  for (const auto& [x, y] : on) front.columns[0].push_back(x), front.columns[1].push_back(y);
  const Json baseline = o.value("baseline", Json::object());
  std::vector<double> base_values;
  const Json base_scenarios = baseline.value("scenarios", Json::object());  // named: items() would dangle on a temporary
  for (const auto& [name, scenario] : base_scenarios.items())
    base_values.push_back(NumberOr(scenario.value("metrics", Json::object()), second));
  double base_second = NAN;
  if (!base_values.empty())
    base_second = pareto.value("second_aggregate", std::string("max")) == "mean"
                      ? std::accumulate(base_values.begin(), base_values.end(), 0.0) / base_values.size()
                      : *std::max_element(base_values.begin(), base_values.end());
  const double base_first = FirstTerm(baseline, first);
  if (std::isfinite(base_second) && std::isfinite(base_first))
    base.columns = {{u2.Shown(base_second)}, {u1.Shown(base_first)}};
  front.style = "linespoints lw 2 pt 7 ps 1.0 lc rgb '#1f77b4'";
  front.title = "Pareto front (feasible, not dominated)";
  off.style = "points pt 6 ps 1.2 lc rgb '#999999'";
  off.title = "solve off the front";
  base.style = "points pt 5 ps 1.4 lc rgb '#d62728'";
  base.title = "baseline (the study's initial design)";
  chosen.style = "points pt 9 ps 2.2 lc rgb '#2ca02c'";
  chosen.title = "knee (proposed compromise)";
  Plot plot{"front: " + first + " against " + second, second + " [" + u2.name + "]", first + " [" + u1.name + "]", {},
            "set grid", kPlotWidthPx, kPlotHeightPx};
  for (PlotSeries* s : {&front, &off, &chosen})
    if (!s->columns[0].empty()) plot.series.push_back(*s);
  Plot with_baseline = plot;
  with_baseline.title = "the front and the baseline";
  if (!base.columns[0].empty()) with_baseline.series.push_back(base);
  std::vector<std::string> svgs;
  if (!plot.series.empty()) {
    svgs.push_back(RenderSvg(plot));
    if (!base.columns[0].empty()) svgs.push_back(RenderSvg(with_baseline));
  }
  html += PlotsHtml(svgs);
  *plots += static_cast<int>(svgs.size());

  // the table of the solves
  // short headers (the key without "tdb.", the full key as its tooltip) so that the table fits the page
  html += fmt::format("<table><tr><th>point</th><th>solve</th><th>ε [{}]</th>", Escape(u2.name));
  for (const OptimizeVariableDef& v : study.optimize.variables) {
    const std::string shown = v.key.rfind("tdb.", 0) == 0 ? v.key.substr(4) : v.key;
    html += "<th title=\"" + Escape(v.key) + "\">" + Escape(shown) + "</th>";
  }
  html += fmt::format("<th>{} [{}]</th><th>{} [{}]</th><th>trade-off [{}/{}]</th><th>on the front</th></tr>\n",
                      Escape(first), Escape(u1.name), Escape(second), Escape(u2.name), Escape(u1.name), Escape(u2.name));
  for (const Json& p : points) {
    const int index = p.value("index", -1);
    const std::string kind = p.value("kind", std::string());
    html += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td>", index,
                        kind == "first_anchor" ? "anchor 1" : kind == "second_anchor" ? "anchor 2" : "ε",
                        Number(u2.Shown(NumberOr(p, "epsilon"))));
    for (const OptimizeVariableDef& v : study.optimize.variables) {
      html += "<td class=\"num\">" +
              Escape(study::ReadableKeyValue(v.key, NumberOr(p.value("x", Json::object()), v.key))) + "</td>";
    }
    // d first / d second in the shown units: SI slope times scale1 / scale2
    const double slope = NumberOr(p, "tradeoff") * u1.scale / u2.scale;
    html += fmt::format("<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
                        Number(u1.Shown(NumberOr(p, "first"))), Number(u2.Shown(NumberOr(p, "second"))), Number(slope),
                        index == knee ? "knee" : p.value("on_front", false) ? "yes" : "no");
  }
  html += "</table>\n<p>Anchor 1: the least " + Escape(first) + "; anchor 2: the least " + Escape(second) +
          "; ε: the bound on " + Escape(second) + " of the solve. Trade-off: the front's local slope, from the multiplier of the bound "
          "(how much " + Escape(first) + " one unit more of " + Escape(second) +
          " saves; empty where the bound was not active). Every point on the front is a simulate study in "
          "<code>pareto/point_K.yaml</code>; the table in <code>pareto.csv</code>.</p>\n";
  return html;
}

}  // namespace tdb::report

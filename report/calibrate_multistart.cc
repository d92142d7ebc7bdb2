// The multi-start section of the calibrate report (calibrate_multistart.h).
#include "report/calibrate_multistart.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/gnuplot.h"

namespace tdb::report {
namespace {

// the minima's colours: the best blue, the others (undecided or worse) in turn
const char* const kMinimumColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
std::string MinimumColour(int cluster) {
  return cluster < 0 ? "#888888" : kMinimumColours[cluster % (sizeof kMinimumColours / sizeof *kMinimumColours)];
}

double At(const Json& array, std::size_t j) {
  return array.is_array() && j < array.size() && array[j].is_number() ? array[j].get<double>() : NAN;
}

// "0.0912 s/m, 1e+09 N/m": a point's values with their units
std::string PointText(const Json& values, const std::vector<std::string>& units) {
  std::string text;
  for (std::size_t j = 0; j < units.size(); ++j)
    text += (j ? ", " : "") + Number(At(values, j)) + (units[j].empty() || units[j] == "-" ? "" : " " + units[j]);
  return text;
}

// Parameter j: each start a line from its start value (open circle) to its end value (filled, in its minimum's
// colour), one row per start.
std::string PathPlot(const Json& ms, std::size_t j, const std::string& key, const std::string& unit) {
  const Json& ends = ms.value("end_points", Json::array());
  std::vector<PlotSeries> series;
  PlotSeries starts;
  starts.columns.resize(2);
  starts.style = "points pt 6 ps 1.2 lc rgb '#555555'";
  starts.title = "start";
  std::vector<PlotSeries> minima;
  double lo = INFINITY, hi = -INFINITY;
  for (const Json& o : ends) {
    const double row = o.value("start", 0), from = At(o.value("initial", Json()), j), to = At(o.value("end", Json()), j);
    if (std::isfinite(from)) {
      starts.columns[0].push_back(from), starts.columns[1].push_back(row);
      lo = std::min(lo, from), hi = std::max(hi, from);
    }
    if (!std::isfinite(to)) continue;
    lo = std::min(lo, to), hi = std::max(hi, to);
    PlotSeries path;
    path.columns = {{from, to}, {row, row}};
    path.style = "lines lw 1 lc rgb '#aaaaaa'";
    series.push_back(path);
    const int cluster = o.value("cluster", -1);
    const std::size_t slot = static_cast<std::size_t>(cluster + 1);  // 0: no minimum
    if (minima.size() <= slot) minima.resize(slot + 1);
    PlotSeries& end = minima[slot];
    if (end.columns.empty()) {
      end.columns.resize(2);
      end.style = fmt::format("points pt 7 ps 1.3 lc rgb '{}'", MinimumColour(cluster));
      end.title = cluster < 0 ? "end, no minimum" : cluster == 0 ? "end in the best minimum" : fmt::format("end in minimum {}", cluster);
    }
    end.columns[0].push_back(to), end.columns[1].push_back(row);
  }
  if (!std::isfinite(lo)) return "";
  series.push_back(starts);
  // the minima in order, the best first; the ends in none last
  for (std::size_t slot = 1; slot <= minima.size(); ++slot)
    if (!minima[slot % minima.size()].columns.empty()) series.push_back(minima[slot % minima.size()]);
  const int n = ms.value("starts", 1);
  std::string extra = fmt::format("set yrange [{}:{}]\nset ytics 1", -0.5, n - 0.5);
  if (lo > 0 && hi / lo > 3) extra += "\nset logscale x\nset format x '%.0e'";
  return RenderSvg({"multi-start: " + key, fmt::format("{} [{}]", key, unit), "start [-]", series, extra,
                    kPlotWidthPx, kPlotHeightPx});
}

}  // namespace

std::string MultiStartHtml(const Json& ms, std::vector<std::string>* svgs) {
  if (!ms.value("computed", false)) return "";
  std::vector<std::string> keys, units;
  for (const Json& k : ms.value("keys", Json::array())) keys.push_back(k.is_string() ? k.get<std::string>() : "?");
  for (const Json& u : ms.value("units", Json::array())) units.push_back(u.is_string() ? u.get<std::string>() : "");
  units.resize(keys.size());
  const bool decided = ms.value("decided", true);
  std::string html = fmt::format(
      "<p>The fit from {} starts: the given initial values (start 0) and a seeded Latin hypercube (seed {}) in the "
      "bounds, ln(value) for a log-scaled key; {} fits at once × {} simulation thread(s), {} s, {} simulations. Two "
      "end points are one minimum when they lie within {} standard error of each other: the square root of the "
      "linearized Δχ² between them (the information J<sup>T</sup>J at the best, the offsets re-fitted); a minimum whose Δχ² = 2 Δcost / s² to the best is below {} is one the "
      "data do not tell from it.</p>\n",
      ms.value("starts", 0), ms.value("seed", 0), ms.value("fits_at_once", 0), ms.value("threads_per_fit", 0),
      Number(ms.value("wall_time_s", Json())), ms.value("simulations", 0),
      Number(ms.value("same_minimum_standard_errors", Json())), Number(ms.value("threshold_delta_chi2", Json())));
  // undecided: in the review colour of the verdict tables
  html += fmt::format("<p{}><b>{}</b></p>\n", decided ? "" : " style=\"background: #fbeec8; padding: 0.3em 0.5em\"",
                      Escape(ms.value("verdict", std::string())));
  html += "<table><tr><th>start</th><th>from</th><th>to</th><th>cost</th><th>Δχ²</th><th>distance [SE]</th>"
          "<th>minimum</th><th>status</th></tr>\n";
  for (const Json& o : ms.value("end_points", Json::array())) {
    const std::string status = o.value("status", std::string());
    const int cluster = o.value("cluster", -1);
    const bool ended = o.value("end", Json::array()).size() > 0;
    const bool bad = status != "converged";
    html += fmt::format(
        "<tr><td class=\"num\">{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"{}\">{}</td></tr>\n",
        o.value("start", 0), Escape(PointText(o.value("initial", Json()), units)),
        ended ? Escape(PointText(o.value("end", Json()), units)) : "—", ended ? fmt::format("{:.7g}", NumberOr(o, "cost")) : "—",  // to the digits Δχ² differs in
        ended ? Number(o.value("delta_chi2", Json())) : "—",
        ended ? Number(o.value("distance_standard_errors", Json())) : "—",
        cluster < 0 ? std::string("—") : cluster == 0 ? std::string("0 (best)") : std::to_string(cluster),
        bad ? "review" : "note",
        Escape(bad ? status + ": " + o.value("message", std::string()) : status));
  }
  html += "</table>\n";
  std::vector<std::string> own;
  for (std::size_t j = 0; j < keys.size(); ++j) {
    const std::string svg = PathPlot(ms, j, keys[j], units[j]);
    if (!svg.empty()) own.push_back(svg);
  }
  svgs->insert(svgs->end(), own.begin(), own.end());
  return html + PlotsHtml(own);
}

}  // namespace tdb::report

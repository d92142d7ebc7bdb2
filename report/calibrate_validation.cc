// The "Leave-one-drop-out validation" section of a calibrate report (calibration/validation.h): what was done, the
// score table per held-out drop and channel, and per drop and channel the recording against the prediction of the
// model fitted to the other drops, with its shaded band.
//
// Sources: summary.json "calibrate"."validation" (cli/calibrate_run.cc) and validation.csv (per held-out drop and
// channel: t, measured, predicted, band_low, band_high, total_sd; the sensor offset fitted on the held-out drop is
// in the prediction and the band).
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "report/gnuplot.h"
#include "report/kinds.h"

namespace tdb::report {
namespace {

namespace fs = std::filesystem;

struct BandSeries {
  std::size_t drop = 0;
  std::string drop_name, channel, unit;
  std::vector<double> t, measured, predicted, low, high;  // [s], [unit]
};

// validation.csv (`drop,drop_name,channel,unit,t [s],measured,predicted,band_low,band_high,total_sd`) cut into its
// held-out drops and channels: the rows come drop by drop and channel by channel in the order of summary.json's
// "validation"."drops"[]."channels"[], `count` rows each (cli/calibrate_run.cc), which also names them. A table that
// does not match (another run's file) gives what matched up to there.
std::vector<BandSeries> SplitValidationCsv(const Table& table, const Json& validation) {
  std::vector<BandSeries> out;
  const std::vector<double>*drop = table.Column("drop"), *t = table.Column("t"), *measured = table.Column("measured"),
  *predicted = table.Column("predicted"), *low = table.Column("band_low"), *high = table.Column("band_high");
  if (!drop || !t || !measured || !predicted || !low || !high) return out;
  std::size_t row = 0;
  for (const Json& d : validation.value("drops", Json::array()))
    for (const Json& c : d.value("channels", Json::array())) {
      const std::size_t count = c.value("count", std::size_t{0}), index = d.value("drop", std::size_t{0});
      if (row + count > table.rows() || (count > 0 && (*drop)[row] != static_cast<double>(index))) return out;
      BandSeries s{index, d.value("drop_name", std::string()), c.value("channel", std::string()),
                   c.value("unit", std::string()), {}, {}, {}, {}, {}};
      auto cut = [&](const std::vector<double>* column) {
        return std::vector<double>(column->begin() + static_cast<std::ptrdiff_t>(row),
                                   column->begin() + static_cast<std::ptrdiff_t>(row + count));
      };
      s.t = cut(t), s.measured = cut(measured), s.predicted = cut(predicted), s.low = cut(low), s.high = cut(high);
      row += count;
      out.push_back(std::move(s));
    }
  return out;
}

std::string DropText(std::size_t drop, const std::string& name) {
  return name.empty() ? fmt::format("drop {}", drop) : fmt::format("drop {} ({})", drop, name);
}

constexpr std::size_t kMeasuredPoints = 300;  // as the trace plots: a light SVG that still shows every bounce
constexpr std::size_t kBandPoints = 1200;

// One held-out drop and channel: the recording's deviation from the prediction (points) inside the band's (shaded),
// in the channel's difference unit, where a band of a few sigmas shows (on the channel's own scale of a 120 kN
// impact a 400 N band is a line's width); the predicted curve itself faint on the right axis, to tell where in the
// bounce a deviation lies.
std::string DeviationPlot(const BandSeries& s, bool predicted) {
  const DisplayUnit unit = DifferenceUnit(s.unit), value_unit = ValueUnit(s.unit);
  const std::vector<std::size_t> rows = Thin(s.t.size(), kBandPoints), points = Thin(s.t.size(), kMeasuredPoints);
  std::vector<double> low, high, deviation, t_band = Pick(s.t, rows, 1e3), t_points = Pick(s.t, points, 1e3);
  for (std::size_t i : rows) low.push_back(unit.scale * (s.low[i] - s.predicted[i])), high.push_back(unit.scale * (s.high[i] - s.predicted[i]));
  for (std::size_t i : points) deviation.push_back(unit.scale * (s.measured[i] - s.predicted[i]));
  PlotSeries curve{{t_band, Pick(s.predicted, rows, value_unit.scale, value_unit.offset)}, "lines lw 1 lc rgb '#b0b0b0'",
                   fmt::format("predicted {} [{}] (right axis)", s.channel, value_unit.name), "1:2 axes x1y2"};
  PlotSeries band{{t_band, low, high}, "filledcurves fs transparent solid 0.35 noborder lc rgb '#2563eb'",
                  "95 % prediction band", "1:2:3"};
  PlotSeries measured{{t_points, deviation},
                      std::string("points pt 7 ps 0.3 lc rgb '") + (predicted ? "#111111" : "#d62728") + "'",
                      "measured − predicted"};
  double largest = 0;
  for (double v : high) largest = std::max(largest, std::abs(v));
  for (double v : low) largest = std::max(largest, std::abs(v));
  for (double v : deviation) largest = std::max(largest, std::abs(v));
  const double range = largest > 0 ? 1.1 * largest : 1.0;
  const std::string extra = fmt::format("set yrange [{}:{}]\nset y2tics\nset ytics nomirror\nset y2label \"{} [{}]\"",
                                        -range, range, s.channel, value_unit.name);
  return RenderSvg({fmt::format("{}, {} held out{}", DropText(s.drop, s.drop_name), s.channel, predicted ? "" : ": outside its band"),
                    "t [ms]", fmt::format("measured − predicted [{}]", unit.name), {curve, band, measured}, extra, kPlotWidthPx,
                    kPlotHeightPx});
}

std::string Digits4(const Json& value) { return value.is_number() ? fmt::format("{:.4g}", value.get<double>()) : "n/a"; }
std::string Fixed3(const Json& value) { return value.is_number() ? fmt::format("{:.3g}", value.get<double>()) : "n/a"; }

}  // namespace

std::string CalibrateValidationHtml(const fs::path& folder, const Json& calibrate, int* plots, std::vector<std::string>* missing) {
  const Json v = calibrate.value("validation", Json::object());
  // an earlier tdb, a run that ended before it, one drop or validation: none
  if (v.empty() || !v.value("applicable", false)) return "";
  std::string html = "<h2>Leave-one-drop-out validation</h2>\n";
  if (!v.value("computed", false)) {
    return html + "<p>Not computed: " + Escape(v.value("skipped", std::string("?"))) + ".</p>\n";
  }
  const double probability = NumberOr(v, "band_probability"), inside = NumberOr(v, "min_fraction_inside");
  html += fmt::format(
      "<p>Each drop held out in turn: the parameters re-fitted to the other drops (warm-started at the estimates "
      "above, no profiles), then the held-out drop simulated at that fit's estimate and at {} parameter sets drawn from "
      "its covariance (in ln for a log-scaled key; clipped to the bounds). A parameter the other drops do not identify "
      "(infinite or undetermined standard error) is drawn uniformly over its whole allowed range instead. The {} % "
      "band is the quantiles of the sampled simulations, each blurred by the channel's noise σ · s<sub>c</sub> "
      "(s<sub>c</sub>: the RMS / σ the fit to the other drops left in that channel). A fitted sensor offset belongs "
      "to the held-out drop's sensor, which the other drops cannot know: it is fitted alone on the held-out "
      "recording (the mean of measured − predicted) and shifts prediction and band. A drop is <b>predicted</b> when in "
      "every channel the RMS of (measured − predicted) / sd<sub>total</sub> stays under the chi-square limit "
      "√(χ²<sub>1−{}</sub>(N) / N), at least {} % of its samples lie inside the band, and s<sub>c</sub> is at most {} "
      "(a fit that misses the other drops by more than that has no band to test); one that is not makes the "
      "validation verdict <code>review</code>. {} simulations, {} s.</p>\n",
      v.value("samples", 0), Number(100 * probability), Number(v.value("rms_tail_probability", Json())),
      Number(100 * inside), Number(v.value("max_noise_scale", Json())), v.value("simulations", 0), Fixed3(v.value("wall_time_s", Json())));

  html += "<table><tr><th>held-out drop</th><th>fit to the others</th><th>channel</th><th>RMS / sd<sub>total</sub></th>"
          "<th>limit</th><th>inside the band</th><th>offset fitted on it</th><th>s<sub>c</sub></th><th>decision</th></tr>\n";
  for (const Json& d : v.value("drops", Json::array())) {
    std::string fit = Escape(d.value("status", std::string()));
    for (const Json& e : d.value("estimates", Json::array()))
      fit += "<br>" + Escape(e.value("key", std::string())) + " = " + Digits4(e.value("value", Json())) + " " +
             Escape(e.value("unit", std::string()));
    const std::vector<std::string> over = d.value("sampled_over_range", std::vector<std::string>{});
    for (const std::string& name : over) fit += "<br><i>" + Escape(name) + ": sampled over its whole range</i>";
    const std::string drop = DropText(d.value("drop", std::size_t{0}), d.value("drop_name", std::string()));
    const Json channels = d.value("channels", Json::array());
    const bool predicted = d.value("predicted", false);
    const std::string decision = fmt::format("<td class=\"{}\">{}</td>", predicted ? "pass" : "review",
                                             Escape(d.value("verdict", std::string())));
    if (channels.empty()) {
      html += fmt::format("<tr><td>{}</td><td>{}</td><td colspan=\"6\">{}</td>{}</tr>\n", Escape(drop), fit,
                          Escape(d.value("reason", std::string())), decision);
      continue;
    }
    const std::size_t rows = channels.size();
    for (std::size_t k = 0; k < rows; ++k) {
      const Json& c = channels[k];
      const DisplayUnit unit = DifferenceUnit(c.value("unit", std::string()));
      const std::string offset =
          c.value("offset_fitted", false) ? Number(unit.scale * NumberOr(c, "offset")) + " " + unit.name : std::string("—");
      const bool ok = c.value("predicted", false);
      html += "<tr>";
      if (k == 0) html += fmt::format("<td rowspan=\"{0}\">{1}</td><td rowspan=\"{0}\">{2}</td>", rows, Escape(drop), fit);
      html += fmt::format("<td>{}</td><td class=\"num {}\">{}</td><td class=\"num\">{}</td><td class=\"num\">{} %</td>"
                          "<td class=\"num\">{}</td><td class=\"num\">{}</td>",
                          Escape(c.value("channel", std::string())), ok ? "" : "review", Fixed3(c.value("normalized_rms", Json())),
                          Fixed3(c.value("rms_limit", Json())), Number(100 * NumberOr(c, "fraction_inside")), offset,
                          Fixed3(c.value("noise_scale", Json())));
      if (k == 0) html += fmt::format("<td rowspan=\"{}\" class=\"{}\">{}</td>", rows, predicted ? "pass" : "review",
                                      Escape(d.value("verdict", std::string())));
      html += "</tr>\n";
    }
  }
  html += "</table>\n";

  const std::optional<std::string> text = ReadText(folder / "validation.csv");
  if (!text) {
    missing->push_back("validation.csv (no measured-against-predicted plots of the held-out drops)");
    return html;
  }
  std::map<std::pair<std::size_t, std::string>, bool> channel_ok;
  for (const Json& d : v.value("drops", Json::array()))
    for (const Json& c : d.value("channels", Json::array()))
      channel_ok[{d.value("drop", std::size_t{0}), c.value("channel", std::string())}] = c.value("predicted", false);
  std::vector<std::string> svgs;
  for (const BandSeries& s : SplitValidationCsv(ParseCsv(*text), v)) {
    const auto found = channel_ok.find({s.drop, s.channel});
    svgs.push_back(DeviationPlot(s, found == channel_ok.end() || found->second));
  }
  *plots += static_cast<int>(svgs.size());
  if (!svgs.empty())
    html += "<p>Per held-out drop and channel, measured against predicted: the recording's deviation from the "
            "prediction of the model fitted to the other drops (points; red where the drop is not predicted) and the 95 % "
            "band around the prediction (shaded), in the unit of the noise; the predicted curve itself faint on the right "
            "axis. About 95 % of the points inside the band, with no pattern in time, is a drop the model predicts.</p>\n" +
            PlotsHtml(svgs);
  return html;
}

}  // namespace tdb::report

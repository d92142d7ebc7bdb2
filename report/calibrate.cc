// The report body of a calibrate run: is the fit to be trusted, and what did it find. The run's verdicts
// (summary.json "verdicts": convergence, residual scatter against the stated sigmas, estimates on a bound,
// precision, correlations, identifiability, failed simulations), the estimates with standard errors and 95 %
// intervals, the fitted sensor offsets, gains and time offsets, the correlation matrix, the run's identifiability
// warnings and notes, measured against simulated per channel, the residuals in sigmas (and in the channel's
// unit), the feature comparisons, the fit statistics with the cost history, what the study asks for (drops,
// parameters, residual terms) and the inputs.
//
// Sources: summary.json ("verdicts" and the "calibrate" object, see cli/calibrate_run.cc), traces.csv (measured,
// simulated at the initial values and at the estimate, per drop and channel, without the fitted offsets, gains
// and time offsets) and the study's calibrate section (bounds, sigmas, windows): the latter is all an
// interrupted run still has.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "calibration/calibration.h"
#include "calibration/features.h"
#include "calibration/profile.h"
#include "cli/csv.h"
#include "report/calibrate_posterior.h"
#include "report/calibrate_multistart.h"
#include "report/gnuplot.h"
#include "report/kinds.h"
#include "study/calibration_verdicts.h"
#include "study/model_keys.h"
#include "study/study.h"

namespace tdb::report {

// the units of a calibrate report (kinds.h; report/calibrate_validation.cc uses them too)
// For values (a displacement in µm, a force in kN, a temperature in °C).
DisplayUnit ValueUnit(const std::string& si) {
  if (si == "m") return ShownIn("um");
  if (si == "N") return ShownIn("kN");
  if (si == "K") return ShownIn("degC");
  if (si == "s") return ShownIn("ms");
  return AsSi(si);
}

// For differences (residuals, offsets, RMS): no temperature offset, and forces in N, where the sensor noise is.
DisplayUnit DifferenceUnit(const std::string& si) {
  if (si == "m") return ShownIn("um");
  if (si == "s") return ShownIn("ms");
  return AsSi(si);
}

namespace {

namespace fs = std::filesystem;
namespace cal = tdb::calibration;

constexpr double kZ95 = 1.959964;  // two-sided 95 % quantile of the normal distribution

// Colours of the drops: the same drop has the same colour in every plot (measured points, simulated lines).
const char* const kDropColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
std::string DropColour(std::size_t drop) { return kDropColours[drop % (sizeof kDropColours / sizeof *kDropColours)]; }

std::string Shown(double si_value, const DisplayUnit& unit) { return Number(unit.Shown(si_value)); }

// An estimate with enough significant digits to show its uncertainty: 4, and more when the relative standard
// error is below 0.1 % (1.000132e9 ± 1.6e5 must not read as "1e+09 … 1e+09").
std::string Precise(double value, double relative_se) {
  if (!std::isfinite(value)) return "n/a";
  int digits = 4;
  if (std::isfinite(relative_se) && relative_se > 0)
    digits = std::clamp(static_cast<int>(std::ceil(-std::log10(relative_se))) + 2, 4, 10);
  return fmt::format("{:.{}g}", value, digits);
}

std::string Percent(double fraction) {
  if (std::isinf(fraction)) return "∞";
  return std::isfinite(fraction) ? fmt::format("{:.3g} %", 100 * fraction) : std::string("n/a");
}

std::string DropLabel(std::size_t drop, const std::string& name) {
  return name.empty() ? fmt::format("drop {}", drop) : fmt::format("drop {} ({})", drop, name);
}

// ---- traces.csv

struct TraceSeries {
  std::size_t drop = 0;
  std::string drop_name, channel, unit;
  std::vector<double> t, measured, initial, fitted;  // [s], [unit]
};

// Per drop and channel in the order of the file. Its header is
// `drop,drop_name,channel,unit,t [s],measured,simulated_initial,simulated_fitted`; the name (a file name) is quoted
// when it needs to be, but files of earlier versions did not quote it, so that a comma in it shifted the cells:
// the numbers are read from the end of the line.
std::vector<TraceSeries> ParseTraces(const std::string& text) {
  std::vector<TraceSeries> traces;
  std::map<std::pair<std::size_t, std::string>, std::size_t> index;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() < 8) continue;
    const std::size_t n = cells.size();
    double numbers[4];
    bool numeric = true;
    for (int k = 0; k < 4; ++k) {
      const std::string& cell = cells[n - 4 + k];
      char* end = nullptr;
      numbers[k] = std::strtod(cell.c_str(), &end);
      numeric = numeric && end != cell.c_str();
    }
    char* end = nullptr;
    const unsigned long drop = std::strtoul(cells[0].c_str(), &end, 10);
    if (!numeric || end == cells[0].c_str()) continue;
    std::string name = cells[1];
    for (std::size_t k = 2; k + 6 < n; ++k) name += "," + cells[k];
    const std::string& channel = cells[n - 6];
    const auto key = std::make_pair(static_cast<std::size_t>(drop), channel);
    auto found = index.find(key);
    if (found == index.end()) {
      found = index.emplace(key, traces.size()).first;
      traces.push_back({key.first, name, channel, cells[n - 5], {}, {}, {}, {}});
    }
    TraceSeries& trace = traces[found->second];
    trace.t.push_back(numbers[0]);
    trace.measured.push_back(numbers[1]);
    trace.initial.push_back(numbers[2]);
    trace.fitted.push_back(numbers[3]);
  }
  return traces;
}

// The channels in the order they first appear.
std::vector<std::string> Channels(const std::vector<TraceSeries>& traces) {
  std::vector<std::string> channels;
  for (const TraceSeries& trace : traces)
    if (std::find(channels.begin(), channels.end(), trace.channel) == channels.end()) channels.push_back(trace.channel);
  return channels;
}

// ---- the study's calibrate section and the summary, joined

// The time-series term of the study that fits `channel` of `drop` at time t (first match), or nullptr.
const cal::TimeSeriesResidual* SeriesTerm(const CalibrateDefinition* definition, std::size_t drop, const std::string& channel,
                                          double t) {
  if (!definition) return nullptr;
  for (const cal::TimeSeriesResidual& term : definition->time_series) {
    if (term.channel != channel || (term.drop != cal::kEveryDrop && term.drop != drop)) continue;
    const double duration = drop < definition->drops.size() ? definition->drops[drop].duration : term.t_end;
    double begin = term.t_begin, end = term.t_end;  // the drop's own window when the term lists one
    for (const cal::TimeSeriesResidual::DropWindow& window : term.windows)
      if (window.drop == drop) begin = window.t_begin, end = window.t_end;
    if (t >= begin && t <= std::min(end, duration) && t >= 0) return &term;
  }
  return nullptr;
}

// The fitted sensor offset of a drop's channel [SI], 0 when none was fitted (the model is compared as is).
double FittedOffset(const Json& c, std::size_t drop, const std::string& channel) {
  for (const Json& o : c.value("offsets", Json::array()))
    if (o.value("drop", std::size_t(-1)) == drop && o.value("channel", std::string()) == channel) {
      const double value = NumberOr(o, "value");
      return std::isfinite(value) ? value : 0.0;
    }
  return 0.0;
}

const CalibrateParameter* StudyParameter(const CalibrateDefinition* definition, const std::string& key) {
  if (!definition) return nullptr;
  for (const CalibrateParameter& p : definition->parameters)
    if (p.key == key) return &p;
  return nullptr;
}

int Iterations(const Json& c) {
  const Json history = c.value("history", Json::array());
  return history.empty() ? 0 : history.back().value("iteration", 0);
}

// ---- tables

std::string EstimatesHtml(const Json& c, const CalibrateDefinition* definition) {
  std::string html =
      "<table><tr><th>parameter</th><th>unit</th><th>start</th><th>fitted</th><th>standard error</th>"
      "<th>95 % interval</th><th>relative SE</th><th>bounds</th><th>scale</th><th>flags</th></tr>\n";
  for (const Json& e : c.value("estimates", Json::array())) {
    const std::string key = e.value("key", std::string("?"));
    const double value = NumberOr(e, "value"), se = NumberOr(e, "standard_error");
    const bool log_scale = e.value("log_scale", false);
    const double log_se = NumberOr(e, "log_standard_error");
    // the interval the fit works in: multiplicative for a log-scaled key, where the SE is one of ln(value)
    double low = value - kZ95 * se, high = value + kZ95 * se;
    if (log_scale && std::isfinite(log_se)) low = value * std::exp(-kZ95 * log_se), high = value * std::exp(kZ95 * log_se);
    const bool infinite = e.value("standard_error", Json()).is_null() || !std::isfinite(se);
    const double relative = NumberOr(e, "relative_standard_error");
    const std::string interval =
        infinite ? std::string("unbounded (not identifiable)") : fmt::format("{} … {}", Precise(low, relative), Precise(high, relative));
    const CalibrateParameter* p = StudyParameter(definition, key);
    const std::string bounds = p ? fmt::format("{} … {}", Number(p->lower), Number(p->upper)) : std::string("n/a");
    std::string flags;
    if (e.value("at_bound", false)) flags += "at a bound ";
    if (!e.value("identifiable", true)) flags += "not identifiable ";
    if (p && !infinite && (low < p->lower || high > p->upper)) flags += "interval crosses a bound";
    const bool flagged = !flags.empty();
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\"><b>{}</b></td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"{}\">{}</td></tr>\n",
        Escape(key), Escape(e.value("unit", std::string())), Number(e.value("initial", Json())), Precise(value, relative),
        infinite ? std::string("∞") : Number(se), interval, Percent(relative), bounds,
        log_scale ? "log" : "linear", flagged ? "review" : "note", flagged ? Escape(flags) : "none");
  }
  return html + "</table>\n";
}

std::string OffsetsHtml(const Json& c) {
  const Json offsets = c.value("offsets", Json::array());
  if (offsets.empty()) return "";
  std::string html =
      "<p>Sensor offsets fitted with the parameters (estimate_offset): the model plus the offset is compared with "
      "the recording.</p>\n<table><tr><th>drop</th><th>channel</th><th>offset</th><th>standard error</th><th>unit</th></tr>\n";
  for (const Json& o : offsets) {
    const DisplayUnit unit = DifferenceUnit(o.value("unit", std::string()));
    html += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
                        o.value("drop", 0), Escape(o.value("channel", std::string())), Shown(NumberOr(o, "value"), unit),
                        Shown(NumberOr(o, "standard_error"), unit), unit.name);
  }
  return html + "</table>\n";
}

// The gains (per channel) and time offsets (per drop) fitted with the parameters, when there are any.
std::string GainsAndTimeOffsetsHtml(const Json& c) {
  const Json gains = c.value("gains", Json::array()), shifts = c.value("time_offsets", Json::array());
  if (gains.empty() && shifts.empty()) return "";
  std::string html;
  if (!gains.empty()) {
    html += "<p>Sensor gains fitted with the parameters (estimate_gain), one per channel for every drop: the sensor "
            "is taken to read gain × the model (+ its offset).</p>\n<table><tr><th>channel</th><th>gain</th>"
            "<th>standard error</th><th>gain − 1</th></tr>\n";
    for (const Json& g : gains) {
      const double value = NumberOr(g, "value"), se = NumberOr(g, "standard_error");
      html += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                          Escape(g.value("channel", std::string())), Precise(value, se / std::abs(value)), Number(se),
                          Percent(value - 1));
    }
    html += "</table>\n";
  }
  if (!shifts.empty()) {
    html += "<p>Time offsets fitted per drop (estimate_time_offset): the recording's sample at time t is compared with "
            "the model at t + offset (a trigger delay &gt; 0: the recording started after the release).</p>\n"
            "<table><tr><th>drop</th><th>time offset</th><th>standard error</th><th>bound</th><th>flags</th></tr>\n";
    for (const Json& t : shifts) {
      const std::string name = t.value("drop_name", std::string());
      const bool at_bound = t.value("at_bound", false);
      // in ms, to two significant digits of the standard error (a delay of 0.00015 ms, not 0.0001464 ms)
      const double value_ms = 1e3 * NumberOr(t, "value"), se_ms = 1e3 * NumberOr(t, "standard_error");
      const int decimals =
          std::isfinite(se_ms) && se_ms > 0 ? std::clamp(1 - static_cast<int>(std::floor(std::log10(se_ms))), 0, 9) : 4;
      html += fmt::format("<tr><td>{}{}</td><td class=\"num\">{} ms</td><td class=\"num\">{} ms</td>"
                          "<td class=\"num\">± {} ms</td><td class=\"{}\">{}</td></tr>\n",
                          t.value("drop", 0), name.empty() ? "" : " " + Escape(name), fmt::format("{:.{}f}", value_ms, decimals),
                          fmt::format("{:.{}f}", se_ms, decimals), Number(NumberOr(t, "bound"), 1e3),
                          at_bound ? "review" : "note", at_bound ? "on its bound: widen time_offset_bound" : "none");
    }
    html += "</table>\n";
  }
  return html;
}

// The correlation matrix as a table, each cell tinted by its value (red positive, blue negative, the stronger
// the darker); the fitted model parameters come first, set apart from the sensor offsets.
std::string CorrelationHtml(const Json& c) {
  const Json correlation = c.value("correlation", Json::object());
  const Json labels = correlation.value("labels", Json::array());
  const Json matrix = correlation.value("matrix", Json::array());
  if (matrix.empty()) return "<p>No correlation matrix: the run computed no covariance.</p>\n";
  const std::size_t parameters = c.value("estimates", Json::array()).size();
  std::string html = "<table class=\"correlation\"><tr><th></th>";
  for (std::size_t j = 0; j < matrix.size(); ++j) html += fmt::format("<th class=\"num\">{}</th>", j + 1);
  html += "</tr>\n";
  for (std::size_t i = 0; i < matrix.size(); ++i) {
    const std::string label = i < labels.size() && labels[i].is_string() ? labels[i].get<std::string>() : "?";
    html += fmt::format("<tr{}><th>{} {}</th>", i == parameters ? " style=\"border-top:2px solid #444\"" : "", i + 1, Escape(label));
    for (std::size_t j = 0; j < matrix[i].size(); ++j) {
      const Json& cell = matrix[i][j];
      if (!cell.is_number()) {
        html += fmt::format("<td class=\"corr{}\">n/a</td>", i == j ? " diag" : "");
        continue;
      }
      const double r = cell.get<double>();
      const double strength = std::min(1.0, std::abs(r));
      // white at 0, up to a saturated red (r > 0) or blue (r < 0) at |r| = 1; text stays dark on every tint
      const std::string tint = i == j ? "#e8e8e8"
                                      : r >= 0 ? fmt::format("rgba(214,39,40,{:.2f})", 0.7 * strength)
                                               : fmt::format("rgba(31,119,180,{:.2f})", 0.7 * strength);
      const bool strong = i != j && std::abs(r) >= study::kCorrelationLimit;
      const double shown = std::abs(r) < 0.005 ? 0.0 : r;  // no "-0.00"
      html += fmt::format("<td class=\"corr{}\" style=\"background:{}{}\">{:.2f}</td>", i == j ? " diag" : "", tint,
                          strong ? ";font-weight:bold;outline:2px solid #000" : "", shown);
    }
    html += "</tr>\n";
  }
  html += "</table>\n<p class=\"meta\">Tint: red positive, blue negative, darker the stronger; |r| ≥ " +
          fmt::format("{}", study::kCorrelationLimit) + " is outlined. Rows 1–" + std::to_string(parameters) +
          " are the model parameters" + (matrix.size() > parameters ? ", the rest the fitted nuisance parameters (sensor offsets, gains, time offsets)." : ".") + "</p>\n";
  return html;
}

std::string IdentifiabilityHtml(const Json& c) {
  std::string html;
  const Json warnings = c.value("warnings", Json::array());
  const Json notes = c.value("notes", Json::array());
  html += fmt::format("<p>The run judged the parameters <b>{}</b>.</p>\n",
                      c.value("identifiable", false) ? "identifiable" : "not identifiable");
  if (warnings.empty()) {
    html += "<p>No identifiability warning.</p>\n";
  } else {
    html += "<div class=\"missing\"><b>Warnings of the run</b><ul>";
    for (const Json& w : warnings) html += "<li>" + Escape(w.is_string() ? w.get<std::string>() : w.dump()) + "</li>";
    html += "</ul></div>\n";
  }
  if (!notes.empty()) {
    html += "<p>What the data constrain:</p>\n<ul>";
    for (const Json& n : notes) html += "<li>" + Escape(n.is_string() ? n.get<std::string>() : n.dump()) + "</li>";
    html += "</ul>\n";
  }
  return html;
}

std::string ResidualTableHtml(const Json& c) {
  std::string html =
      "<table><tr><th>drop</th><th>term</th><th>values</th><th>RMS at the start</th><th>RMS fitted</th><th>unit</th>"
      "<th>RMS fitted / σ</th></tr>\n";
  for (const Json& r : c.value("residual_rms", Json::array())) {
    const DisplayUnit unit = DifferenceUnit(r.value("unit", std::string()));
    const double normalized = NumberOr(r, "normalized_rms");
    // the band of the run's residual_rms verdict, applied to this one drop's term
    const char* state = study::VerdictStateName(study::NormalizedRmsState(normalized, normalized));
    html += fmt::format(
        "<tr><td>{}</td><td>{}{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td>"
        "<td class=\"num {}\">{}</td></tr>\n",
        Escape(DropLabel(r.value("drop", std::size_t(0)), r.value("drop_name", std::string()))), Escape(r.value("name", std::string("?"))),
        r.value("feature", false) ? " (feature)" : "", r.value("count", 0), Shown(NumberOr(r, "initial_rms"), unit),
        Shown(NumberOr(r, "rms"), unit), unit.name, state, Number(normalized));
  }
  return html + "</table>\n";
}

std::string FeaturesHtml(const Json& c) {
  const Json features = c.value("features", Json::array());
  if (features.empty()) return "";
  auto list = [](const Json& values, const DisplayUnit& unit) {
    std::string text;
    for (const Json& v : values) text += (text.empty() ? "" : ", ") + (v.is_number() ? Shown(v.get<double>(), unit) : std::string("n/a"));
    return text.empty() ? std::string("–") : text;
  };
  std::string html =
      "<table><tr><th>drop</th><th>feature</th><th>measured</th><th>simulated at the start</th><th>simulated fitted</th>"
      "<th>unit</th></tr>\n";
  for (const Json& f : features) {
    const DisplayUnit unit = ValueUnit(f.value("unit", std::string()));
    html += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
                        Escape(DropLabel(f.value("drop", std::size_t(0)), f.value("drop_name", std::string()))),
                        Escape(f.value("kind", std::string("?"))), list(f.value("measured", Json::array()), unit),
                        list(f.value("initial_simulated", Json::array()), unit), list(f.value("simulated", Json::array()), unit),
                        unit.name);
  }
  return html + "</table>\n";
}

std::string FitStatisticsHtml(const Json& c, const CalibrateDefinition* definition) {
  const Json history = c.value("history", Json::array());
  int successful = 0;
  for (const Json& h : history) successful += h.value("iteration", 0) > 0 && h.value("step_successful", false);
  const long residuals = c.value("residual_count", 0L), fitted = c.value("fitted_count", 0L);
  const Json cost = c.value("cost", Json::object());
  struct Row { std::string what, value; };
  std::vector<Row> rows = {
      {"status", c.value("status", std::string("n/a"))},
      {"Ceres termination", c.value("ceres_termination", std::string("?")) + ": " + c.value("ceres_message", std::string())},
      {"iterations (successful steps)", fmt::format("{} ({})", Iterations(c), successful)},
      {"simulations (failed)", fmt::format("{} ({})", c.value("simulations", 0L), c.value("failed_simulations", 0L))},
      {"wall time", Number(c.value("wall_time_s", Json())) + " s"},
      {"cost ½ Σ r² at the start → fitted", Number(cost.value("initial", Json())) + " → " + Number(cost.value("final", Json()))},
      {"residuals N, fitted quantities P (parameters + offsets, gains, time offsets)", fmt::format("{}, {}", residuals, fitted)},
      {"residual variance s² = 2 cost / (N − P)", Number(c.value("residual_variance", Json())) +
                                                     " (1 when the residuals scatter as the stated sigmas; it scales the standard errors)"},
  };
  if (definition) {
    const cal::CalibrationOptions& o = definition->options;
    rows.push_back({"loss", o.loss == cal::RobustLoss::kNone ? std::string("none (least squares)")
                                                              : fmt::format("{}, scale {} σ", cal::RobustLossName(o.loss), Number(o.loss_scale))});
    rows.push_back({"iteration limit", std::to_string(o.max_iterations)});
  }
  const std::string failure = c.value("last_failure", std::string());
  if (!failure.empty()) rows.push_back({"last failed simulation", failure});
  std::string html = "<table><tr><th>statistic</th><th>value</th></tr>\n";
  for (const Row& r : rows) html += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", Escape(r.what), Escape(r.value));
  return html + "</table>\n";
}

// What the study asks: the drops, the fitted keys with bounds and start values, the residual terms. From the
// study alone, so that an interrupted run's report still has it.
std::string ProblemHtml(const CalibrateDefinition& d) {
  std::string html = "<h3>Measured drops</h3>\n<table><tr><th>drop</th><th>file</th><th>scenario (set)</th><th>channels</th>"
                     "<th>simulated</th><th>time offset</th></tr>\n";
  for (std::size_t i = 0; i < d.drops.size(); ++i) {
    const CalibrateDrop& drop = d.drops[i];
    std::string set, channels;
    for (const auto& [key, value] : drop.set) {
      const KeySpec* spec = FindKey(key);
      set += (set.empty() ? "" : ", ") + key + " = " + Number(value) + (spec ? " " + std::string(spec->SiUnit()) : "");
    }
    for (const ColumnMap& map : drop.channels)
      channels += (channels.empty() ? "" : ", ") + map.channel + " ← " + map.column + " [" + map.unit + "]";
    const std::string shift =
        drop.estimate_time_offset ? fmt::format("fitted, ± {} ms", Number(drop.time_offset_bound, 1e3)) : std::string("none");
    html += fmt::format("<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td class=\"num\">{} ms</td><td>{}</td></tr>\n", i,
                        Escape(drop.file), Escape(set.empty() ? "the base model" : set), Escape(channels), Number(drop.duration, 1e3),
                        shift);
  }
  html += "</table>\n<h3>Fitted parameters</h3>\n<table><tr><th>key</th><th>lower</th><th>start</th><th>upper</th>"
          "<th>unit</th><th>scale</th></tr>\n";
  for (std::size_t i = 0; i < d.parameters.size(); ++i) {
    const CalibrateParameter& p = d.parameters[i];
    const KeySpec* spec = FindKey(p.key);
    const std::string unit = spec ? std::string(spec->SiUnit()) : "";
    html += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td>{}</td></tr>\n",
                        Escape(p.key), Number(p.lower), Number(p.initial), Number(p.upper), Escape(unit), p.log_scale ? "log" : "linear");
  }
  html += "</table>\n<h3>Residual terms</h3>\n<table><tr><th>term</th><th>drops</th><th>σ</th><th>window</th><th>sensor offset</th><th>gain</th></tr>\n";
  auto drops = [](std::size_t drop) { return drop == cal::kEveryDrop ? std::string("every drop") : fmt::format("drop {}", drop); };
  for (const cal::TimeSeriesResidual& s : d.time_series) {
    // the SI unit of the channel (the simulated channels: x, y, z, orbit_radius, *_force, *_speed, T_<node>)
    const std::string si = s.channel.rfind("T_", 0) == 0 ? "K" : s.channel.find("force") != std::string::npos ? "N"
                           : s.channel.find("speed") != std::string::npos                                    ? "rad/s"
                                                                                                             : "m";
    const DisplayUnit unit = DifferenceUnit(si);
    std::string window = fmt::format("{} … {}", Number(s.t_begin, 1e3), std::isfinite(s.t_end) ? Number(s.t_end, 1e3) + " ms" : std::string("end"));
    for (const cal::TimeSeriesResidual::DropWindow& w : s.windows)
      window += fmt::format("; drop {}: {} … {} ms", w.drop, Number(w.t_begin, 1e3), Number(w.t_end, 1e3));
    html += fmt::format("<tr><td>time series {}</td><td>{}</td><td class=\"num\">{} {}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                        Escape(s.channel), drops(s.drop), Shown(s.sigma, unit), unit.name, window,
                        s.estimate_offset ? "fitted" : "none", s.estimate_gain ? "fitted" : "1");
  }
  for (const cal::FeatureResidual& f : d.features) {
    const DisplayUnit unit = DifferenceUnit(cal::FeatureUnit(f.kind));
    html += fmt::format("<tr><td>feature {}</td><td>{}</td><td class=\"num\">{} {}</td><td>{} … {}</td><td>–</td><td>–</td></tr>\n",
                        cal::FeatureKindName(f.kind), drops(f.drop), Shown(f.sigma, unit), unit.name,
                        f.t_begin ? Number(*f.t_begin, 1e3) + " ms" : std::string("start"),
                        f.t_end ? Number(*f.t_end, 1e3) + " ms" : std::string("end"));
  }
  html += "</table>\n";
  const cal::CalibrationOptions& o = d.options;
  html += fmt::format("<p>Loss: {}; at most {} iterations; integrator relative tolerance of each fitted simulation: {}.</p>\n",
                      cal::RobustLossName(o.loss), o.max_iterations,
                      o.relative_tolerance > 0 ? Number(o.relative_tolerance) : std::string("the study's"));
  return html;
}

// ---- plots

// A plot's series that draws nothing and only explains a line style in the key.
PlotSeries KeyEntry(const std::string& style, const std::string& title) {
  PlotSeries entry;
  entry.style = style;
  entry.title = title;
  return entry;
}

// Points per drop and channel: each measured point is an SVG element of its own (~80 bytes), a simulated line
// costs less per point; with these a plot of 3 drops stays near 100 kB and still shows every bounce.
constexpr std::size_t kMeasuredPoints = 300;
constexpr std::size_t kSimulatedPoints = 1200;
constexpr std::size_t kResidualPoints = 400;

// Measured against simulated, one plot per channel with every drop: the recording minus the fitted sensor offset
// as points, the model at the estimate as a line, at the start values dotted.
std::string TracePlot(const std::string& channel, const std::vector<TraceSeries>& traces, const Json& c) {
  const std::string si = traces.front().unit;
  const DisplayUnit unit = ValueUnit(si);
  Plot plot{"measured and simulated " + channel, "t [ms]", channel + " [" + unit.name + "]", {}, "", kPlotWidthPx, kPlotHeightPx};
  bool offsets = false;
  for (const TraceSeries& trace : traces) {
    const std::string colour = DropColour(trace.drop);
    const double offset = FittedOffset(c, trace.drop, channel);
    offsets = offsets || offset != 0.0;
    const std::vector<std::size_t> measured_rows = Thin(trace.t.size(), kMeasuredPoints);
    const std::vector<std::size_t> simulated_rows = Thin(trace.t.size(), kSimulatedPoints);
    PlotSeries measured;
    measured.columns = {Pick(trace.t, measured_rows, 1e3), Pick(trace.measured, measured_rows, unit.scale, unit.offset - offset * unit.scale)};
    measured.style = "points pt 7 ps 0.3 lc rgb '" + colour + "'";
    measured.title = DropLabel(trace.drop, trace.drop_name);
    PlotSeries initial;
    const std::vector<std::size_t> initial_rows = Thin(trace.t.size(), kSimulatedPoints / 4);  // a dotted hint
    initial.columns = {Pick(trace.t, initial_rows, 1e3), Pick(trace.initial, initial_rows, unit.scale, unit.offset)};
    initial.style = "lines lw 1 dt 3 lc rgb '" + colour + "'";
    PlotSeries fitted;
    fitted.columns = {Pick(trace.t, simulated_rows, 1e3), Pick(trace.fitted, simulated_rows, unit.scale, unit.offset)};
    fitted.style = "lines lw 1.5 lc rgb '" + colour + "'";
    plot.series.push_back(initial);
    plot.series.push_back(measured);
    plot.series.push_back(fitted);
  }
  plot.series.push_back(KeyEntry("points pt 7 ps 0.5 lc rgb '#444444'", offsets ? "measured − fitted offset" : "measured"));
  plot.series.push_back(KeyEntry("lines lw 1.5 lc rgb '#444444'", "simulated, fitted"));
  plot.series.push_back(KeyEntry("lines lw 1 dt 3 lc rgb '#444444'", "simulated, start values"));
  return RenderSvg(plot);
}

// The normalized residuals (simulated + offset − measured) / σ of one channel over the fitted windows, every drop;
// ±2 σ dashed. When one σ holds for every drop the right axis reads the residual in the channel's unit.
std::string ResidualPlot(const std::string& channel, const std::vector<TraceSeries>& traces, const Json& c,
                         const CalibrateDefinition* definition) {
  const DisplayUnit unit = DifferenceUnit(traces.front().unit);
  Plot plot{"residuals of " + channel + " at the estimate", "t [ms]", "(simulated − measured) / σ [-]", {}, "", kPlotWidthPx, kPlotHeightPx};
  double largest = 0, t_low = INFINITY, t_high = -INFINITY, common_sigma = std::nan("");
  bool one_sigma = true;
  for (const TraceSeries& trace : traces) {
    const double offset = FittedOffset(c, trace.drop, channel);
    // every outlier beyond 2 σ, and of the rest equally spaced samples: a light plot that hides no bad point
    const std::vector<std::size_t> kept = Thin(trace.t.size(), kResidualPoints);
    PlotSeries points;
    points.columns.resize(2);
    for (std::size_t i = 0, next = 0; i < trace.t.size(); ++i) {
      const bool sampled = next < kept.size() && kept[next] == i;
      if (sampled) ++next;
      const cal::TimeSeriesResidual* term = SeriesTerm(definition, trace.drop, channel, trace.t[i]);
      if (!term) continue;
      const double r = (trace.fitted[i] + offset - trace.measured[i]) / term->sigma;
      if (std::isfinite(r)) largest = std::max(largest, std::abs(r));
      t_low = std::min(t_low, trace.t[i] * 1e3), t_high = std::max(t_high, trace.t[i] * 1e3);
      if (std::isnan(common_sigma)) common_sigma = term->sigma;
      one_sigma = one_sigma && term->sigma == common_sigma;
      if (!sampled && !(std::abs(r) > 2)) continue;
      points.columns[0].push_back(trace.t[i] * 1e3);
      points.columns[1].push_back(r);
    }
    points.style = "points pt 7 ps 0.25 lc rgb '" + DropColour(trace.drop) + "'";
    points.title = DropLabel(trace.drop, trace.drop_name);
    plot.series.push_back(points);
  }
  if (std::isfinite(t_low)) {
    for (double level : {2.0, -2.0}) {
      PlotSeries band;
      band.columns = {{t_low, t_high}, {level, level}};
      band.style = "lines lw 1 dt 2 lc rgb '#555555'";
      band.title = level > 0 ? "±2 σ" : "";
      plot.series.push_back(band);
    }
  }
  const double range = std::max(4.0, std::ceil(largest * 1.1));
  plot.extra += fmt::format("set yrange [{}:{}]\n", -range, range);
  if (one_sigma && std::isfinite(common_sigma)) {
    // the same scale in the channel's unit on the right: one σ there is the stated sensor noise
    const double sigma_shown = common_sigma * unit.scale;
    plot.extra += fmt::format("set y2range [{}:{}]\nset y2tics\nset ytics nomirror\nset y2label \"{}\"\n", -range * sigma_shown,
                              range * sigma_shown, "simulated − measured [" + unit.name + "]");
    plot.title += fmt::format(" (σ = {} {})", Number(sigma_shown), unit.name);
  }
  return RenderSvg(plot);
}

// The cost at every iteration (log scale): accepted steps joined, rejected trial steps as crosses.
std::string CostPlot(const Json& c) {
  PlotSeries accepted, rejected;
  accepted.columns.resize(2), rejected.columns.resize(2);
  for (const Json& h : c.value("history", Json::array())) {
    const double cost = NumberOr(h, "cost");
    if (!(cost > 0)) continue;
    PlotSeries& into = h.value("step_successful", false) ? accepted : rejected;
    into.columns[0].push_back(h.value("iteration", 0));
    into.columns[1].push_back(cost);
  }
  accepted.style = "linespoints lw 1.5 pt 7 ps 0.6 lc rgb '#1f77b4'";
  accepted.title = "accepted step";
  rejected.style = "points pt 2 ps 1 lc rgb '#d62728'";
  rejected.title = "rejected step (shortened)";
  if (rejected.columns[0].empty()) rejected.columns.clear();
  // a tic at every iteration while they are few enough to read
  const std::string tics = Iterations(c) <= 15 ? "\nset xtics 1" : "";
  return RenderSvg({"cost over the iterations", "iteration [-]", "cost ½ Σ r² [-]", {accepted, rejected},
                    "set logscale y\nset format y '%.0e'" + tics, kPlotWidthPx, kPlotHeightPx});
}

// Profile likelihood (calibration/profile.h): per parameter delta chi^2 against the value held, the threshold
// line and the estimate; the table of the profile intervals beside the covariance ones. Empty when the run
// computed no profiles.
int ProfileDigits(double low, double high) { return calibration::DigitsToTellApart(low, high); }

std::string ProfileValueText(double value, double low, double high) {
  return fmt::format("{:.{}g}", value, ProfileDigits(low, high));
}

std::string ProfileIntervalText(double low, double high) {
  const int digits = ProfileDigits(low, high);
  auto shown = [&](double v) { return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string(v < 0 ? "−∞" : "∞"); };
  return shown(low) + " … " + shown(high);
}

std::string ProfilePlot(const Json& pr, double threshold) {
  const std::string key = pr.value("key", std::string("?")), unit = pr.value("unit", std::string());
  const double estimate = NumberOr(pr, "estimate");
  std::vector<double> xs, ys, xr, yr;
  for (const Json& point : pr.value("points", Json::array())) {
    if (!point.value("ok", false)) continue;
    const double x = NumberOr(point, "value"), y = NumberOr(point, "delta_chi2");
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    (point.value("refinement", false) ? xr : xs).push_back(x);
    (point.value("refinement", false) ? yr : ys).push_back(y);
  }
  std::vector<double> all = xs;
  all.insert(all.end(), xr.begin(), xr.end());
  if (all.empty()) return "";
  const double lo = *std::min_element(all.begin(), all.end()), hi = *std::max_element(all.begin(), all.end());
  // a profile over more than a factor 3 on a log axis; a narrow one as % from the estimate (1.0001e9 tics do
  // not read)
  const bool log_axis = lo > 0 && hi / lo > 3;
  auto x_of = [&](double v) { return log_axis ? v : 100 * (v / estimate - 1); };
  // the grid joined in value order (refinements included), the refinements marked
  std::vector<std::pair<double, double>> line;
  for (std::size_t i = 0; i < xs.size(); ++i) line.push_back({xs[i], ys[i]});
  for (std::size_t i = 0; i < xr.size(); ++i) line.push_back({xr[i], yr[i]});
  std::sort(line.begin(), line.end());
  PlotSeries profile, refined, level, at;
  profile.columns.resize(2), refined.columns.resize(2), level.columns.resize(2), at.columns.resize(2);
  double y_max = threshold;
  for (const auto& [x, y] : line) {
    profile.columns[0].push_back(x_of(x)), profile.columns[1].push_back(y);
    y_max = std::max(y_max, y);
  }
  for (std::size_t i = 0; i < xr.size(); ++i) refined.columns[0].push_back(x_of(xr[i])), refined.columns[1].push_back(yr[i]);
  y_max = std::min(y_max, 4 * threshold);  // far points would flatten the part that matters
  // x over the points inside the y range (the outer neighbours leave the frame), with a margin
  double x_lo = x_of(estimate), x_hi = x_lo;
  for (const auto& [x, y] : line)
    if (y <= 1.1 * y_max) x_lo = std::min(x_lo, x_of(x)), x_hi = std::max(x_hi, x_of(x));
  const double margin = log_axis ? 0 : 0.1 * (x_hi - x_lo);
  x_lo -= margin, x_hi += margin;
  level.columns[0] = {x_lo, x_hi}, level.columns[1] = {threshold, threshold};
  at.columns[0] = {x_of(estimate), x_of(estimate)}, at.columns[1] = {0, 1.1 * y_max};
  profile.style = "linespoints lw 1.5 pt 7 ps 0.6 lc rgb '#1f77b4'";
  profile.title = "profile (others re-fitted)";
  refined.style = "points pt 6 ps 1.2 lc rgb '#1f77b4'";
  refined.title = "crossing refinement";
  if (refined.columns[0].empty()) refined.columns.clear();
  level.style = "lines lw 1.5 dt 2 lc rgb '#d62728'";
  level.title = fmt::format("95 % threshold Δχ² = {}", Number(threshold));
  at.style = "lines lw 1 dt 3 lc rgb '#555555'";
  at.title = "estimate";
  const std::string x_label = log_axis ? fmt::format("{} [{}]", key, unit) : fmt::format("{} − estimate [% of {}]", key, Number(estimate));
  std::string extra = fmt::format("set yrange [{}:{}]", std::min(0.0, *std::min_element(profile.columns[1].begin(), profile.columns[1].end())), 1.1 * y_max);
  if (x_hi > x_lo) extra += fmt::format("\nset xrange [{}:{}]", x_lo, x_hi);
  if (log_axis) {
    extra += "\nset logscale x\nset format x '%.0e'";
  } else if (x_hi > x_lo) {
    // about five tics at a 1-2-5 step: gnuplot's own crowd a narrow range (-0.06-0.05-0.04...)
    const double raw = (x_hi - x_lo) / 5, decade = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / decade < 2 ? 2 * decade : raw / decade < 5 ? 5 * decade : 10 * decade;
    extra += fmt::format("\nset xtics {}\nset format x '%g'", step);
  }
  return RenderSvg({"profile of " + key, x_label, "Δχ² [-]", {profile, refined, level, at}, extra, kPlotWidthPx, kPlotHeightPx});
}

std::string ProfileHtml(const Json& profile, std::vector<std::string>* svgs) {
  if (!profile.value("computed", false)) return "";
  const double threshold = NumberOr(profile, "threshold_delta_chi2");
  std::string html = fmt::format(
      "<p>Each parameter held at a grid of values out to its bounds, the others and the sensor offsets re-fitted "
      "at each: the 95 % interval is where Δχ² = 2 Δcost / s² reaches {} ({}; {} points per side, {} simulations, "
      "{} s). A profile that stays below the threshold up to a bound is a parameter <b>not identifiable from these "
      "data</b>: the data allow the whole range shown. The covariance interval (±1.96 SE) is beside it; they "
      "disagree when its half-width on a side is under half or over twice the profile's.</p>\n",
      Number(threshold),
      profile.value("scaled_by_residual_variance", false)
          ? fmt::format("cost differences divided by the residual variance s² = {}, as the standard errors are", Number(profile.value("variance_scale", Json())))
          : std::string("the sigmas as given: no residual degrees of freedom"),
      profile.value("points_per_side", 0), profile.value("simulations", 0), Number(profile.value("wall_time_s", Json())));
  html += "<table><tr><th>parameter</th><th>unit</th><th>estimate</th><th>profile 95 % interval</th><th>kind</th>"
          "<th>identifiability</th><th>covariance 95 % interval</th><th>agreement</th></tr>\n";
  for (const Json& pr : profile.value("parameters", Json::array())) {
    const Json interval = pr.value("interval", Json::array()), covariance = pr.value("covariance_interval", Json::array());
    auto end = [](const Json& pair, std::size_t i) {
      return pair.is_array() && pair.size() > i && pair[i].is_number() ? pair[i].get<double>() : (i ? 1.0 : -1.0) * INFINITY;
    };
    const bool identifiable = pr.value("identifiable", true), agrees = pr.value("agrees_with_covariance", true);
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\"><b>{}</b></td><td>{}</td><td class=\"{}\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"{}\">{}</td></tr>\n",
        Escape(pr.value("key", std::string("?"))), Escape(pr.value("unit", std::string())),
        ProfileValueText(NumberOr(pr, "estimate"), end(interval, 0), end(interval, 1)),
        ProfileIntervalText(end(interval, 0), end(interval, 1)), Escape(pr.value("interval_kind", std::string())),
        identifiable ? "note" : "review",
        identifiable ? std::string("identifiable")
                     : "not identifiable from these data: the data allow " + ProfileIntervalText(end(interval, 0), end(interval, 1)),
        ProfileIntervalText(end(covariance, 0), end(covariance, 1)), agrees ? "note" : "review",
        agrees ? std::string("agrees") : "disagrees: " + Escape(pr.value("disagreement", std::string())));
    const std::string svg = ProfilePlot(pr, threshold);
    if (!svg.empty()) svgs->push_back(svg);
  }
  return html + "</table>\n" + PlotsHtml(*svgs);
}

}  // namespace

KindReport CalibrateReport(const fs::path& folder, const Study& study, const Json& summary) {
  KindReport report;
  const CalibrateDefinition* definition = study.calibrate.get();
  const Json c = summary.value("calibrate", Json::object());
  const bool have_result = !c.empty();
  if (!have_result)
    report.missing.push_back("summary.json (the fit did not finish: no estimates, uncertainties, correlations, fit statistics or verdicts)");
  const std::optional<std::string> traces_text = ReadText(folder / "traces.csv");
  if (!traces_text) report.missing.push_back("traces.csv (no measured-against-simulated and no residual plots)");
  const bool fit_ok = summary.value("status", std::string()) == "ok";
  const bool calibrated = fs::exists(folder / "calibrated.yaml");
  if (!calibrated && (!have_result || fit_ok)) report.missing.push_back("calibrated.yaml (no simulate study of the calibrated model)");

  std::string& body = report.body;
  // the run's own judgement (study/calibration_verdicts.h): the report judges nothing itself
  body += "<h2>Verdicts</h2>\n";
  const std::vector<Check> checks = ChecksOfVerdicts(summary.value("verdicts", Json()));
  if (!checks.empty())
    body += ChecksHtml(checks);
  else if (have_result)
    body += "<p>No verdicts: this summary.json has none (an earlier tdb wrote this folder: run it again).</p>\n";
  else
    body += "<p>No verdicts: the run wrote no summary.json.</p>\n";
  if (calibrated)
    body += "<p>The calibrated model: <code>calibrated.yaml</code> in this folder, a simulate study with the fitted "
            "values (<code>tdb run calibrated.yaml</code>).</p>\n";

  std::vector<std::string> profile_svgs, posterior_svgs, multistart_svgs;
  if (have_result) {
    body += "<h2>Estimates</h2>\n<p>Standard errors from the Ceres covariance scaled by s²; the 95 % interval is "
            "±1.96 SE, multiplicative (× / ÷ exp(1.96 SE of ln)) for a log-scaled key. They assume independent Gaussian "
            "residuals and a model linear over the interval.</p>\n" +
            EstimatesHtml(c, definition) + OffsetsHtml(c) + GainsAndTimeOffsetsHtml(c);
    body += "<h2>Correlation matrix</h2>\n" + CorrelationHtml(c);
    body += "<h2>Identifiability</h2>\n" + IdentifiabilityHtml(c);
    const std::string multistart_html = MultiStartHtml(c.value("multistart", Json::object()), &multistart_svgs);
    if (!multistart_html.empty()) body += "<h2>Multi-start</h2>\n" + multistart_html;
    const std::string profile_html = ProfileHtml(c.value("profile", Json::object()), &profile_svgs);
    if (!profile_html.empty()) body += "<h2>Profile likelihood</h2>\n" + profile_html;
    const std::string posterior_html = PosteriorHtml(folder, c, &posterior_svgs);
    if (!posterior_html.empty()) body += "<h2>Posterior (MCMC)</h2>\n" + posterior_html;
  }

  std::vector<std::string> trace_svgs, residual_svgs;
  if (traces_text) {
    const std::vector<TraceSeries> traces = ParseTraces(*traces_text);
    for (const std::string& channel : Channels(traces)) {
      std::vector<TraceSeries> of_channel;
      for (const TraceSeries& trace : traces)
        if (trace.channel == channel) of_channel.push_back(trace);
      trace_svgs.push_back(TracePlot(channel, of_channel, c));
      bool fitted = false;
      for (const TraceSeries& trace : of_channel)
        for (double t : trace.t) fitted = fitted || SeriesTerm(definition, trace.drop, channel, t);
      if (fitted) residual_svgs.push_back(ResidualPlot(channel, of_channel, c, definition));
    }
    body += "<h2>Measured and simulated</h2>\n<p>Per channel, every drop in its colour: points the recording (less "
            "the fitted sensor offset), solid the model at the estimate, dotted the model at the start values.</p>\n" +
            PlotsHtml(trace_svgs);
  }
  if (have_result || !residual_svgs.empty()) {
    body += "<h2>Residuals</h2>\n";
    if (!residual_svgs.empty())
      body += "<p>Over the fitted windows: about 95 % of the points within ±2 σ, with no pattern in time, is a model "
              "that explains the recording to its noise.</p>\n" + PlotsHtml(residual_svgs);
    if (have_result) body += ResidualTableHtml(c);
  }
  if (have_result && !c.value("features", Json::array()).empty()) body += "<h2>Features</h2>\n" + FeaturesHtml(c);
  int validation_plots = 0;
  if (have_result) body += CalibrateValidationHtml(folder, c, &validation_plots, &report.missing);

  std::vector<std::string> cost_svgs;
  if (have_result) {
    if (!c.value("history", Json::array()).empty()) cost_svgs.push_back(CostPlot(c));
    // one plot alone in its row would stretch to the page width: held at its drawn size
    body += "<h2>Fit statistics</h2>\n" + FitStatisticsHtml(c, definition) + "<div style=\"max-width:660px\">" +
            PlotsHtml(cost_svgs) + "</div>\n";
  }
  report.plots = static_cast<int>(trace_svgs.size() + residual_svgs.size() + cost_svgs.size() + profile_svgs.size() +
                                   posterior_svgs.size() + multistart_svgs.size()) +
                 validation_plots;

  if (definition) body += "<h2>What the study fits</h2>\n" + ProblemHtml(*definition);
  body += "<h2>Inputs</h2>\n<p>The base model: every key of the effective study, in SI and in engineering units. The fit replaces the fitted keys "
          "(starting from their <code>initial</code> values) and each drop applies its scenario on top. Highlighted "
          "rows differ from the default.</p>\n" +
          InputsHtml(study);
  return report;
}

}  // namespace tdb::report

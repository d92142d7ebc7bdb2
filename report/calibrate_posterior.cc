#include "report/calibrate_posterior.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "calibration/profile.h"
#include "report/gnuplot.h"

namespace tdb::report {
namespace {

std::string Shown(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}g}", v, digits) : std::string(v < 0 ? "−∞" : "∞");
}

std::pair<double, double> Pair(const Json& object, const std::string& name) {
  const Json pair = object.value(name, Json::array());
  auto end = [&](std::size_t i) {
    return pair.is_array() && pair.size() > i && pair[i].is_number() ? pair[i].get<double>() : NAN;
  };
  return {end(0), end(1)};
}

// The draws of one parameter as a histogram (a log axis for a log-scaled key spanning more than a factor 3), the
// credible interval and the profile's as vertical lines.
std::string Histogram(const std::string& key, const std::string& unit, bool log_scale, const std::vector<double>& draws,
                      std::pair<double, double> credible, std::pair<double, double> profile) {
  std::vector<double> values;
  for (double v : draws)
    if (std::isfinite(v) && (!log_scale || v > 0)) values.push_back(v);
  if (values.size() < 10) return "";
  const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
  const double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) return "";
  const bool log_axis = log_scale && hi / lo > 3;
  // a narrow sample as % from its median (tics of 1.0001e9 do not read), as the profile plots do
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const bool relative = !log_axis && median != 0 && (hi - lo) / std::abs(median) < 0.2;
  auto shown = [&](double v) { return relative ? 100 * (v / median - 1) : v; };
  auto t = [&](double v) { return log_axis ? std::log(v) : v; };
  auto back = [&](double u) { return log_axis ? std::exp(u) : u; };
  const int bins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(values.size()))), 10, 40);
  const double width = (t(hi) - t(lo)) / bins;
  std::vector<double> counts(bins, 0.0);
  for (double v : values) counts[std::min(bins - 1, static_cast<int>((t(v) - t(lo)) / width))] += 1;
  PlotSeries bars;
  bars.columns.resize(2);
  double peak = 0;
  for (int b = 0; b < bins; ++b) {
    // density per unit of the axis, so that bins of a log axis compare
    const double density = counts[b] / (values.size() * (back(t(lo) + (b + 1) * width) - back(t(lo) + b * width)));
    bars.columns[0].push_back(shown(back(t(lo) + b * width))), bars.columns[1].push_back(density);
    bars.columns[0].push_back(shown(back(t(lo) + (b + 1) * width))), bars.columns[1].push_back(density);
    peak = std::max(peak, density);
  }
  bars.style = "lines lw 1.5 lc rgb '#1f77b4'";
  bars.title = fmt::format("posterior draws ({})", values.size());
  auto vertical = [&](double x, const std::string& style, const std::string& title) {
    PlotSeries line;
    if (!std::isfinite(x)) return line;
    line.columns = {{shown(x), shown(x)}, {0, 1.05 * peak}};
    line.style = style;
    line.title = title;
    return line;
  };
  std::vector<PlotSeries> series = {bars};
  for (const PlotSeries& s : {vertical(credible.first, "lines lw 1.5 lc rgb '#d62728'", "95 % credible"),
                              vertical(credible.second, "lines lw 1.5 lc rgb '#d62728'", ""),
                              vertical(profile.first, "lines lw 1.5 dt 2 lc rgb '#2ca02c'", "profile 95 %"),
                              vertical(profile.second, "lines lw 1.5 dt 2 lc rgb '#2ca02c'", "")})
    if (!s.columns.empty()) series.push_back(s);
  std::string extra = fmt::format("set yrange [0:{}]", 1.1 * peak);
  if (log_axis) extra += "\nset logscale x\nset format x '%.0e'";
  else {
    // about four tics at a 1-2-5 step: gnuplot's own crowd a narrow range
    const double x_lo = shown(lo), x_hi = shown(hi), raw = (x_hi - x_lo) / 4;
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    const double step = raw / decade < 2 ? 2 * decade : raw / decade < 5 ? 5 * decade : 10 * decade;
    extra += fmt::format("\nset format x '%g'\nset xtics {}", step);
  }
  extra += "\nset format y ''";
  const std::string x_label = relative ? fmt::format("{} − median [% of {:.6g}]", key, median)
                                       : fmt::format("{} [{}]", key, unit);
  return RenderSvg({"posterior of " + key, x_label, "density", series, extra,
                    kPlotWidthPx, kPlotHeightPx});
}

}  // namespace

std::string PosteriorHtml(const std::filesystem::path& folder, const Json& c, std::vector<std::string>* svgs) {
  const Json posterior = c.value("posterior", Json::object());
  if (!posterior.value("computed", false)) return "";
  const bool converged = posterior.value("converged", false);
  std::string html = fmt::format(
      "<p>Markov chain Monte Carlo: {} ({} walkers × {} steps, the first {} discarded as burn-in; seed {}; "
      "acceptance {}; {} simulations, {} s). The target is exp(−cost / s²) with s² = {} (as the standard errors "
      "and the profiles), a prior uniform within the bounds (in ln(value) for a log-scaled key), the sensor "
      "offsets (and gains, time offsets) re-fitted at every point. Converged when every split R-hat is under {}, "
      "every effective sample size at least {} and the kept chain at least 20 autocorrelation times long.</p>\n",
      Escape(posterior.value("method", std::string())), posterior.value("walkers", 0), posterior.value("steps", 0),
      posterior.value("burn_in_steps", 0), posterior.value("seed", 0), Number(posterior.value("acceptance_rate", Json())),
      posterior.value("simulations", 0), Number(posterior.value("wall_time_s", Json())),
      Number(posterior.value("variance_scale", Json())), Number(posterior.value("max_rhat", Json())),
      Number(posterior.value("min_effective_samples", Json())));
  html += converged ? "<p class=\"note\">The sample has converged.</p>\n"
                    : "<p class=\"review\"><b>Not converged:</b> " + Escape(posterior.value("diagnosis", std::string())) +
                          ". Its quantiles are not yet the posterior's: raise <code>calibrate.posterior.steps</code>.</p>\n";
  // the profile intervals by key, to set beside the credible ones
  std::map<std::string, std::pair<double, double>> profile_of;
  for (const Json& pr : c.value("profile", Json::object()).value("parameters", Json::array()))
    profile_of[pr.value("key", std::string())] = Pair(pr, "interval");
  html += "<table><tr><th>parameter</th><th>unit</th><th>mean</th><th>median</th><th>95 % credible interval</th>"
          "<th>profile 95 % interval</th><th>split R-hat</th><th>effective samples</th><th>autocorrelation time "
          "[steps]</th></tr>\n";
  const std::optional<std::string> draws_text = ReadText(folder / "posterior.csv");
  const Table draws = draws_text ? ParseCsv(*draws_text) : Table{};
  for (const Json& p : posterior.value("parameters", Json::array())) {
    const std::string key = p.value("key", std::string("?")), unit = p.value("unit", std::string());
    const auto credible = Pair(p, "credible_interval");
    const auto found = profile_of.find(key);
    const std::pair<double, double> profile = found != profile_of.end() ? found->second : std::pair<double, double>{NAN, NAN};
    const int digits = calibration::DigitsToTellApart(credible.first, credible.second);
    const double rhat = NumberOr(p, "rhat"), ess = NumberOr(p, "effective_samples");
    const bool rhat_ok = rhat < NumberOr(posterior, "max_rhat"), ess_ok = ess >= NumberOr(posterior, "min_effective_samples");
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\"><b>{} … {}</b></td>"
        "<td class=\"num\">{}</td><td class=\"num {}\">{}</td><td class=\"num {}\">{}</td><td class=\"num\">{}</td></tr>\n",
        Escape(key), Escape(unit), Shown(NumberOr(p, "mean"), digits), Shown(NumberOr(p, "median"), digits),
        Shown(credible.first, digits), Shown(credible.second, digits),
        std::isfinite(profile.first) ? Shown(profile.first, digits) + " … " + Shown(profile.second, digits)
                                     : std::string("–"),
        rhat_ok ? "note" : "review", Number(rhat), ess_ok ? "note" : "review", Number(ess),
        Number(p.value("autocorrelation_time", Json())));
    if (const std::vector<double>* column = draws.Column(key)) {
      const std::string svg = Histogram(key, unit, p.value("log_scale", false), *column, credible, profile);
      if (!svg.empty()) svgs->push_back(svg);
    }
  }
  html += "</table>\n";
  if (!draws_text) html += "<p>posterior.csv is missing: no histograms.</p>\n";
  return html + PlotsHtml(*svgs);
}

}  // namespace tdb::report

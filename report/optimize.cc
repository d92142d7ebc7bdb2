// The report body of an optimize run: what the optimization did to the design and the evidence for it. What
// holds the optimum first (the bounds and constraints that set it, what relaxing each would buy, and what the
// design did to the limit speed and the whirl of every scenario), then verdicts
// (convergence, feasibility, constraint margins, every scenario's drop checks at the optimum, design variables
// held by a bound), baseline vs optimum for every scenario, the design variables, and the plots: convergence
// history, design variables over the evaluations, constraint values over the evaluations, and per scenario the
// baseline and optimum drop overlaid (radial force, orbit, inner-ring temperature).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "report/kinds.h"
#include "optim/sensitivity.h"
#include "study/model_keys.h"
#include "study/units.h"

namespace tdb::report {
namespace {

namespace fs = std::filesystem;

// A point's metric in one scenario (the flat names of the evaluations), NaN when absent.
double ScenarioValue(const Json& point, const std::string& scenario, const std::string& metric) {
  return NumberOr(point.value("scenarios", Json::object()).value(scenario, Json::object()).value("metrics", Json::object()),
                  metric);
}

std::string UnitOf(const std::string& key) {
  const KeySpec* spec = FindKey(key);
  return spec ? std::string(spec->SiUnit()) : std::string("-");
}

// Where a value sits in its bounds, 0..1 (in log for a log-scaled variable), for "held by a bound" and the plot.
double Fraction(const OptimizeVariableDef& v, double value) {
  if (v.log_scale && v.lower > 0 && value > 0)
    return (std::log(value) - std::log(v.lower)) / (std::log(v.upper) - std::log(v.lower));
  return (value - v.lower) / (v.upper - v.lower);
}

// within 1 % of the (scaled) range: the bound holds the design, as the run's sensitivity decides it
constexpr double kAtBoundFraction = optim::kOnBoundTolerance;

std::vector<Check> OptimizeChecks(const Study& study, const Json& o) {
  std::vector<Check> checks;
  const std::string status = o.value("status", std::string("n/a"));
  checks.push_back({"optimizer", fmt::format("{} ({}, {} evaluations)", status, o.value("termination", std::string("?")),
                                             Number(o.value("evaluations", Json()))),
                    "converged", status == "converged" ? Verdict::kPass : status == "budget_exhausted" ? Verdict::kWarn : Verdict::kFail,
                    "a budget that ran out leaves the optimum unconfirmed: rerun with a larger budget (replays the evaluations)"});
  const Json optimum = o.value("optimum", Json::object());
  const bool feasible = optimum.value("feasible", false);
  checks.push_back({"optimum feasible", feasible ? "yes" : "no", "every constraint met", feasible ? Verdict::kPass : Verdict::kFail, ""});
  const double improvement = NumberOr(o, "improvement_percent");
  checks.push_back({"objective against the baseline", fmt::format("{} % better", Number(improvement)), "≥ 0 %",
                    !std::isfinite(improvement) ? Verdict::kUnknown : improvement >= 0 ? Verdict::kPass : Verdict::kFail,
                    "the optimum is never worse than the initial design"});
  for (const Json& c : o.value("constraints", Json::array())) {
    const std::string activity = c.value("activity", std::string("?"));
    checks.push_back({"constraint " + c.value("metric", std::string("?")) + " " + c.value("sense", std::string("?")) + " " + Number(c.value("limit", Json())),
                      fmt::format("{} (margin {}, {})", Number(c.value("value", Json())), Number(c.value("margin", Json())), activity),
                      "margin ≥ 0", activity == "violated" ? Verdict::kFail : Verdict::kPass,
                      activity == "active" ? "active: the limit shapes the optimum" : ""});
  }
  const Json x = optimum.value("x", Json::object());
  for (const OptimizeVariableDef& v : study.optimize.variables) {
    const double value = NumberOr(x, v.key);
    if (!std::isfinite(value)) continue;
    const double f = Fraction(v, value);
    if (f < kAtBoundFraction || f > 1 - kAtBoundFraction)
      checks.push_back({"design variable " + v.key, fmt::format("{} {} at its {} bound", Number(value), UnitOf(v.key), f < 0.5 ? "lower" : "upper"),
                        "inside its bounds", Verdict::kWarn,
                        "the bound, not the physics, holds the design here: confirm the bound is a real limit of the machine"});
  }
  // every scenario's drop checks at the optimum, each prefixed with the scenario
  for (const OptimizeScenarioDef& s : study.optimize.scenarios) {
    const Json verdicts = optimum.value("scenarios", Json::object()).value(s.name, Json::object()).value("verdicts", Json());
    for (Check check : ChecksOfVerdicts(verdicts)) {
      check.what = s.name + ": " + check.what;
      checks.push_back(check);
    }
  }
  return checks;
}

// "+12.3 %" of a number of summary.json, "n/a" when it is not one
std::string Percent(const Json& value) {
  return value.is_number() ? fmt::format("{:+.1f} %", value.get<double>()) : "n/a";
}

// A linear estimate of the objective's change, flagged where it exceeds the objective itself (it would take a
// positive objective below zero): there it says the objective falls steeply, not by how much.
std::string EstimatePercent(const Json& value) {
  const std::string text = Percent(value);
  return value.is_number() && std::abs(value.get<double>()) > 100 ? text + "<br><small>beyond the linear range</small>"
                                                                     : text;
}

std::string Text(const Json& object, const char* key) {
  const Json value = object.value(key, Json());
  return value.is_string() ? value.get<std::string>() : "";
}

// What holds the optimum (summary.json "what_holds_the_optimum", optim/sensitivity.h): the variables on a bound
// and the active constraints, each with what relaxing it by 10 % would buy; then what the design did to the
// whirl of each scenario ("whirl", optim/design_review.h). At the top of the report: it is why the optimum is
// where it is.
std::string HoldsHtml(const Study& study, const Json& o) {
  const Json holds = o.value("what_holds_the_optimum", Json::object());
  const Json whirl = o.value("whirl", Json::object());
  std::string html;
  if (!Text(whirl, "summary").empty()) html += "<p><b>" + Escape(Text(whirl, "summary")) + "</b></p>\n";
  if (holds.value("computed", false)) {
    std::string held, rows;
    int held_count = 0;
    for (const Json& v : holds.value("variables", Json::array())) {
      const std::string bound = Text(v, "bound");
      if (bound == "none" || bound.empty()) continue;
      const std::string key = Text(v, "key");
      held += (held.empty() ? "" : ", ") + key + " (" + bound + ")";
      ++held_count;
      rows += fmt::format("<tr><td>{}</td><td>{} bound {} {}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                          "<td class=\"num\"><b>{}</b></td></tr>\n",
                          Escape(key), bound, Number(v.value("bound_value", Json())), Escape(UnitOf(key)),
                          Number(v.value("slope_into_box", Json())),
                          Number(v.value("relaxed_bound", Json())) + " " + Escape(UnitOf(key)),
                          EstimatePercent(v.value("objective_change_if_relaxed_percent", Json())));
    }
    std::string active;
    for (const Json& c : holds.value("constraints", Json::array())) {
      if (!c.value("active", false)) continue;
      const std::string metric = Text(c, "metric");
      active += (active.empty() ? "" : ", ") + metric;
      rows += fmt::format("<tr><td>constraint {}</td><td>active at its limit {}</td><td class=\"num\">{} (multiplier)</td>"
                          "<td class=\"num\">limit {}</td><td class=\"num\"><b>{}</b></td></tr>\n",
                          Escape(metric), Number(c.value("limit", Json())), Number(c.value("multiplier", Json())),
                          Number(c.value("relaxed_limit", Json())), EstimatePercent(c.value("objective_change_if_relaxed_percent", Json())));
    }
    const std::size_t n = study.optimize.variables.size();
    if (held.empty() && active.empty())
      html += "<p>No design variable ends on a bound and no constraint is active: the optimum is an interior one, "
              "set by the physics rather than by the box or a limit.</p>\n";
    else
      html += fmt::format("<p>The optimum is held by {}{}{}. What relaxing each by 10 % would buy, estimated "
                          "linearly from the slope at the optimum (an estimate, not a new optimization: the objective "
                          "may bend, and another bound or constraint may take over; an estimate beyond −100 % says only that the objective "
                          "falls steeply there, a run with the bound or limit relaxed says by how much):</p>\n",
                          held.empty() ? "" : fmt::format("the box: {} of {} design variables on a bound ({})",
                                                          held_count, n, Escape(held)),
                          !held.empty() && !active.empty() ? "; and by " : "",
                          active.empty() ? "" : "the active constraint" + std::string(active.find(',') == std::string::npos ? " " : "s ") + Escape(active));
    if (!rows.empty())
      html += "<table><tr><th>what</th><th>held at</th><th>slope into the box [objective per box width]</th>"
              "<th>relaxed by 10 % to</th><th>objective change (estimate)</th></tr>\n" + rows + "</table>\n";
    html += fmt::format("<p class=\"note\">Method: {}. Cost: {} extra designs ({} simulated, {} drops; the rest were "
                        "already in the run's cache), {} s; they are the last rows of <code>evaluations.csv</code>.{}</p>\n",
                        Escape(Text(holds, "method")), Number(holds.value("extra_designs", Json())),
                        Number(holds.value("extra_designs_simulated", Json())), Number(holds.value("extra_drops_simulated", Json())),
                        fmt::format("{:.2g}", NumberOr(holds, "wall_time_s")),
                        Text(holds, "message").empty() ? "" : " " + Escape(Text(holds, "message")) + ".");
  } else if (!holds.empty()) {
    html += "<p>What holds the optimum was not estimated: " +
            Escape(Text(holds, "message").empty() ? std::string("the run did not end with a usable optimum") : Text(holds, "message")) + ".</p>\n";
  }
  // the whirl of each scenario, baseline against optimum
  std::string rows;
  for (const Json& r : whirl.value("scenarios", Json::array())) {
    const Json speed = r.value("drop_speed_rpm", Json::object()), limit = r.value("limit_speed_estimate_rpm", Json::object());
    const Json state = r.value("whirl_state", Json::object());
    const bool changed = r.value("whirl_state_changed", false);
    rows += fmt::format("<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
                        "<td>{}</td><td{}>{}</td></tr>\n",
                        Escape(Text(r, "scenario")), Number(speed.value("optimum", Json())),
                        Number(limit.value("baseline", Json())), Number(limit.value("optimum", Json())),
                        Escape(Text(state, "baseline")), changed ? " class=\"review\"" : "",
                        Escape(Text(state, "optimum")) + (changed ? " (changed)" : ""));
  }
  if (!rows.empty())
    html += "<table><tr><th>scenario</th><th>drop speed [r/min]</th><th>limit-speed estimate, baseline [r/min]</th>"
            "<th>limit-speed estimate, optimum [r/min]</th><th>whirl state, baseline</th><th>whirl state, optimum</th></tr>\n" +
            rows + "</table>\n<p class=\"note\">The limit speed here is an " + Escape(Text(whirl, "limit_speed_source")) + ".</p>\n";
  return html;
}

std::string ScenarioTableHtml(const Study& study, const Json& o) {
  struct Row { const char* label; const char* metric; double scale; const char* unit; };
  const Row rows[] = {
      {"peak radial contact force", "peak_radial_force_N", 1e-3, "kN"},
      {"settled radial force", "settled_radial_force_N", 1e-3, "kN"},
      {"peak axial contact force", "peak_axial_force_N", 1e-3, "kN"},
      {"peak contact stress", "peak_contact_stress_Pa", 1e-6, "MPa"},
      {"settled orbit radius", "orbit_radius_m", 1e3, "mm"},
      {"whirl ratio", "whirl_ratio", 1.0, "-"},
      {"synchronous whirl (1) or not (0)", "is_synchronous_whirl", 1.0, "-"},
      {"inner-ring temperature rise", "temperature_rise_K.inner_ring", 1.0, "K"},
      {"ball-set temperature rise", "temperature_rise_K.balls", 1.0, "K"},
      {"inner-ring heating rate (settled)", "inner_ring_heating_rate_K_per_s", 1.0, "K/s"},
      {"energy dissipated by bearing drag", "dissipated_energy.bearing_drag", 1.0, "J"},
  };
  const Json baseline = o.value("baseline", Json::object()), optimum = o.value("optimum", Json::object());
  std::string html = "<table><tr><th>scenario</th><th>metric</th><th>unit</th><th>baseline</th><th>optimum</th><th>change</th></tr>\n";
  for (const OptimizeScenarioDef& s : study.optimize.scenarios)
    for (const Row& r : rows) {
      const double before = ScenarioValue(baseline, s.name, r.metric), after = ScenarioValue(optimum, s.name, r.metric);
      const double change = 100.0 * (after - before) / std::abs(before);
      html += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                          Escape(s.name), r.label, r.unit, Number(before, r.scale), Number(after, r.scale),
                          std::isfinite(change) && before != 0 ? fmt::format("{:+.1f} %", change) : "");
    }
  html += fmt::format("<tr><td colspan=\"3\"><b>objective</b> ({} over the scenarios)</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>\n",
                      Escape(optim::AggregationName(study.optimize.aggregate)), Number(baseline.value("objective", Json())),
                      Number(optimum.value("objective", Json())),
                      o.contains("improvement_percent") ? fmt::format("{:+.1f} %", -NumberOr(o, "improvement_percent")) : "");
  return html + "</table>\n";
}

std::string VariablesHtml(const Study& study, const Json& o) {
  const Json x = o.value("optimum", Json::object()).value("x", Json::object());
  std::string html = "<table><tr><th>design variable</th><th>unit</th><th>lower</th><th>initial</th><th>optimum</th><th>upper</th><th>scale</th><th>position in bounds</th></tr>\n";
  for (const OptimizeVariableDef& v : study.optimize.variables) {
    const double value = NumberOr(x, v.key);
    const double f = Fraction(v, value);
    html += fmt::format("<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td><td class=\"num\">{}</td></tr>\n",
                        Escape(v.key), Escape(UnitOf(v.key)), Number(v.lower), Number(v.initial), Number(value), Number(v.upper),
                        v.log_scale ? "log" : "linear",
                        !std::isfinite(f) ? "n/a" : f < kAtBoundFraction ? "at lower bound" : f > 1 - kAtBoundFraction ? "at upper bound" : fmt::format("{:.0f} %", 100 * f));
  }
  return html + "</table>\n";
}

std::string RunHtml(const Study& study, const Json& o) {
  std::string html = "<table><tr><th>optimizer</th><th>value</th></tr>\n";
  auto row = [&](const std::string& what, const std::string& value) {
    html += "<tr><td>" + Escape(what) + "</td><td>" + Escape(value) + "</td></tr>\n";
  };
  row("algorithm", o.value("algorithm", std::string(optim::AlgorithmName(study.optimize.algorithm))) +
                       (o.value("algorithm_note", std::string()).empty() ? "" : " (" + o.value("algorithm_note", std::string()) + ")"));
  row("termination", o.value("termination", std::string("n/a")));
  row("evaluations (designs)", fmt::format("{} ({} simulated, {} replayed from evaluations.csv)", Number(o.value("evaluations", Json())),
                                           Number(o.value("simulated", Json())), Number(o.value("replayed", Json()))));
  row("simulations (drops)", Number(o.value("simulations", Json())));
  row("wall time", Number(o.value("wall_time_s", Json())) + " s");
  // a rerun that replayed every evaluation simulated nothing: its rate says nothing
  if (NumberOr(o, "simulated") > 0) row("evaluations per second", Number(o.value("evaluations_per_second", Json())));
  row("budget", fmt::format("{} evaluations, {} s, xtol_rel {}, ftol_rel {}", study.optimize.max_evaluations,
                            study.optimize.max_time_s > 0 ? Number(study.optimize.max_time_s) : "unlimited",
                            Number(study.optimize.xtol_rel), Number(study.optimize.ftol_rel)));
  std::string objective;
  for (const OptimizeTermDef& t : study.optimize.terms)
    objective += fmt::format("{}{} × {}", objective.empty() ? "" : " + ", Number(t.weight), t.metric);
  row("objective", std::string(optim::AggregationName(study.optimize.aggregate)) + " over the scenarios of " + objective + ", each term over its reference (the baseline's value unless given)");
  std::string scenarios;
  for (const OptimizeScenarioDef& s : study.optimize.scenarios) {
    std::string set;
    for (const auto& [key, value] : s.set) set += fmt::format("{}{} = {}", set.empty() ? "" : ", ", key, Number(value));
    scenarios += (scenarios.empty() ? "" : "; ") + s.name + (set.empty() ? "" : " (" + set + ")");
  }
  row("scenarios", scenarios);
  return html + "</table>\n";
}

// The plots over the evaluations, from evaluations.csv (an interrupted run has it too).
std::vector<std::string> HistoryPlots(const Study& study, const Table& evaluations) {
  std::vector<std::string> svgs;
  const std::vector<double>* index = evaluations.Column("index");
  const std::vector<double>* objective = evaluations.Column("objective");
  const std::vector<double>* feasible = evaluations.Column("feasible");
  if (!index || !objective || index->empty()) return svgs;

  {  // convergence: every design's objective, feasible or not, and the best feasible so far
    PlotSeries good, bad, best;
    good.columns = bad.columns = best.columns = {{}, {}};
    double best_so_far = std::nan("");
    for (std::size_t r = 0; r < index->size(); ++r) {
      const bool ok = feasible && (*feasible)[r] >= 0.5 && std::isfinite((*objective)[r]);
      PlotSeries& target = ok ? good : bad;
      target.columns[0].push_back((*index)[r]);
      target.columns[1].push_back((*objective)[r]);
      if (ok && !((*objective)[r] >= best_so_far)) best_so_far = (*objective)[r];
      best.columns[0].push_back((*index)[r]);
      best.columns[1].push_back(best_so_far);
    }
    good.style = "points pt 7 ps 0.5 lc rgb '#1f77b4'";
    good.title = "feasible design";
    bad.style = "points pt 6 ps 0.6 lc rgb '#d62728'";
    bad.title = "infeasible or failed design";
    best.style = "steps lw 2 lc rgb '#2ca02c'";
    best.title = "best feasible so far";
    svgs.push_back(RenderSvg({"convergence history", "evaluation [-]", "objective [-]", {good, bad, best},
                              "set logscale y", kPlotWidthPx, kPlotHeightPx}));
  }
  {  // the design variables, each as its position in its bounds (log-scaled ones in log)
    Plot plot{"design variables over the evaluations", "evaluation [-]", "position in bounds [-] (0 lower, 1 upper)", {},
              "set yrange [-0.05:1.05]", kPlotWidthPx, kPlotHeightPx};
    for (const OptimizeVariableDef& v : study.optimize.variables) {
      const std::vector<double>* column = evaluations.Column(v.key);
      if (!column) continue;
      PlotSeries s;
      s.columns = {*index, {}};
      for (double value : *column) s.columns[1].push_back(Fraction(v, value));
      s.title = v.key + (v.log_scale ? " (log)" : "");
      s.style = "linespoints lw 1 pt 7 ps 0.3";
      plot.series.push_back(s);
    }
    svgs.push_back(RenderSvg(plot));
  }
  for (std::size_t c = 0; c < study.optimize.constraints.size(); ++c) {  // each constraint's value and its limit
    const OptimizeConstraintDef& def = study.optimize.constraints[c];
    // evaluations.csv names the column "constraint METRIC <= LIMIT" (or >=)
    const std::string prefix = "constraint " + def.metric + (def.at_most ? " <= " : " >= ");
    const std::vector<double>* column = nullptr;
    std::string unit = "-";
    for (std::size_t i = 0; i < evaluations.names.size(); ++i)
      if (evaluations.names[i].rfind(prefix, 0) == 0) column = &evaluations.columns[i], unit = evaluations.units[i];
    if (!column) continue;
    PlotSeries value, limit;
    value.columns = {*index, *column};
    value.style = "linespoints lw 1 pt 7 ps 0.4 lc rgb '#1f77b4'";
    value.title = fmt::format("{} (worst scenario)", def.metric);
    limit.columns = {{index->front(), index->back()}, {def.limit, def.limit}};
    limit.style = "lines lw 2 dt 2 lc rgb '#cc0000'";
    limit.title = fmt::format("limit {} {}", def.at_most ? "≤" : "≥", Number(def.limit));
    svgs.push_back(RenderSvg({"constraint over the evaluations: " + def.metric, "evaluation [-]",
                              def.metric + " [" + unit + "]", {value, limit}, "", kPlotWidthPx, kPlotHeightPx}));
  }
  return svgs;
}

// Per scenario the baseline and the optimum drop overlaid: radial force, orbit with both clearances, inner-ring
// temperature (when the thermal model is on).
std::vector<std::string> TracePlots(const fs::path& folder, const Study& study, const Json& o, std::vector<std::string>* missing) {
  std::vector<std::string> svgs;
  const double c_base = StudyValue(study, "tdb.radial_clearance");
  const double c_opt = NumberOr(o.value("optimum", Json::object()).value("x", Json::object()), "tdb.radial_clearance");
  for (const OptimizeScenarioDef& s : study.optimize.scenarios) {
    const fs::path dir = folder / "scenarios" / s.name;
    const std::optional<std::string> base_text = ReadText(dir / "baseline_timeseries.csv");
    const std::optional<std::string> opt_text = ReadText(dir / "optimum_timeseries.csv");
    if (!base_text || !opt_text) {
      missing->push_back("scenarios/" + s.name + "/{baseline,optimum}_timeseries.csv (no overlaid traces for " + s.name + ")");
      continue;
    }
    const Table base = ParseCsv(*base_text), opt = ParseCsv(*opt_text);
    auto curve = [](const Table& table, const std::string& x, const std::string& y, double sx, double sy, double oy,
                    const std::string& title, const std::string& style) {
      PlotSeries series;
      series.title = title;
      series.style = style;
      if (table.Column(x) && table.Column(y)) {
        const std::vector<std::size_t> rows = Thin(table.rows(), 2500);
        series.columns = {Pick(*table.Column(x), rows, sx), Pick(*table.Column(y), rows, sy, oy)};
      }
      return series;
    };
    const std::string kBase = "lines lw 1 lc rgb '#7f7f7f'", kOpt = "lines lw 1.2 lc rgb '#1f77b4'";
    svgs.push_back(RenderSvg({s.name + ": radial contact force", "t [s]", "F_r [kN]",
                              {curve(base, "t", "radial_force", 1, 1e-3, 0, "baseline", kBase),
                               curve(opt, "t", "radial_force", 1, 1e-3, 0, "optimum", kOpt)}, "", kPlotWidthPx, kPlotHeightPx}));
    // in the bore (relative to the inner ring, which moves with the support): where the clearance circles
    // bound it
    Plot orbit{s.name + ": orbit of the journal centre in the bore", "x - x_ring [mm]", "y - y_ring [mm]",
               {OrbitInBore(base, Thin(base.rows(), 2500), "baseline", "lines lw 0.6 lc rgb '#7f7f7f'"),
                OrbitInBore(opt, Thin(opt.rows(), 2500), "optimum", "lines lw 0.8 lc rgb '#1f77b4'")},
               "set size ratio -1", kPlotWidthPx, kOrbitHeightPx};
    PlotSeries circle_base = ClearanceCircle(c_base);
    circle_base.title = "baseline " + circle_base.title;
    circle_base.style = "lines lw 1.2 dt 2 lc rgb '#7f7f7f'";
    orbit.series.push_back(circle_base);
    if (std::isfinite(c_opt)) {
      PlotSeries circle_opt = ClearanceCircle(c_opt);
      circle_opt.title = "optimum " + circle_opt.title;
      orbit.series.push_back(circle_opt);
    }
    svgs.push_back(RenderSvg(orbit));
    if (base.Column("T_inner_ring") && opt.Column("T_inner_ring"))
      svgs.push_back(RenderSvg({s.name + ": inner-ring temperature", "t [s]", "temperature [°C]",
                                {curve(base, "t", "T_inner_ring", 1, 1, -273.15, "baseline", kBase),
                                 curve(opt, "t", "T_inner_ring", 1, 1, -273.15, "optimum", kOpt)},
                                "", kPlotWidthPx, kPlotHeightPx}));
  }
  return svgs;
}

// ---- robust design (summary.json "optimize.robust", optim/uncertainty.h)

// A metric's engineering unit and the factor from SI: mm for lengths, MPa for pressures, kN for forces.
std::pair<std::string, double> EngineeringUnit(const std::string& si_unit) {
  if (si_unit == "m") return {"mm", 1e3};
  if (si_unit == "Pa") return {"MPa", 1e-6};
  if (si_unit == "N") return {"kN", 1e-3};
  return {si_unit, 1.0};
}

// The limit of a constraint role "constraint <= 4200000000" in SI, and whether it is an upper one; NaN when none.
double RoleLimit(const std::string& role, bool* upper) {
  const std::size_t at = role.find_first_of("<>");
  if (role.rfind("constraint ", 0) != 0 || at == std::string::npos || at + 3 > role.size()) return std::nan("");
  *upper = role[at] == '<';
  return std::strtod(role.c_str() + at + 3, nullptr);
}

// The robust design against the nominal one, over the same samples: the sample set, the designs, the objective
// over the samples, and per objective and constraint metric and scenario its nominal value and spread (a
// constraint's sample beyond its limit marked), then the metrics against the uncertain key's sampled value.
std::string RobustHtml(const Study& study, const Json& robust, std::vector<std::string>* svgs) {
  std::string html;
  const Json designs = robust.value("designs", Json::object());
  const Json nominal_run = robust.value("nominal_run", Json::object());
  const Json parameters = robust.value("parameters", Json::array());
  const Json aggregate = robust.value("aggregate", Json::object());
  const double q = NumberOr(robust, "quantile");
  std::string uncertain;
  for (const Json& p : parameters)
    uncertain += (uncertain.empty() ? "" : ", ") + Escape(Text(p, "key")) + " " + Escape(Text(p, "distribution"));
  html += fmt::format(
      "<p>Every design is judged on the same {} samples of {} ({}, seed {}): the objective is the <b>{}</b> over the "
      "samples of the objective at each sample (the {} over the scenarios), each constraint the <b>{}</b> of its "
      "value at each sample. The <b>nominal optimum</b> is the optimum of the same problem at the model's values "
      "(the study's scenarios without the uncertainty: {} designs, {} simulated, {:.1f} s, same optimizer and "
      "baseline), judged here on the same samples; the <b>robust optimum</b> is this run's optimum.{}</p>\n",
      Number(robust.value("samples", Json())), uncertain,
      Text(robust, "sampling") == "sobol" ? "Sobol' points with a digital shift" : "a Latin hypercube",
      Number(robust.value("seed", Json())), Escape(Text(aggregate, "objective")),
      Escape(optim::AggregationName(study.optimize.aggregate)), Escape(Text(aggregate, "constraints")),
      Number(nominal_run.value("evaluations", Json())), Number(nominal_run.value("simulated", Json())),
      NumberOr(nominal_run, "wall_time_s"),
      Text(nominal_run, "message").empty() ? "" : " <b>" + Escape(Text(nominal_run, "message")) + ".</b>");
  struct Shown { const char* key; const char* label; };
  std::vector<Shown> shown = {{"baseline", "baseline"}, {"nominal_optimum", "nominal optimum"},
                              {"robust_optimum", "robust optimum"}};
  shown.erase(std::remove_if(shown.begin(), shown.end(), [&](const Shown& s) { return !designs.contains(s.key); }),
              shown.end());

  // the designs and their objective over the samples
  std::string head = "<tr><th>design</th>";
  for (const OptimizeVariableDef& v : study.optimize.variables) head += "<th>" + Escape(v.key) + "</th>";
  html += "<table>" + head +
          "<th>objective over the samples</th><th>objective per sample: min … max</th><th>feasible over the samples</th></tr>\n";
  for (const Shown& s : shown) {
    const Json d = designs.value(s.key, Json::object());
    std::string row = fmt::format("<tr><td>{}</td>", s.label);
    for (const OptimizeVariableDef& v : study.optimize.variables) {
      // in its engineering unit where a person reads one (0.15 mm), else SI with its unit (1.8e+08 N/m)
      const double value = NumberOr(d.value("x", Json::object()), v.key);
      const KeySpec* spec = FindKey(v.key);
      const std::string engineering = spec && std::isfinite(value) ? InEngineeringUnit(spec->dimension, value) : "";
      row += "<td class=\"num\">" + Escape(engineering.empty() ? Number(value) + " " + UnitOf(v.key) : engineering) + "</td>";
    }
    std::vector<double> per_sample;
    for (const Json& j : d.value("sample_objectives", Json::array()))
      if (j.is_number()) per_sample.push_back(j.get<double>());
    const auto [lo, hi] = per_sample.empty() ? std::pair<double, double>{NAN, NAN}
                                             : std::pair<double, double>{*std::min_element(per_sample.begin(), per_sample.end()),
                                                                         *std::max_element(per_sample.begin(), per_sample.end())};
    const bool feasible = d.value("feasible", false);
    row += fmt::format("<td class=\"num\"><b>{}</b></td><td class=\"num\">{} … {}</td><td class=\"{}\">{}</td></tr>\n",
                       Number(d.value("objective", Json())), Number(lo), Number(hi), feasible ? "pass" : "fail",
                       feasible ? "yes" : "no");
    html += row;
  }
  html += "</table>\n";

  // every objective and constraint metric per scenario over the samples, the objective's first
  const Json metrics = designs.value("robust_optimum", Json::object()).value("metrics", Json::object());
  std::vector<std::pair<std::string, Json>> first;
  for (auto it = metrics.begin(); it != metrics.end(); ++it) first.emplace_back(it.key(), it.value());
  std::stable_sort(first.begin(), first.end(), [](const auto& a, const auto& b) {
    return (Text(a.second, "role") == "objective") > (Text(b.second, "role") == "objective");
  });
  // a limit's unit after its number: none for a dimensionless one ("≥ 1", not "≥ 1 1")
  auto unit_text = [](const std::string& unit) {
    return unit == "-" || unit == "1" || unit.empty() ? std::string() : " " + unit;
  };
  html += fmt::format("<table><tr><th>metric</th><th>scenario</th><th>design</th><th>unit</th><th>nominal</th>"
                      "<th>min</th><th>median</th><th>{:g} % quantile</th><th>max</th></tr>\n", 100 * q);
  for (const auto& [metric, entry] : first) {
    const std::string role = Text(entry, "role");
    const auto [unit, scale] = EngineeringUnit(Text(entry, "unit"));
    bool upper = true;
    const double limit = RoleLimit(role, &upper);
    auto cell = [&, scale = scale](const Json& value) {
      const bool beyond = value.is_number() && std::isfinite(limit) &&
                          (upper ? value.get<double>() > limit * (1 + 1e-9) : value.get<double>() < limit * (1 - 1e-9));
      return fmt::format("<td class=\"num{}\">{}</td>", beyond ? " fail" : "", Number(value, scale));
    };
    for (const OptimizeScenarioDef& scenario : study.optimize.scenarios)
      for (const Shown& s : shown) {
        if (std::string(s.key) == "baseline") continue;
        const Json spread = designs.value(s.key, Json::object()).value("metrics", Json::object()).value(metric, Json::object())
                                .value("scenarios", Json::object()).value(scenario.name, Json::object());
        html += fmt::format("<tr><td>{}<br><span class=\"meta\">{}</span></td><td>{}</td><td>{}</td><td>{}</td>", Escape(metric),
                            Escape(std::isfinite(limit) ? fmt::format("constraint {} {}", upper ? "≤" : "≥", Number(limit, scale) + unit_text(unit)) : role),
                            Escape(scenario.name), s.label, Escape(unit));
        for (const char* column : {"nominal", "min", "median", "quantile", "max"}) html += cell(spread.value(column, Json()));
        html += "</tr>\n";
      }
  }
  html += "</table>\n<p class=\"note\">A red cell is beyond its constraint's limit. The nominal column is the drop at "
          "the model's values (not one of the samples); the objective and the constraints are taken over the samples only. "
          "The sections below (verdicts, baseline and optimum, the drops) show the robust optimum's drops at the model's "
          "values; their objective is the one over the samples.</p>\n";

  // the metrics against the first uncertain key's sampled value, both optima and every scenario
  const Json values = robust.value("sample_values", Json::array());
  const std::string key = parameters.empty() ? std::string() : Text(parameters[0], "key");
  std::vector<double> x;
  for (const Json& v : values) x.push_back(NumberOr(v, key));
  if (x.empty() || key.empty()) return html;
  std::vector<std::size_t> order(x.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  const char* colours[] = {"#d62728", "#1f77b4"};
  const std::string key_unit = UnitOf(key).empty() || UnitOf(key) == "-" ? "1" : UnitOf(key);  // [1]: dimensionless
  for (const auto& [metric, entry] : first) {
    const auto [unit, scale] = EngineeringUnit(Text(entry, "unit"));
    Plot plot{metric + " over the samples", key + " [" + key_unit + "]", metric + " [" + unit + "]", {}, "",
              kPlotWidthPx, kPlotHeightPx};
    int c = 0;
    for (const Shown& s : shown) {
      if (std::string(s.key) == "baseline") continue;
      int dash = 1;
      for (const OptimizeScenarioDef& scenario : study.optimize.scenarios) {
        const Json samples = designs.value(s.key, Json::object()).value("metrics", Json::object()).value(metric, Json::object())
                                 .value("scenarios", Json::object()).value(scenario.name, Json::object()).value("samples", Json::array());
        PlotSeries series;
        series.columns = {{}, {}};
        for (std::size_t i : order)
          if (i < samples.size() && samples[i].is_number()) {
            series.columns[0].push_back(x[i]);
            series.columns[1].push_back(samples[i].get<double>() * scale);
          }
        series.title = std::string(s.label) + ", " + scenario.name;
        series.style = fmt::format("linespoints lw 1.5 dt {} pt 7 ps 0.6 lc rgb '{}'", dash++, colours[c % 2]);
        plot.series.push_back(series);
      }
      ++c;
    }
    bool upper = true;
    const double limit = RoleLimit(Text(entry, "role"), &upper);
    if (std::isfinite(limit)) {
      PlotSeries line;
      line.columns = {{x[order.front()], x[order.back()]}, {limit * scale, limit * scale}};
      line.style = "lines lw 2 dt 2 lc rgb '#555555'";
      line.title = fmt::format("limit {} {}{}", upper ? "≤" : "≥", Number(limit, scale), unit_text(unit));
      plot.series.push_back(line);
    }
    svgs->push_back(RenderSvg(plot));
  }
  return html;
}

}  // namespace

KindReport OptimizeReport(const fs::path& folder, const Study& study, const Json& summary) {
  KindReport report;
  const Json o = summary.value("optimize", Json::object());
  if (o.empty()) report.missing.push_back("summary.json (the optimization did not finish: no optimum, no verdicts)");
  const std::optional<std::string> evaluations_text = ReadText(folder / "evaluations.csv");
  if (!evaluations_text) report.missing.push_back("evaluations.csv (no history of the designs tried)");

  std::string& body = report.body;
  if (!o.empty()) {
    const std::string holds = HoldsHtml(study, o);
    const std::string pareto = ParetoHtml(study, o, &report.plots);
    if (!pareto.empty()) body += "<h2>Pareto front</h2>\n" + pareto;
    if (!holds.empty()) body += "<h2>What holds the optimum</h2>\n" + holds;
    if (o.contains("robust")) {
      std::vector<std::string> robust_svgs;
      const std::string robust = RobustHtml(study, o["robust"], &robust_svgs);  // before PlotsHtml reads the plots
      body += "<h2>Robust design: the nominal and the robust optimum over the samples</h2>\n" + robust +
              PlotsHtml(robust_svgs);
      report.plots += static_cast<int>(robust_svgs.size());
    }
    body += "<h2>Verdicts</h2>\n" + ChecksHtml(OptimizeChecks(study, o));
    body += "<h2>Baseline and optimum</h2>\n<p>The initial design of the study against the optimum, in every scenario "
            "(changes relative to the baseline).</p>\n" + ScenarioTableHtml(study, o);
    body += "<h2>Design variables</h2>\n" + VariablesHtml(study, o);
  }
  std::vector<std::string> svgs;
  if (evaluations_text) svgs = HistoryPlots(study, ParseCsv(*evaluations_text));
  if (!svgs.empty()) body += "<h2>Optimization history</h2>\n" + PlotsHtml(svgs);
  report.plots += static_cast<int>(svgs.size());
  if (!o.empty()) {
    const std::vector<std::string> traces = TracePlots(folder, study, o, &report.missing);
    if (!traces.empty()) body += "<h2>Drops of the baseline and the optimum</h2>\n" + PlotsHtml(traces);
    report.plots += static_cast<int>(traces.size());
    body += "<h2>Optimizer</h2>\n" + RunHtml(study, o);
  }
  body += "<h2>Inputs</h2>\n<p>The base design (every model key, in SI and in engineering units; highlighted rows differ from the default). "
          "The design variables above replace their keys.</p>\n" + InputsHtml(study);
  return report;
}

}  // namespace tdb::report

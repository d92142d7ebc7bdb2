// The report body of a simulate run: verdicts, headline metrics, the paper's six panels (Figures 5 and 6) with
// the excursion and the bearing capacity over the drop, the energy and heat tables, the inputs and the solver
// statistics. A long drop (a run-down, docs/MODEL.md §14) opens with how it ended, shows the whole drop as
// envelopes over equal stretches of time, and the impact phase and each transition at full resolution.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/metrics.h"
#include "report/gnuplot.h"
#include "report/kinds.h"

namespace tdb::report {
namespace {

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
      {"settled whirl speed", "whirl_speed_rad_s", 1.0 / kRpm, "r/min"},
      {"settled rotor speed", "rotor_speed_rad_s", 1.0 / kRpm, "r/min"},
      {"whirl ratio", "whirl_ratio", 1.0, ""},
      {"directivity index", "directivity_index", 1.0, ""},
      {"radial contact fraction", "radial_contact_fraction", 1.0, ""},
      {"ring spin-up time (from first impact)", "ring_spinup_time_s", 1e3, "ms"},
      {"peak radial contact stress", "peak_radial_contact_stress_Pa", 1e-6, "MPa"},
      {"peak end-face pressure", "peak_axial_contact_pressure_Pa", 1e-6, "MPa"},
      {"inner-ring heating rate (settle window)", "inner_ring_heating_rate_K_per_s", 1.0, "K/s"},
      {"peak thermally induced load", "peak_thermal_load_N", 1e-3, "kN"},
      {"largest excursion from the housing axis", "peak_excursion_m", 1e3, "mm"},
      {"… at", "peak_excursion_time_s", 1e3, "ms"},
      {"largest excursion in the bore (from the ring's centre)", "peak_bore_excursion_m", 1e3, "mm"},
      {"largest ball load", "peak_ball_load_N", 1e-3, "kN"},
      {"largest raceway pressure", "peak_raceway_pressure_Pa", 1e-6, "MPa"},
      {"largest static equivalent load P0 of the set", "peak_static_equivalent_load_N", 1e-3, "kN"},
      {"static load rating C0 of the set", "static_load_rating_N", 1e-3, "kN"},
      {"smallest static safety s0", "min_static_safety", 1.0, ""},
      {"rolling damage (ISO 281 Miner sum, an indicator)", "rolling_damage", 1.0, ""},
      {"largest end-face pV", "peak_end_face_pv_Pa_m_s", 1e-6, "MPa·m/s"},
      {"largest end-face friction power density", "peak_end_face_power_density_W_m2", 1e-6, "MW/m²"},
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
                          Number(value), Number(NumberOr(m.value("max_temperature_K", Json::object()), name) - 273.15));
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


// ---- the long drop (docs/MODEL.md §14)

constexpr double kZeroCelsius = 273.15;  // [K]

// A time as a person reads it: seconds, with minutes beside them past two minutes.
std::string Duration(double seconds) {
  if (!std::isfinite(seconds)) return "n/a";
  if (std::fabs(seconds) < 120) return fmt::format("{:.4g} s", seconds);
  return fmt::format("{:.4g} s ({:.1f} min)", seconds, seconds / 60);
}

std::string Rpm(double rad_s) { return std::isfinite(rad_s) ? fmt::format("{:.4g} r/min", rad_s / kRpm) : "n/a"; }

// Whether the folder holds a long drop: a decimated series, or a drop that ended otherwise than at its time limit.
// A drop of a fixed duration at full resolution (every study before the run-down) keeps the report it had.
bool IsLongDrop(const Table& series, const Json& drop) {
  if (series.Column("full_resolution")) return true;
  const Json end = drop.value("end", Json());
  return end.is_string() && end.get<std::string>() != "time_limit";
}

// The time axis of the whole drop: seconds, or minutes for a drop longer than ten.
struct TimeAxis {
  double scale = 1.0;  // shown = t [s] * scale
  std::string label = "t [s]";
};
TimeAxis AxisFor(double end_s) {
  if (end_s > 600) return {1.0 / 60, "t [min]"};
  return {};
}

}  // namespace

Binned BinChannel(const Table& series, const std::string& name, double time_scale, double scale, double offset,
                  std::size_t bins) {
  Binned out;
  const std::vector<double>* t = series.Column("t");
  const std::vector<double>* v = series.Column(name);
  if (!t || !v || t->empty()) return out;
  const std::vector<double>* lo = series.Column(name + "_min");
  const std::vector<double>* hi = series.Column(name + "_max");
  const double t0 = t->front(), t1 = t->back();
  const double width = t1 > t0 ? (t1 - t0) / static_cast<double>(bins) : 1.0;
  std::size_t current = static_cast<std::size_t>(-1);
  for (std::size_t i = 0; i < t->size(); ++i) {
    const double value = (*v)[i];
    if (!std::isfinite((*t)[i]) || !std::isfinite(value)) continue;
    const std::size_t bin = std::min(bins - 1, static_cast<std::size_t>(((*t)[i] - t0) / width));
    const double low = lo && std::isfinite((*lo)[i]) ? std::min((*lo)[i], value) : value;
    const double high = hi && std::isfinite((*hi)[i]) ? std::max((*hi)[i], value) : value;
    if (bin != current) {
      current = bin;
      out.t.push_back((*t)[i] * time_scale);
      out.value.push_back(value * scale + offset);
      out.lo.push_back(low * scale + offset);
      out.hi.push_back(high * scale + offset);
      continue;
    }
    out.t.back() = (*t)[i] * time_scale;
    out.value.back() = value * scale + offset;
    out.lo.back() = std::min(out.lo.back(), low * scale + offset);
    out.hi.back() = std::max(out.hi.back(), high * scale + offset);
  }
  return out;
}

namespace {

constexpr std::size_t kWholeDropBins = 1500;

// What the whole-drop panels share: the range of the drop, the transitions as dotted lines, and the part past
// valid_until_s greyed and labelled as outside the model's validity.
std::string WholeDropExtra(const TimeAxis& axis, double t0, double t1, const Json& drop, std::string* title) {
  std::string extra = fmt::format("set xrange [{}:{}]\n", t0 * axis.scale, t1 * axis.scale);
  int arrow = 1;
  for (const Json& transition : drop.value("transitions", Json::array())) {
    const double at = NumberOr(transition, "time_s");
    if (std::isfinite(at))
      extra += fmt::format("set arrow {} from {}, graph 0 to {}, graph 1 nohead dt 3 lw 1 lc rgb '#6b7280' back\n",
                           arrow++, at * axis.scale, at * axis.scale);
  }
  const double valid = NumberOr(drop, "valid_until_s");
  if (std::isfinite(valid) && valid < t1) {
    // in front, translucent: the curves there show greyed, and a band (the whirl state) as well
    extra += fmt::format("set object 1 rect from {}, graph 0 to graph 1, graph 1 front fc rgb '#9ca3af' "
                         "fs transparent solid 0.45 noborder\n",
                         std::max(valid, t0) * axis.scale);
    // a label inside the grey part where it has room (its 16 characters take ~40 % of a graph's ~400 px), the
    // title says it in any case
    if ((t1 - valid) > 0.42 * (t1 - t0))
      extra += fmt::format("set label 1 \"outside validity\" at {}, graph 0.93 offset 0.4,0 front "
                           "tc rgb '#374151'\n",
                           std::max(valid, t0) * axis.scale);
    *title += fmt::format(" (grey: past {}, outside the model's validity)", Duration(valid));
  }
  return extra;
}

// The colour of a whirl state in the band (index as the whirl_state channel: -1 not judged).
const char* StateColour(int state) {
  switch (state) {
    case 0: return "#9ca3af";  // no contact
    case 1: return "#f59e0b";  // bouncing
    case 2: return "#16a34a";  // synchronous whirl: rolling
    case 3: return "#dc2626";  // subsynchronous whip
    case 4: return "#7c3aed";  // supersynchronous whirl
    case 5: return "#db2777";  // backward whirl
    default: return "#e5e7eb";  // not judged
  }
}

std::string StateTitle(int state) {
  if (state < 0 || state > static_cast<int>(WhirlState::kBackwardWhirl)) return "not judged";
  std::string name = WhirlStateName(static_cast<WhirlState>(state));
  std::replace(name.begin(), name.end(), '_', ' ');
  return name;
}

// The whole drop (docs/MODEL.md §14): speeds, temperatures against the lubricant's and the runaway limit, the
// radial and axial force as min-max bands with the value, the whirl state as a coloured band, and the speed-up of
// the slow states.
std::vector<std::string> WholeDropPlots(const Table& series, const Study& study, const Json& drop) {
  std::vector<std::string> svgs;
  const std::vector<double>* t = series.Column("t");
  if (!t || t->empty()) return svgs;
  const double t0 = t->front(), t1 = t->back();
  const TimeAxis axis = AxisFor(t1);
  auto line = [&](const std::string& name, double scale, double offset, const std::string& title) {
    const Binned b = BinChannel(series, name, axis.scale, scale, offset, kWholeDropBins);
    PlotSeries s;
    if (!b.t.empty()) s.columns = {b.t, b.value};
    s.title = title;
    return s;
  };
  auto limit_line = [&](double value, const std::string& title, const char* colour) {
    PlotSeries s;
    s.columns = {{t0 * axis.scale, t1 * axis.scale}, {value, value}};
    s.title = title;
    s.style = std::string("lines lw 1.5 dt 2 lc rgb '") + colour + "'";
    return s;
  };
  auto render = [&](std::string title, const std::string& y_label, std::vector<PlotSeries> curves,
                    std::string extra = "") {
    extra = WholeDropExtra(axis, t0, t1, drop, &title) + extra;
    svgs.push_back(RenderSvg({title, axis.label, y_label, std::move(curves), extra, kPlotWidthPx, kPlotHeightPx}));
  };

  render("(W1) rotor and inner-ring speed over the whole drop", "speed [r/min]",
         {line("rotor_speed", 1.0 / kRpm, 0, "rotor"), line("ring_speed", 1.0 / kRpm, 0, "inner ring")});
  if (series.Column("T_inner_ring")) {
    std::vector<PlotSeries> curves;
    for (const char* node : {"rotor", "inner_ring", "balls", "outer_ring", "housing"})
      curves.push_back(line(std::string("T_") + node, 1.0, -kZeroCelsius, node));
    const double lubricant = StudyValue(study, "thermal.lubricant_max_temperature");
    if (std::isfinite(lubricant))
      curves.push_back(limit_line(lubricant - kZeroCelsius,
                                  fmt::format("lubricant limit {:.0f} °C", lubricant - kZeroCelsius), "#d97706"));
    const double runaway = StudyValue(study, "thermal.runaway_temperature");
    if (std::isfinite(runaway))
      curves.push_back(limit_line(runaway - kZeroCelsius,
                                  fmt::format("runaway limit {:.0f} °C", runaway - kZeroCelsius), "#cc0000"));
    render("(W2) temperatures of the heat network over the whole drop", "temperature [°C]", curves);
  }
  // the forces change from one whirl period to the next: the band of each stretch and its last value
  auto envelope = [&](const std::string& name, const std::string& title, const std::string& y_label) {
    const Binned b = BinChannel(series, name, axis.scale, 1e-3, 0, kWholeDropBins);
    PlotSeries band, value;
    if (!b.t.empty()) {
      band.columns = {b.t, b.lo, b.hi};
      value.columns = {b.t, b.value};
    }
    band.using_clause = "1:2:3";
    band.style = "filledcurves fs transparent solid 0.35 noborder lc rgb '#2563eb'";
    band.title = "least to largest";
    value.style = "lines lw 1 lc rgb '#1e3a8a'";
    value.title = "value";
    render(title, y_label, {band, value});
  };
  envelope("radial_force", "(W3) radial contact force over the whole drop", "F_r [kN]");
  envelope("axial_force", "(W4) axial contact force over the whole drop", "F_a [kN]");
  if (const std::vector<double>* state = series.Column("whirl_state")) {
    // one box per run of rows in one state, one curve per state (its legend entry and colour)
    std::map<int, PlotSeries> boxes;
    std::size_t start = 0;
    for (std::size_t i = 1; i <= state->size(); ++i) {
      const auto code = [&](std::size_t k) {
        return std::isfinite((*state)[k]) ? static_cast<int>(std::lround((*state)[k])) : -1;
      };
      if (i < state->size() && code(i) == code(start)) continue;
      const int s = code(start);
      PlotSeries& box = boxes[s];
      if (box.columns.empty()) {
        box.columns.resize(6);
        box.using_clause = "1:2:3:4:5:6";
        box.style = std::string("boxxyerror fs solid 0.9 noborder lc rgb '") + StateColour(s) + "'";
        box.title = StateTitle(s);
      }
      // from the time of the run's first row to that of the next run's first row (its last at the end)
      const double from = (*t)[start] * axis.scale;
      const double to = (*t)[std::min(i, state->size() - 1)] * axis.scale;
      const double values[6] = {(from + to) / 2, 0.5, from, to, 0.0, 1.0};
      for (int c = 0; c < 6; ++c) box.columns[static_cast<std::size_t>(c)].push_back(values[c]);
      start = i;
    }
    std::vector<PlotSeries> curves;
    for (auto& [s, box] : boxes) curves.push_back(std::move(box));
    render("(W5) whirl state along the drop (of each averaging window)", "whirl state", curves,
           "set yrange [0:1]\nunset ytics\n");
  }
  if (series.Column("speedup")) {
    PlotSeries speedup = line("speedup", 1.0, 0, "");
    render("(W6) speed-up of the slow states (1: every whirl period resolved)", "speed-up [-]", {speedup},
           "set logscale y\nset yrange [0.8:*]\n");
  }
  return svgs;
}

// The rows of a drop's table within [start, end] at full resolution (every row where the series is not decimated).
Table RowsWithin(const Table& series, double start, double end) {
  Table out;
  out.names = series.names;
  out.units = series.units;
  out.columns.resize(series.columns.size());
  const std::vector<double>* t = series.Column("t");
  const std::vector<double>* full = series.Column("full_resolution");
  if (!t) return out;
  for (std::size_t i = 0; i < t->size(); ++i) {
    if (!((*t)[i] >= start && (*t)[i] <= end) || (full && !((*full)[i] > 0.5))) continue;
    for (std::size_t c = 0; c < series.columns.size(); ++c) out.columns[c].push_back(series.columns[c][i]);
  }
  return out;
}

// A transition window at full resolution: the contact forces, and the speeds with the whirl speed.
std::vector<std::string> WindowPlots(const Table& window, const std::string& what) {
  std::vector<std::string> svgs;
  const std::vector<double>* t = window.Column("t");
  if (!t || t->size() < 2) return svgs;
  const std::vector<std::size_t> rows = Thin(window.rows(), 3000);
  const std::vector<double> time = Pick(*t, rows, 1.0);
  auto line = [&](const std::string& name, double scale, const std::string& title, const std::string& style) {
    PlotSeries s;
    if (const std::vector<double>* column = window.Column(name)) s.columns = {time, Pick(*column, rows, scale)};
    s.title = title;
    s.style = style;
    return s;
  };
  const std::string span = fmt::format("{:.4g} to {:.4g} s", time.front(), time.back());
  svgs.push_back(RenderSvg({fmt::format("{}: contact forces, {}", what, span), "t [s]", "force [kN]",
                            {line("radial_force", 1e-3, "radial", "lines lw 1"),
                             line("axial_force", 1e-3, "axial", "lines lw 1")},
                            "", kPlotWidthPx, kPlotHeightPx}));
  svgs.push_back(RenderSvg({fmt::format("{}: speeds, {}", what, span), "t [s]", "speed [r/min]",
                            {line("rotor_speed", 1.0 / kRpm, "rotor", "lines lw 1.5"),
                             line("ring_speed", 1.0 / kRpm, "inner ring", "lines lw 1.5"),
                             line("whirl_speed", 1.0 / kRpm, "whirl", "lines lw 0.8")},
                            "", kPlotWidthPx, kPlotHeightPx}));
  // where the heat decides (a runaway), the temperatures too
  if (what.find("runaway") != std::string::npos && window.Column("T_inner_ring")) {
    Plot temperatures{fmt::format("{}: temperatures, {}", what, span), "t [s]", "temperature [°C]", {}, "",
                      kPlotWidthPx, kPlotHeightPx};
    for (const char* node : {"rotor", "inner_ring", "balls", "outer_ring", "housing"}) {
      PlotSeries s = line(std::string("T_") + node, 1.0, node, "lines lw 1.5");
      if (!s.columns.empty())
        for (double& v : s.columns[1]) v -= kZeroCelsius;
      temperatures.series.push_back(s);
    }
    svgs.push_back(RenderSvg(temperatures));
  }
  return svgs;
}

// "How the drop ended": the end state, when and at what speed, the time to standstill, the peak of each
// temperature and when, the whip-to-synchronous transition, and how long the model held.
std::string EndHtml(const Json& drop, const Json& metrics) {
  struct Row {
    std::string what, value;
  };
  std::vector<Row> rows;
  const Json end = drop.value("end", Json());
  const std::string description = drop.value("end_description", std::string());
  std::string state = end.is_string() ? end.get<std::string>() : std::string("not known (the run failed)");
  std::replace(state.begin(), state.end(), '_', ' ');
  // the description where it says more than the state's name ("standstill at 2712 s")
  const bool says_state = description.rfind(state, 0) == 0 || description.rfind(end.is_string() ? end.get<std::string>() : state, 0) == 0;
  rows.push_back({"end state", description.empty() ? state : says_state ? description : state + ": " + description});
  rows.push_back({"ended at", Duration(NumberOr(drop, "end_time_s"))});
  rows.push_back({"rotor speed at the end", Rpm(NumberOr(drop, "end_rotor_speed_rad_s"))});
  const double standstill = NumberOr(drop, "time_to_standstill_s");
  rows.push_back({"time to standstill", std::isfinite(standstill) ? Duration(standstill) : "not reached"});
  const Json peak = drop.value("max_temperature_K", metrics.value("max_temperature_K", Json::object()));
  const Json when = drop.value("max_temperature_time_s", Json::object());
  for (const char* node : {"rotor", "inner_ring", "balls", "outer_ring", "housing"}) {
    const double kelvin = NumberOr(peak, node);
    if (!std::isfinite(kelvin)) continue;
    std::string name = node;
    std::replace(name.begin(), name.end(), '_', ' ');
    const double at = NumberOr(when, node);
    rows.push_back({"peak temperature, " + name, fmt::format("{:.1f} °C{}", kelvin - kZeroCelsius,
                                                             std::isfinite(at) ? " at " + Duration(at) : "")});
  }
  const double whip = NumberOr(drop, "whip_to_synchronous_time_s");
  rows.push_back({"whip to synchronous whirl",
                  std::isfinite(whip) ? fmt::format("at {}, rotor at {}", Duration(whip),
                                                    Rpm(NumberOr(drop, "whip_to_synchronous_speed_rad_s")))
                                      : "none"});
  const double valid = NumberOr(drop, "valid_until_s");
  const std::string limit = drop.value("validity_limit", std::string());
  rows.push_back({"model valid", std::isfinite(valid) ? fmt::format("until {}{}: every value past it is outside the "
                                                                    "model's validity",
                                                                    Duration(valid), limit.empty() ? "" : " (" + limit + ")")
                                                      : "throughout"});
  const double speedup = NumberOr(drop, "max_speedup");
  if (std::isfinite(speedup) && speedup > 1) rows.push_back({"largest speed-up of the slow states", fmt::format("{:.4g}", speedup)});
  std::string html = "<table><tr><th>quantity</th><th>value</th></tr>\n";
  for (const Row& r : rows)
    html += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", Escape(r.what), Escape(r.value));
  return html + "</table>\n";
}

}  // namespace

std::vector<std::string> DropPlots(const Table& series, const Study& study) {
  std::vector<std::string> svgs;
  const std::vector<double>* t = series.Column("t");
  if (!t || t->empty()) return svgs;
  const double radial_clearance_m = StudyValue(study, "tdb.radial_clearance");
  const std::vector<std::size_t> rows = Thin(series.rows(), 3000);
  const std::vector<double> time = Pick(*t, rows, 1.0);
  auto line = [&](const std::string& name, double scale, const std::string& title) {
    const std::vector<double>* column = series.Column(name);
    PlotSeries s;
    if (column) s.columns = {time, Pick(*column, rows, scale)};
    s.title = title;
    return s;
  };
  // a horizontal limit line across the run, dashed red
  auto limit_line = [&](double value, const std::string& title) {
    PlotSeries s;
    s.columns = {{time.front(), time.back()}, {value, value}};
    s.title = title;
    s.style = "lines lw 1.5 dt 2 lc rgb '#cc0000'";
    return s;
  };
  auto render = [&](Plot plot) { svgs.push_back(RenderSvg(plot)); };

  render({"(a) rotor axial displacement", "t [s]", "z [mm]", {line("z", 1e3, "journal z")}, "", kPlotWidthPx, kPlotHeightPx});
  render({"(b) axial contact force on the inner ring", "t [s]", "F_a [kN]", {line("axial_force", 1e-3, "axial force")}, "", kPlotWidthPx, kPlotHeightPx});
  {
    // relative to the bore: the inner ring moves with the compliant support, so the clearance circle bounds
    // the journal only in the ring's frame
    Plot orbit{"(c) orbit of the journal centre in the bore (relative to the inner ring)", "x - x_ring [mm]",
               "y - y_ring [mm]", {}, "set size ratio -1", kPlotWidthPx, kOrbitHeightPx};
    orbit.series = {OrbitInBore(series, rows, "journal centre", "lines lw 0.8"), ClearanceCircle(radial_clearance_m)};
    render(orbit);
  }
  {
    // absolute: from the housing axis, where the magnetic bearings and seals are centred
    Plot excursion{"(c') excursion of the journal centre from the housing axis", "t [s]", "excursion [mm]",
                   {line("orbit_radius", 1e3, "journal centre")}, "", kPlotWidthPx, kPlotHeightPx};
    struct Gap { const char* key; const char* name; };
    const Gap gaps[] = {{"gaps.magnetic_bearing_air_gap", "magnetic-bearing air gap"},
                        {"gaps.seal_clearance", "seal clearance"},
                        {"gaps.stator_clearance", "stator clearance"}};
    bool any = false;
    for (const Gap& gap : gaps) {
      const double value = StudyValue(study, gap.key);
      if (!std::isfinite(value)) continue;
      any = true;
      PlotSeries s = limit_line(value * 1e3, fmt::format("{} {:.3g} mm", gap.name, value * 1e3));
      if (gap.key != gaps[0].key) s.style = std::string("lines lw 1.5 dt 3 lc rgb '") +
                                            (gap.key == gaps[1].key ? "#d97706" : "#7c3aed") + "'";
      excursion.series.push_back(s);
    }
    if (!any) excursion.title += " (no gap given: gaps.magnetic_bearing_air_gap)";
    PlotSeries clearance = limit_line(radial_clearance_m * 1e3, fmt::format("radial clearance {:.3g} mm",
                                                                            radial_clearance_m * 1e3));
    clearance.style = "lines lw 1 dt 2 lc rgb '#6b7280'";
    excursion.series.push_back(clearance);
    render(excursion);
  }
  render({"(d) radial contact force on the inner ring", "t [s]", "F_r [kN]", {line("radial_force", 1e-3, "radial force")}, "", kPlotWidthPx, kPlotHeightPx});
  {
    PlotSeries whirl = line("whirl_speed", 1.0, "whirl");
    whirl.style = "lines lw 0.8";
    render({"(e) rotation speeds", "t [s]", "speed [rad/s]",
            {line("rotor_speed", 1.0, "rotor"), line("ring_speed", 1.0, "inner ring"), whirl}, "", kPlotWidthPx, kPlotHeightPx});
  }
  if (series.Column("T_inner_ring")) {
    Plot temperatures{"(f) temperatures of the heat network", "t [s]", "temperature [°C]", {}, "", kPlotWidthPx, kPlotHeightPx};
    for (const char* node : {"rotor", "inner_ring", "balls", "outer_ring", "housing"})
      temperatures.series.push_back(line(std::string("T_") + node, 1.0, node));
    for (PlotSeries& s : temperatures.series)
      for (double& v : s.columns[1]) v -= 273.15;
    const double lubricant = StudyValue(study, "thermal.lubricant_max_temperature");
    if (std::isfinite(lubricant))
      temperatures.series.push_back(limit_line(lubricant - 273.15, fmt::format("lubricant limit {:.0f} °C", lubricant - 273.15)));
    render(temperatures);
  }
  if (series.Column("raceway_pressure_max")) {
    const double allowable = StudyValue(study, "materials.allowable_raceway_pressure");
    Plot pressure{"(g) largest Hertz pressure of a ball on a raceway", "t [s]", "p_max [MPa]",
                  {line("raceway_pressure_max", 1e-6, "raceway pressure")}, "", kPlotWidthPx, kPlotHeightPx};
    if (std::isfinite(allowable))
      pressure.series.push_back(limit_line(allowable * 1e-6, fmt::format("allowable {:.0f} MPa", allowable * 1e-6)));
    render(pressure);
  }
  if (series.Column("static_load_ratio")) {
    const double min_s0 = StudyValue(study, "materials.min_static_safety");
    Plot ratio{"(h) static load of the bearing set, P0 / C0 = 1 / s0", "t [s]", "P0 / C0 [-]",
               {line("static_load_ratio", 1.0, "P0 / C0")}, "", kPlotWidthPx, kPlotHeightPx};
    if (std::isfinite(min_s0) && min_s0 > 0)
      ratio.series.push_back(limit_line(1.0 / min_s0, fmt::format("limit 1 / s0,min = {:.3g}", 1.0 / min_s0)));
    render(ratio);
  }
  return svgs;
}

PlotSeries OrbitInBore(const Table& series, const std::vector<std::size_t>& rows, const std::string& title,
                       const std::string& style) {
  PlotSeries path;
  path.title = title;
  path.style = style;
  const std::vector<double>*x = series.Column("x"), *y = series.Column("y");
  const std::vector<double>*xr = series.Column("ring_x"), *yr = series.Column("ring_y");
  if (x && y && xr && yr) {
    std::vector<double> dx = Pick(*x, rows, 1e3), dy = Pick(*y, rows, 1e3);
    const std::vector<double> rx = Pick(*xr, rows, 1e3), ry = Pick(*yr, rows, 1e3);
    for (std::size_t i = 0; i < dx.size(); ++i) dx[i] -= rx[i], dy[i] -= ry[i];
    path.columns = {dx, dy};
  }
  return path;
}

PlotSeries ClearanceCircle(double radial_clearance_m) {
  PlotSeries circle;
  const double c = radial_clearance_m * 1e3;
  std::vector<double> cx, cy;
  for (int k = 0; k <= 180; ++k) cx.push_back(c * std::cos(k * M_PI / 90)), cy.push_back(c * std::sin(k * M_PI / 90));
  circle.columns = {cx, cy};
  circle.title = fmt::format("radial clearance {:.3g} mm", c);
  circle.style = "lines lw 1.5 dt 2 lc rgb '#cc0000'";
  return circle;
}

KindReport SimulateReport(const std::filesystem::path& folder, const Study& study, const Json& summary) {
  KindReport report;
  if (summary.empty()) report.missing.push_back("summary.json (the run did not finish: no metrics, no verdicts)");
  const std::optional<std::string> series_text = ReadText(folder / "timeseries.csv");
  if (!series_text) report.missing.push_back("timeseries.csv (no plots)");
  const Json metrics = summary.value("metrics", Json::object());
  const Json drop = summary.value("drop", Json::object());
  const Table series = series_text ? ParseCsv(*series_text) : Table{};
  const bool long_drop = IsLongDrop(series, drop);

  std::string& body = report.body;
  if (long_drop && !drop.empty()) body += "<h2>How the drop ended</h2>\n" + EndHtml(drop, metrics);
  body += "<h2>Verdicts</h2>\n";
  const std::vector<Check> checks = ChecksOfVerdicts(summary.value("verdicts", Json()));
  body += checks.empty() ? std::string("<p>No verdicts: the run wrote none (it did not finish, or an earlier tdb "
                                       "wrote this folder: run it again).</p>\n")
                         : ChecksHtml(checks);
  // the rigid rotor (rotor.configuration = rigid_rotor): each bearing's headline results and the rotor's tilt; the
  // plots are the upper TDB's plane (timeseries.csv)
  const Json bearings = summary.value("bearings", Json::object());
  const Json rotor = summary.value("rotor", Json::object());
  if (bearings.is_object() && !bearings.empty()) {
    if (rotor.is_object() && !rotor.empty()) {
      const Json tilt = rotor.value("max_tilt_rad", Json());
      const Json phase = rotor.value("whirl_in_phase_index", Json());
      body += fmt::format("<h2>The rotor</h2>\n<p>A rigid rotor with tilt on two TDBs. Largest tilt of its axis: {}; "
                          "settled whirl shape: <b>{}</b> (in-phase index of the two planes' orbits {}: +1 "
                          "cylindrical, &minus;1 conical).</p>\n",
                          tilt.is_number() ? fmt::format("{:.3g} mrad", tilt.get<double>() * 1e3) : "n/a",
                          Escape(rotor.value("whirl_shape", std::string("n/a"))),
                          phase.is_number() ? fmt::format("{:.2f}", phase.get<double>()) : "n/a");
    }
    for (const char* name : {"upper", "lower"}) {
      const Json bearing = bearings.value(name, Json::object());
      const Json m = bearing.is_object() ? bearing.value("metrics", Json::object()) : Json::object();
      if (!m.empty()) body += fmt::format("<h2>Headline results: {} TDB</h2>\n", name) + HeadlineHtml(m);
    }
  } else if (!metrics.empty()) {
    body += "<h2>Headline results</h2>\n" + HeadlineHtml(metrics);
  }
  if (series_text && !long_drop) {
    const std::vector<std::string> svgs = DropPlots(series, study);
    report.plots = static_cast<int>(svgs.size());
    body += std::string("<h2>Drop history") + (bearings.empty() ? "" : " at the upper TDB's plane") +
            " (the paper's Figures 5 and 6, then excursion and bearing capacity)</h2>\n" + PlotsHtml(svgs);
  }
  if (series_text && long_drop) {
    const std::vector<std::string> whole = WholeDropPlots(series, study, drop);
    report.plots += static_cast<int>(whole.size());
    body += "<h2>The whole drop (each curve over equal stretches of time; the forces as the band from least to "
            "largest with the value; dotted: the transitions)</h2>\n" +
            PlotsHtml(whole);
    // the impact phase: the paper's panels at full resolution; then each transition window
    const std::vector<double>* t = series.Column("t");
    Json windows = drop.value("windows", Json::array());
    if (!windows.is_array() || windows.empty()) {  // a series without its windows: its first second
      const double impact = t && !t->empty() ? std::min(t->back(), t->front() + 1.0) : 0.0;
      windows = Json::array({{{"start_s", 0.0}, {"end_s", impact}, {"what", "impact phase"}}});
    }
    for (const Json& window : windows) {
      const double start = NumberOr(window, "start_s"), end = NumberOr(window, "end_s");
      const std::string what = window.value("what", std::string("window"));
      if (!(end > start)) continue;
      const Table rows = RowsWithin(series, start, end);
      if (rows.rows() < 2) continue;
      // the impact phase (the window from the release) gets every panel of a drop of fixed duration
      const bool impact = t && !t->empty() && start <= t->front() + 1e-9;
      const std::vector<std::string> svgs = impact ? DropPlots(rows, study) : WindowPlots(rows, what);
      report.plots += static_cast<int>(svgs.size());
      body += fmt::format("<h2>{} at full resolution, {:.4g} to {:.4g} s{}</h2>\n", Escape(what), start, end,
                          impact ? " (the paper's Figures 5 and 6, then excursion and bearing capacity)" : "") +
              PlotsHtml(svgs);
    }
  }
  if (!metrics.empty()) body += "<h2>Where the energy went, and the heat</h2>\n" + EnergyHtml(metrics);
  body += "<h2>Inputs</h2>\n<p>Every key of the effective study, in SI and in engineering units. Highlighted rows differ from the default.</p>\n" +
          InputsHtml(study);
  if (!metrics.empty()) body += "<h2>Solver</h2>\n" + SolverHtml(metrics);
  return report;
}

}  // namespace tdb::report

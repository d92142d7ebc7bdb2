#include "cli/calibrate_run.h"

#include <chrono>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/atomic_file.h"
#include "cli/calibrate_posterior_output.h"
#include "cli/csv.h"
#include "cli/effective_study.h"
#include "cli/json_codec.h"
#include "cli/progress_bar.h"
#include "cli/results_writer.h"
#include "study/calibrate_problem.h"
#include "study/calibration_verdicts.h"
#include "study/model_keys.h"

namespace tdb::cli {
namespace {

namespace cal = tdb::calibration;

// summary.json "calibrate"."profile": per parameter its profile points, the 95 % interval and its kind,
// identifiability with the range the data allow, and the covariance interval beside it (calibration/profile.h).
nlohmann::ordered_json ProfileJson(const cal::ProfileLikelihood& profile) {
  nlohmann::ordered_json out;
  out["computed"] = profile.computed;
  if (!profile.computed) return out;
  out["threshold_delta_chi2"] = JsonNumber(profile.threshold);
  out["variance_scale"] = JsonNumber(profile.variance_scale);
  out["scaled_by_residual_variance"] = profile.scaled_by_residual_variance;
  out["points_per_side"] = profile.points_per_side;
  out["simulations"] = profile.simulations;
  out["wall_time_s"] = JsonNumber(profile.wall_time_s);
  out["parameters"] = nlohmann::ordered_json::array();
  for (const cal::ParameterProfile& pr : profile.parameters) {
    nlohmann::ordered_json points = nlohmann::ordered_json::array();
    for (const cal::ProfilePoint& point : pr.points)
      points.push_back({{"value", JsonNumber(point.value)},
                        {"delta_chi2", JsonNumber(point.delta_chi2)},
                        {"ok", point.ok},
                        {"refinement", point.refinement}});
    const std::string verdict =
        pr.identifiable ? "identifiable" : "not identifiable from these data";
    out["parameters"].push_back({{"key", pr.name},
                                 {"unit", pr.unit},
                                 {"log_scale", pr.log_scale},
                                 {"estimate", JsonNumber(pr.estimate)},
                                 {"bounds", {JsonNumber(pr.lower_bound), JsonNumber(pr.upper_bound)}},
                                 {"interval", {JsonNumber(pr.lower), JsonNumber(pr.upper)}},
                                 {"interval_kind", cal::ProfileIntervalKindName(pr.kind)},
                                 {"lower_crossed", pr.lower_crossed},
                                 {"upper_crossed", pr.upper_crossed},
                                 {"identifiable", pr.identifiable},
                                 {"verdict", verdict},
                                 {"range_allowed", {JsonNumber(pr.lower), JsonNumber(pr.upper)}},
                                 {"covariance_interval", {JsonNumber(pr.covariance_lower), JsonNumber(pr.covariance_upper)}},
                                 {"agrees_with_covariance", pr.agrees},
                                 {"disagreement", pr.disagreement},
                                 {"lowest_delta_chi2", JsonNumber(pr.lowest_delta_chi2)},
                                 {"failed_points", pr.failed_points},
                                 {"points", points}});
  }
  return out;
}

// summary.json "calibrate"."validation": per held-out drop the sub-fit's estimates and status, per channel the
// normalized RMS, the fraction inside the band and the decision (calibration/validation.h).
nlohmann::ordered_json ValidationJson(const cal::ValidationResult& v) {
  nlohmann::ordered_json out;
  out["kind"] = cal::ValidationModeName(v.options.mode);
  out["applicable"] = v.applicable;
  out["computed"] = v.computed;
  if (!v.computed) {
    out["skipped"] = v.skipped;
    return out;
  }
  out["samples"] = v.options.samples;
  out["seed"] = v.options.seed;
  out["band_probability"] = JsonNumber(v.options.band_probability);
  out["min_fraction_inside"] = JsonNumber(v.options.min_fraction_inside);
  out["rms_tail_probability"] = JsonNumber(v.options.rms_tail_probability);
  out["max_noise_scale"] = JsonNumber(v.options.max_noise_scale);
  out["all_predicted"] = v.all_predicted();
  out["simulations"] = v.simulations;
  out["wall_time_s"] = JsonNumber(v.wall_time_s);
  out["drops"] = nlohmann::ordered_json::array();
  for (const cal::HeldOutDrop& d : v.drops) {
    nlohmann::ordered_json estimates = nlohmann::ordered_json::array(), channels = nlohmann::ordered_json::array();
    for (const cal::ParameterEstimate& e : d.estimates)
      estimates.push_back({{"key", e.name},
                           {"unit", e.unit},
                           {"value", JsonNumber(e.value)},
                           {"standard_error", JsonNumber(e.standard_error)},
                           {"log_standard_error", JsonNumber(e.log_standard_error)},
                           {"identifiable", e.identifiable}});
    for (const cal::ChannelPrediction& c : d.channels)
      channels.push_back({{"channel", c.channel},
                          {"unit", c.unit},
                          {"count", c.times.size()},
                          {"sigma", JsonNumber(c.sigma)},
                          {"noise_scale", JsonNumber(c.noise_scale)},
                          {"offset_fitted", c.offset_fitted},
                          {"offset", JsonNumber(c.offset)},
                          {"normalized_rms", JsonNumber(c.normalized_rms)},
                          {"rms_limit", JsonNumber(c.rms_limit)},
                          {"fraction_inside", JsonNumber(c.fraction_inside)},
                          {"predicted", c.predicted_ok}});
    out["drops"].push_back({{"drop", d.drop},
                            {"drop_name", d.drop_name},
                            {"status", cal::CalibrationStatusName(d.status)},
                            {"message", d.message},
                            {"estimates", estimates},
                            {"sampled_over_range", d.sampled_over_range},
                            {"samples", d.samples},
                            {"failed_samples", d.failed_samples},
                            {"channels", channels},
                            {"scored", d.scored},
                            {"predicted", d.predicted},
                            {"verdict", d.predicted ? "predicted" : d.scored ? "not predicted" : "not scored"},
                            {"reason", d.reason},
                            {"simulations", d.simulations},
                            {"wall_time_s", JsonNumber(d.wall_time_s)}});
  }
  return out;
}

std::string ValidationCsv(const cal::ValidationResult& v) {
  std::string out = "drop,drop_name,channel,unit,t [s],measured,predicted,band_low,band_high,total_sd\n";
  for (const cal::HeldOutDrop& d : v.drops)
    for (const cal::ChannelPrediction& c : d.channels)
      for (std::size_t i = 0; i < c.times.size(); ++i)
        out += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", d.drop, CsvField(d.drop_name), c.channel, c.unit,
                           FormatNumber(c.times[i]), FormatNumber(c.measured[i]), FormatNumber(c.predicted[i]),
                           FormatNumber(c.low[i]), FormatNumber(c.high[i]), FormatNumber(c.total_sd[i]));
  return out;
}

// summary.json "calibrate"."multistart": the starts (from, end point, cost, delta chi^2, distance, minimum,
// status), the distinct minima and whether the data decide between them (calibration/multistart.h).
nlohmann::ordered_json MultiStartJson(const cal::MultiStartResult& ms) {
  nlohmann::ordered_json out;
  out["computed"] = ms.computed;
  if (!ms.computed) return out;
  auto values = [](const std::vector<double>& v) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (double x : v) a.push_back(JsonNumber(x));
    return a;
  };
  out["starts"] = ms.starts;
  out["seed"] = ms.seed;
  out["fits_at_once"] = ms.fits_at_once;
  out["threads_per_fit"] = ms.threads_per_fit;
  out["keys"] = ms.names;
  out["units"] = ms.units;
  out["threshold_delta_chi2"] = JsonNumber(ms.threshold);
  out["variance_scale"] = JsonNumber(ms.variance_scale);
  out["same_minimum_standard_errors"] = JsonNumber(cal::kSameMinimum);
  out["best_start"] = ms.best_start;
  out["decided"] = ms.decided;
  out["verdict"] = ms.verdict;
  out["failed"] = ms.failed;
  out["not_converged"] = ms.not_converged;
  out["wall_time_s"] = JsonNumber(ms.wall_time_s);
  out["simulations"] = ms.simulations;
  out["end_points"] = nlohmann::ordered_json::array();
  for (const cal::StartOutcome& o : ms.outcomes)
    out["end_points"].push_back({{"start", o.index},
                                 {"status", o.status},
                                 {"message", o.message},
                                 {"initial", values(o.initial)},
                                 {"end", values(o.values)},
                                 {"cost", JsonNumber(o.cost)},
                                 {"delta_chi2", JsonNumber(o.delta_chi2)},
                                 {"distance_standard_errors", JsonNumber(o.distance)},
                                 {"cluster", o.cluster},
                                 {"iterations", o.iterations},
                                 {"simulations", o.simulations},
                                 {"wall_time_s", JsonNumber(o.wall_time_s)}});
  out["minima"] = nlohmann::ordered_json::array();
  for (const cal::DistinctMinimum& m : ms.minima)
    out["minima"].push_back({{"values", values(m.values)},
                             {"cost", JsonNumber(m.cost)},
                             {"delta_chi2", JsonNumber(m.delta_chi2)},
                             {"distance_standard_errors", JsonNumber(m.distance)},
                             {"start", m.start},
                             {"starts", m.starts},
                             {"undecided", m.undecided}});
  return out;
}

std::string SummaryJson(const Study& study, const cal::CalibrationResult& result,
                        const std::vector<study::Verdict>& verdicts, const cal::ValidationResult& validation) {
  nlohmann::ordered_json summary;
  AddSummaryHeader(summary, study, result.ok(), result.message);
  summary["verdict"] = study::VerdictStateName(study::WorstState(verdicts));
  summary["verdicts"] = VerdictsJson(verdicts);
  nlohmann::ordered_json c;
  c["status"] = cal::CalibrationStatusName(result.status);
  c["ceres_termination"] = result.ceres_termination;
  c["ceres_message"] = result.ceres_message;
  c["estimates"] = nlohmann::ordered_json::array();
  for (const cal::ParameterEstimate& e : result.estimates)
    c["estimates"].push_back({{"key", e.name},
                              {"unit", e.unit},
                              {"initial", JsonNumber(e.initial)},
                              {"value", JsonNumber(e.value)},
                              {"standard_error", JsonNumber(e.standard_error)},
                              {"relative_standard_error", JsonNumber(e.relative_standard_error)},
                              {"log_scale", e.log_scale},
                              {"log_standard_error", JsonNumber(e.log_standard_error)},
                              {"identifiable", e.identifiable},
                              {"at_bound", e.at_bound}});
  c["offsets"] = nlohmann::ordered_json::array();
  for (const cal::OffsetEstimate& o : result.offsets)
    c["offsets"].push_back({{"drop", o.drop},
                            {"channel", o.channel},
                            {"unit", o.unit},
                            {"value", JsonNumber(o.value)},
                            {"standard_error", JsonNumber(o.standard_error)}});
  c["gains"] = nlohmann::ordered_json::array();
  for (const cal::GainEstimate& g : result.gains)
    c["gains"].push_back(
        {{"channel", g.channel}, {"value", JsonNumber(g.value)}, {"standard_error", JsonNumber(g.standard_error)}});
  c["time_offsets"] = nlohmann::ordered_json::array();
  for (const cal::TimeOffsetEstimate& t : result.time_offsets)
    c["time_offsets"].push_back({{"drop", t.drop},
                                 {"drop_name", t.drop_name},
                                 {"unit", "s"},
                                 {"value", JsonNumber(t.value)},
                                 {"standard_error", JsonNumber(t.standard_error)},
                                 {"bound", JsonNumber(t.bound)},
                                 {"at_bound", t.at_bound}});
  nlohmann::ordered_json matrix = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < result.correlation.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index j = 0; j < result.correlation.cols(); ++j) row.push_back(JsonNumber(result.correlation(i, j)));
    matrix.push_back(row);
  }
  c["correlation"] = {{"labels", result.correlation_labels}, {"matrix", matrix}};
  c["identifiable"] = result.identifiable;
  c["warnings"] = result.warnings;
  c["notes"] = result.notes;
  c["residual_rms"] = nlohmann::ordered_json::array();
  for (const cal::ResidualSummary& r : result.residuals)
    c["residual_rms"].push_back({{"drop", r.drop},
                                 {"drop_name", r.drop_name},
                                 {"name", r.name},
                                 {"feature", r.feature},
                                 {"unit", r.unit},
                                 {"count", r.count},
                                 {"initial_rms", JsonNumber(r.initial_rms)},
                                 {"rms", JsonNumber(r.rms)},
                                 {"normalized_rms", JsonNumber(r.normalized_rms)}});
  c["features"] = nlohmann::ordered_json::array();
  for (const cal::FeatureComparison& f : result.features) {
    nlohmann::ordered_json measured = nlohmann::ordered_json::array(), initial = measured, simulated = measured;
    for (double v : f.measured) measured.push_back(JsonNumber(v));
    for (double v : f.initial_simulated) initial.push_back(JsonNumber(v));
    for (double v : f.simulated) simulated.push_back(JsonNumber(v));
    c["features"].push_back({{"drop", f.drop},
                             {"drop_name", f.drop_name},
                             {"kind", cal::FeatureKindName(f.kind)},
                             {"unit", f.unit},
                             {"measured", measured},
                             {"initial_simulated", initial},
                             {"simulated", simulated}});
  }
  c["cost"] = {{"initial", JsonNumber(result.initial_cost)}, {"final", JsonNumber(result.final_cost)}};
  c["residual_count"] = result.residual_count;
  c["fitted_count"] = result.fitted_count;
  c["residual_variance"] = JsonNumber(result.residual_variance);
  c["history"] = nlohmann::ordered_json::array();
  for (const cal::IterationRecord& h : result.history)
    c["history"].push_back({{"iteration", h.iteration},
                            {"cost", JsonNumber(h.cost)},
                            {"gradient_max_norm", JsonNumber(h.gradient_max_norm)},
                            {"step_norm", JsonNumber(h.step_norm)},
                            {"trust_region_radius", JsonNumber(h.trust_region_radius)},
                            {"step_successful", h.step_successful},
                            {"wall_time_s", JsonNumber(h.wall_time_s)},
                            {"simulations", h.simulations}});
  c["profile"] = ProfileJson(result.profile);
  c["posterior"] = PosteriorJson(result.posterior);
  c["validation"] = ValidationJson(validation);
  c["multistart"] = MultiStartJson(result.multistart);
  c["simulations"] = result.simulations;
  c["failed_simulations"] = result.failed_simulations;
  c["last_failure"] = result.last_failure;
  c["wall_time_s"] = result.wall_time_s;
  summary["calibrate"] = c;
  return summary.dump(2) + "\n";
}

// "tdb: start 2 (of 4) converged  cost 458.7  6 iterations  9.1 s": as each start's fit ends
std::string StartLine(const cal::StartOutcome& o) {
  return o.ok() ? fmt::format("tdb: start {} (of {}) {}  cost {:.7g}  {} iterations  {:.1f} s\n", o.index, o.starts,
                              o.status, o.cost, o.iterations, o.wall_time_s)
                : fmt::format("tdb: start {} (of {}) {}: {}\n", o.index, o.starts, o.status, o.message);
}

std::string TracesCsv(const cal::CalibrationResult& result) {
  std::string out = "drop,drop_name,channel,unit,t [s],measured,simulated_initial,simulated_fitted\n";
  for (const cal::Trace& trace : result.traces)
    for (std::size_t i = 0; i < trace.times.size(); ++i)
      out += fmt::format("{},{},{},{},{},{},{},{}\n", trace.drop, CsvField(trace.drop_name), trace.channel, trace.unit,
                         FormatNumber(trace.times[i]), FormatNumber(trace.measured[i]),
                         FormatNumber(trace.initial_simulated[i]), FormatNumber(trace.simulated[i]));
  return out;
}

// The leave-one-drop-out validation of the fit, a console line per held-out drop as it finishes.
cal::ValidationResult RunValidation(const Study& study, const cal::CalibrationProblem& problem,
                                    const cal::CalibrationOptions& options, const cal::CalibrationResult& result,
                                    const ConsoleLine& say) {
  cal::ValidationOptions validation = study.calibrate->validation;
  const bool runs = validation.mode != cal::ValidationMode::kNone && problem.drops.size() >= 2 && result.ok();
  if (say && runs)
    say(fmt::format("tdb: leave-one-drop-out validation: re-fitting to {} of the {} drops, {} samples each...\n",
                    problem.drops.size() - 1, problem.drops.size(), validation.samples));
  if (say)
    validation.on_drop = [&say](const cal::HeldOutDrop& d) {
      say(fmt::format("tdb: held out drop {}{}: {} ({:.3g} s)\n", d.drop, d.drop_name.empty() ? "" : " '" + d.drop_name + "'",
                      d.predicted ? "predicted within its band" : d.scored ? "NOT predicted within its band" : "not scored",
                      d.wall_time_s));
    };
  cal::CalibrationOptions quiet = options;
  quiet.on_iteration = nullptr;
  return cal::LeaveOneDropOut(problem, quiet, result, validation);
}

}  // namespace

CalibrateRun RunCalibrate(const Study& study, const std::filesystem::path& folder, const ConsoleLine& say) {
  const cal::CalibrationProblem problem = BuildCalibrationProblem(*study.calibrate, study.parameters);
  // the console: a line per iteration at most once a second (a fit of 20-30 s is otherwise silent)
  cal::CalibrationOptions options = study.calibrate->options;
  CalibrationProgress progress;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  if (say)
    options.on_iteration = [&](const cal::IterationRecord& r) {
      const std::string line =
          progress.Add({r.iteration, r.cost, r.step_norm, r.step_successful, r.simulations}, elapsed());
      if (!line.empty()) say(line);
    };
  // the posterior's steps: a line at most once a second (hundreds of steps take minutes)
  double last_posterior_line = -1;
  if (say)
    options.posterior.on_step = [&](int done, int steps, double acceptance) {
      const double now = elapsed();
      if (now - last_posterior_line < 1.0 && done < steps) return;
      last_posterior_line = now;
      say(fmt::format("tdb: posterior step {}/{}  {:.3g} s  acceptance {:.2f}", done, steps, now, acceptance));
    };
  if (say && options.starts > 1) options.on_start = [&](const cal::StartOutcome& o) { say(StartLine(o)); };
  CalibrateRun run{cal::Calibrate(problem, options), {}, {}};
  if (say)
    if (const std::string line = progress.Finish(elapsed()); !line.empty()) say(line);
  const cal::CalibrationResult& result = run.result;
  run.validation = RunValidation(study, problem, options, result, say);
  run.verdicts = study::JudgeCalibration(problem, result);
  if (const auto verdict = study::ValidationVerdict(run.validation)) run.verdicts.push_back(*verdict);
  WriteFileAtomically(folder / "summary.json", SummaryJson(study, result, run.verdicts, run.validation));
  WriteFileAtomically(folder / "traces.csv", TracesCsv(result));
  if (const std::string draws = PosteriorCsv(result.posterior); !draws.empty())
    WriteFileAtomically(folder / "posterior.csv", draws);
  if (run.validation.computed) WriteFileAtomically(folder / "validation.csv", ValidationCsv(run.validation));
  if (result.ok()) {
    Study calibrated;
    calibrated.name = study.name + "_calibrated";
    calibrated.kind = StudyKind::kSimulate;
    std::string fitted;
    for (const cal::ParameterEstimate& e : result.estimates)
      fitted += (fitted.empty() ? "" : ", ") + e.name + " = " + FormatNumber(e.value) + " " + e.unit;
    calibrated.description = "calibrated by study '" + study.name + "': " + fitted;
    calibrated.parameters.model = result.fitted_model;
    calibrated.parameters.options = study.parameters.options;
    WriteFileAtomically(folder / "calibrated.yaml", EffectiveStudyYaml(calibrated));
  }
  return run;
}

}  // namespace tdb::cli

// `tdb bench --jacobian`: how exact the sensitivity Jacobian of a calibration is, and the fit's wall time by
// each Jacobian method in one call (issue 17 item 3).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <iostream>

#include <fmt/format.h>

#include "calibration/calibration.h"
#include "calibration/jacobian_check.h"
#include "cli/bench.h"
#include "cli/input_error.h"
#include "cli/version.h"
#include "study/calibrate_problem.h"

namespace tdb::cli {
namespace {

namespace cal = tdb::calibration;

constexpr const char* kDefaultCalibrationStudy = "studies/paper_calibration.yaml";

double Median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::string Percent(double relative) {
  return std::isfinite(relative) ? fmt::format("{:>11.2e}", relative) : fmt::format("{:>11}", "-");
}

std::string AgreementTable(const Study& study, const cal::CalibrationProblem& problem,
                           const cal::JacobianAgreement& a) {
  std::string out = fmt::format("Jacobian at the initial values (");
  for (std::size_t j = 0; j < problem.parameters.size(); ++j)
    out += fmt::format("{}{} = {:.4g} {}", j ? ", " : "", problem.parameters[j].name, a.at[j], problem.parameters[j].unit);
  out += fmt::format("),\n{} drops ({} differentiated by the sensitivities, the others by differences), {} residual "
                     "rows, relative tolerance {:g}\n",
                     problem.drops.size(), a.drops_by_sensitivities, a.rows, a.relative_tolerance);
  out += "each figure: |column - sensitivities' column| / |sensitivities' column|\n";
  out += fmt::format("{:<34}", "");
  for (double h : a.steps) out += fmt::format("{:>11}", fmt::format("CD {:g}", h));
  for (std::size_t k = 0; k + 1 < a.steps.size(); ++k) out += fmt::format("{:>11}", fmt::format("R({:g})", a.steps[k + 1]));
  out += fmt::format("{:>11}{:>11}{:>11}{:>11}\n", "R2", "R2 spread", "S rtol/10", "agreement");
  for (const cal::JacobianColumnAgreement& c : a.columns) {
    out += fmt::format("{:<34}", c.parameter);
    for (double e : c.differences) out += Percent(e);
    for (double e : c.extrapolated) out += Percent(e);
    out += Percent(c.twice_extrapolated) + Percent(c.reference_spread) + Percent(c.tighter_tolerance);
    // proven to the best reference, but never finer than the reference's own spread
    out += Percent(std::max(c.Best(), std::isfinite(c.reference_spread) ? c.reference_spread : 0.0)) + "\n";
  }
  out += fmt::format("CD h: central differences at step h; R(h): Richardson (h^2) from the steps before h and h; R2: "
                     "Richardson (h^2, h^4) from the three finest; R2 spread: |R2 - R(finest)|; S rtol/10: the "
                     "sensitivities at a 10x tighter tolerance\n");
  out += "by residual term: |R - S| / |S| over its rows, R the column's best reference (its share of |S|; the "
         "measured time of the largest difference)\n";
  for (const cal::JacobianColumnAgreement& c : a.columns) {
    out += fmt::format("  {}:\n", c.parameter);
    for (const cal::JacobianColumnAgreement::Term& term : c.by_term)
      out += fmt::format("    {:<40}{:>11.2e}  ({:.0f} %; t = {:.2f} ms)\n", term.name, term.error, 100 * term.share,
                         term.worst_time * 1e3);
  }
  std::vector<double> differences = a.differences_time_s;
  out += fmt::format("Jacobian wall time: sensitivities {:.3g} s, central differences {:.3g} s (median over the "
                     "steps), ratio {:.2f}\n",
                     a.sensitivities_time_s, Median(differences), a.sensitivities_time_s / Median(differences));
  (void)study;
  return out;
}

struct FitRun {
  double wall_time_s = 0;
  long simulations = 0;
  std::size_t iterations = 0;
  double cost = 0;
  std::string status;
  std::vector<double> estimates;
  std::vector<double> standard_errors;
};

std::string FitTable(const cal::CalibrationProblem& problem, const std::map<cal::JacobianMethod, std::vector<FitRun>>& runs,
                     double tolerance, int threads) {
  std::string out = fmt::format("\nthe fit by each calibrate.jacobian (single start; no profiles, posterior or validation; "
                                "relative tolerance {:g}, {} threads), {} run(s) each, alternating:\n",
                                tolerance, threads, runs.begin()->second.size());
  out += fmt::format("{:<28}{:>12}{:>9}{:>12}{:>11}{:>14}  {}\n", "method", "wall [s]", "ratio", "iterations",
                     "drops", "final cost", "status");
  const double reference = [&] {
    std::vector<double> t;
    for (const FitRun& r : runs.at(cal::JacobianMethod::kCentralDifferences)) t.push_back(r.wall_time_s);
    return Median(t);
  }();
  for (const auto& [method, list] : runs) {
    std::vector<double> t;
    for (const FitRun& r : list) t.push_back(r.wall_time_s);
    const FitRun& last = list.back();
    out += fmt::format("{:<28}{:>12.3g}{:>9.2f}{:>12}{:>11}{:>14.6g}  {}\n", cal::JacobianMethodName(method), Median(t),
                       Median(t) / reference, last.iterations, last.simulations, last.cost, last.status);
  }
  out += "estimates (+- standard error):\n";
  for (const auto& [method, list] : runs) {
    out += fmt::format("  {:<26}", cal::JacobianMethodName(method));
    for (std::size_t j = 0; j < problem.parameters.size() && j < list.back().estimates.size(); ++j)
      out += fmt::format("  {} = {:.5g} +- {:.2g}", problem.parameters[j].name, list.back().estimates[j],
                         list.back().standard_errors[j]);
    out += "\n";
  }
  return out;
}

}  // namespace

Study JacobianBenchStudy(const std::string& path) {
  const std::string file = path.empty() ? kDefaultCalibrationStudy : path;
  if (path.empty() && !std::filesystem::exists(file))
    throw InputError(fmt::format("--jacobian: {} is not in the working folder; give a calibrate study with "
                                 "--study FILE",
                                 file));
  Study study = LoadStudyFile(file);
  if (study.kind != StudyKind::kCalibrate)
    throw InputError(fmt::format("{}: study.kind: --jacobian measures a calibrate study's Jacobian, and this one is "
                                 "of kind '{}'",
                                 file, StudyKindName(study.kind)));
  return study;
}

std::string JacobianBench(const Study& study, const JacobianBenchSettings& settings) {
  const cal::CalibrationProblem problem = study::BuildCalibrationProblem(*study.calibrate, study.parameters);
  cal::CalibrationOptions options = study.calibrate->options;
  options.threads = settings.threads;
  options.starts = 1;
  options.profile_points = 0;
  options.posterior.steps = 0;
  options.on_iteration = nullptr;
  options.on_start = nullptr;

  std::string out = fmt::format("tdb bench --jacobian: {} ({})\n", study.name, VersionLine());
  cal::CalibrationOptions check = options;
  check.relative_tolerance = settings.tolerance;
  try {
    out += AgreementTable(study, problem, cal::CompareSensitivityJacobian(problem, check, settings.steps, [](const std::string& what, double seconds) {
      std::cerr << fmt::format("tdb bench --jacobian: {} in {:.3g} s\n", what, seconds);
    }));
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("--jacobian: {}", e.what()));
  }
  if (!settings.fits) return out;

  std::map<cal::JacobianMethod, std::vector<FitRun>> runs;
  const cal::JacobianMethod methods[] = {cal::JacobianMethod::kCentralDifferences,
                                         cal::JacobianMethod::kSensitivitiesAtEstimate,
                                         cal::JacobianMethod::kSensitivities};
  for (int i = 0; i < settings.repeat; ++i)
    for (cal::JacobianMethod method : methods) {
      cal::CalibrationOptions fit = options;
      fit.jacobian = method;
      const cal::CalibrationResult result = cal::Calibrate(problem, fit);
      FitRun run{result.wall_time_s, result.simulations, result.history.empty() ? 0 : result.history.size() - 1,
                 result.final_cost, cal::CalibrationStatusName(result.status), {}, {}};
      for (const cal::ParameterEstimate& e : result.estimates) {
        run.estimates.push_back(e.value);
        run.standard_errors.push_back(e.standard_error);
      }
      runs[method].push_back(std::move(run));
    }
  out += FitTable(problem, runs, options.relative_tolerance, settings.threads);
  return out;
}

}  // namespace tdb::cli

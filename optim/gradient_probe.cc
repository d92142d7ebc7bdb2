#include "optim/gradient_probe.h"

#include <chrono>
#include <cmath>

#include "core/parallel_for.h"
#include "core/simulation.h"

namespace tdb::optim {

std::vector<std::string> GradientProbeMetrics() {
  return {"ks_radial_force_N", "ks_axial_force_N", "temperature_rise_K.inner_ring", "peak_radial_force_N"};
}

std::vector<double> UnclampedSi(const std::vector<DesignVariable>& variables, const std::vector<double>& scaled) {
  std::vector<double> si(variables.size());
  for (std::size_t j = 0; j < variables.size(); ++j) {
    const DesignVariable& v = variables[j];
    si[j] = v.scaling == Scaling::kLog
                ? std::pow(10.0, std::log10(v.lower) + scaled[j] * (std::log10(v.upper) - std::log10(v.lower)))
                : v.lower + scaled[j] * (v.upper - v.lower);
  }
  return si;
}

namespace {

// the probe's metrics of one drop (NaN when it failed)
std::vector<double> ProbeMetricsOf(const SimulationResult& result) {
  const MetricValues values = DesignMetrics(result.metrics);
  std::vector<double> out;
  for (const std::string& name : GradientProbeMetrics())
    out.push_back(result.ok() ? FindMetric(values, name).value_or(kNaN) : kNaN);
  return out;
}

}  // namespace

CentralDifferenceStudy MeasureCentralDifferences(const DesignProblem& problem, const std::vector<double>& x,
                                                 const std::vector<double>& steps, int threads) {
  const auto start = std::chrono::steady_clock::now();
  CentralDifferenceStudy study;
  study.x = x;
  const std::size_t scenarios = problem.scenarios.size(), n = problem.variables.size();
  // the drops: per scenario the centre, then per variable and step the pair x + h e_j, x - h e_j
  struct Drop {
    std::size_t scenario;
    std::vector<double> x;
    std::vector<double> metrics;
    double wall_time_s = 0;
  };
  std::vector<Drop> drops;
  for (std::size_t s = 0; s < scenarios; ++s) {
    drops.push_back({s, x, {}});
    for (std::size_t j = 0; j < n; ++j)
      for (double h : steps)
        for (double sign : {1.0, -1.0}) {
          std::vector<double> point = x;
          point[j] += sign * h;
          drops.push_back({s, point, {}});
        }
  }
  ParallelFor(drops.size(), threads, [&](std::size_t k) {
    Drop& drop = drops[k];
    const SimulationResult result =
        Simulate(problem.ModelAt(UnclampedSi(problem.variables, drop.x), static_cast<int>(drop.scenario)),
                 problem.simulation);
    drop.metrics = ProbeMetricsOf(result);
    drop.wall_time_s = result.metrics.solver.wall_time_s;
  });
  std::size_t k = 0;
  for (std::size_t s = 0; s < scenarios; ++s) {
    const Drop& center = drops[k++];
    study.center.push_back(center.metrics);
    study.center_wall_time_s.push_back(center.wall_time_s);
    for (std::size_t j = 0; j < n; ++j)
      for (double h : steps) {
        const Drop& plus = drops[k++];
        const Drop& minus = drops[k++];
        CentralDifference row;
        row.scenario = s, row.variable = j, row.step = h;
        row.plus = plus.metrics, row.minus = minus.metrics;
        for (std::size_t m = 0; m < plus.metrics.size(); ++m)
          row.derivative.push_back((plus.metrics[m] - minus.metrics[m]) / (2 * h));
        study.rows.push_back(std::move(row));
      }
  }
  study.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return study;
}

std::vector<SensitivityGradient> MeasureSensitivityGradients(const DesignProblem& problem, const std::vector<double>& x,
                                                             const SensitivityProbeOptions& probe,
                                                             double parameter_step) {
  std::vector<SensitivityGradient> out;
  for (std::size_t s = 0; s < problem.scenarios.size(); ++s) {
    const int scenario = static_cast<int>(s);
    std::vector<ParameterPerturbation> parameters;
    for (std::size_t j = 0; j < problem.variables.size(); ++j) {
      ParameterPerturbation p;
      p.name = problem.variables[j].name + " (scaled)";
      std::vector<double> plus = x, minus = x;
      plus[j] += parameter_step;
      minus[j] -= parameter_step;
      p.plus = problem.ModelAt(UnclampedSi(problem.variables, plus), scenario);
      p.minus = problem.ModelAt(UnclampedSi(problem.variables, minus), scenario);
      p.step = parameter_step;
      parameters.push_back(std::move(p));
    }
    SensitivityGradient gradient;
    gradient.scenario = s;
    const ModelParameters model = problem.ModelAt(UnclampedSi(problem.variables, x), scenario);
    const SolverStatistics drop = Simulate(model, problem.simulation).metrics.solver;
    gradient.drop_wall_time_s = drop.wall_time_s;
    gradient.drop_steps = drop.steps;
    gradient.drop_rhs_evaluations = drop.rhs_evaluations;
    gradient.sensitivities = SimulateSensitivities(model, parameters, problem.simulation, probe);
    out.push_back(std::move(gradient));
  }
  return out;
}

}  // namespace tdb::optim

// Robust design: uncertain model parameters (a uniform range or a normal spread, optionally truncated), a fixed
// seeded sample set of them (Latin hypercube or Sobol'), and the expansion of a design problem's scenarios into
// scenario x sample cases whose objective and constraints are taken over the samples (worst case, mean or a
// quantile; DesignProblem::samples, optim/design_problem.h).
//
// The sample set is drawn once, before the optimization, from the seed alone: every design is judged on the same
// samples, so the objective stays a deterministic function of the design (the evaluation cache and the replay of
// evaluations.csv work as for a nominal problem), and the same seed gives the same samples on every platform (the
// generator, the permutations and the inverse CDF are ours, not the standard library's distributions, whose
// output the C++ standard leaves to the implementation).
//
//   DesignProblem nominal = ...;                      // scenarios, variables, objective, constraints
//   Uncertainty u;  u.parameters = {{"contact.friction", set_friction, Distribution::kUniform, 0.1, 0.3}};
//   u.samples = 6;  u.sampling = Sampling::kLatinHypercube;  u.seed = 1;
//   DesignProblem robust = RobustProblem(nominal, u);  // S x (1 + 6) scenarios
//   DesignResult result = OptimizeDesign(robust, options);  // also the nominal optimum, for the comparison
//
// Pure: no files, no printing.
#ifndef TDB_OPTIM_UNCERTAINTY_H_
#define TDB_OPTIM_UNCERTAINTY_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "optim/design_problem.h"

namespace tdb::optim {

// ---- the parameters

enum class Distribution {
  kUniform,  // uniform between lower and upper
  kNormal,   // normal (mean, std_dev), truncated to [lower, upper] (either may be infinite)
};
const char* DistributionName(Distribution distribution);  // "uniform", "normal"

struct UncertainParameter {
  std::string name;  // the dotted model key, e.g. "contact.friction"
  std::function<void(ModelParameters&, double)> set;  // writes the value [SI] into the model
  Distribution distribution = Distribution::kUniform;
  double lower = -std::numeric_limits<double>::infinity();  // [SI] uniform: finite; normal: truncation
  double upper = std::numeric_limits<double>::infinity();   // [SI] uniform: finite, > lower
  double mean = 0;     // [SI] normal only
  double std_dev = 0;  // [SI] normal only, > 0

  // The value whose cumulative probability is u in (0, 1): the inverse CDF (of the truncated normal: the
  // normal's inverse CDF at Phi(a) + u (Phi(b) - Phi(a)), a and b the standardized bounds).
  double ValueAt(double u) const;
};

// Phi^-1(p) for p in (0, 1): Acklam's rational approximation (relative error 1.15e-9) refined by one Halley step
// on erfc, which brings it to about machine precision; -inf/+inf at 0/1.
double StandardNormalQuantile(double p);
double StandardNormalCdf(double x);  // Phi(x) = erfc(-x / sqrt 2) / 2

// ---- the sample designs, in the unit cube

enum class Sampling {
  // Latin hypercube (McKay, Beckman and Conover, Technometrics 21, 1979): the unit interval of every dimension cut
  // into N equal strata, one sample in each, at a uniform position inside it; the strata of the dimensions paired
  // by independent random permutations (Fisher-Yates).
  kLatinHypercube,
  // Sobol' sequence (Bratley and Fox, ACM TOMS 14, 1988; direction numbers of Joe and Kuo, SIAM J. Sci. Comput.
  // 30, 2008, "new-joe-kuo-6.21201") with a random digital shift per dimension (XOR of a seeded 32-bit integer,
  // which keeps the (t, m, s)-net property): points 0..N-1, each in the centre of its finest 2^-32 cell. With N a
  // power of two, every one-dimensional projection has one point in each interval [i/N, (i+1)/N).
  kSobol,
};
const char* SamplingName(Sampling sampling);  // "lhs", "sobol"
std::optional<Sampling> SamplingFromName(const std::string& name);
inline constexpr std::size_t kSobolMaxDimension = 10;  // the direction numbers tabulated here

// `count` points in (0, 1)^dimension, [point][dimension]; the same for the same arguments. Sobol': dimension
// <= kSobolMaxDimension (more throws std::invalid_argument).
std::vector<std::vector<double>> LatinHypercube(std::size_t count, std::size_t dimension, std::uint64_t seed);
std::vector<std::vector<double>> SobolPoints(std::size_t count, std::size_t dimension, std::uint64_t seed);
std::vector<std::vector<double>> UnitSamples(Sampling sampling, std::size_t count, std::size_t dimension,
                                             std::uint64_t seed);

// ---- the uncertainty of a study

struct Uncertainty {
  std::vector<UncertainParameter> parameters;  // >= 1
  Sampling sampling = Sampling::kLatinHypercube;
  std::size_t samples = 6;  // >= 1
  std::uint64_t seed = 1;
  SampleStatistic objective;    // of the objective over the samples
  SampleStatistic constraints;  // of every constraint over the samples
};

// The sample set in SI, [sample][parameter]: UnitSamples mapped through each parameter's ValueAt.
std::vector<std::vector<double>> SampleValues(const Uncertainty& uncertainty);

// The first problem with the uncertainty, located by a key below "uncertain." ("parameters[0].upper", ...).
std::optional<ParameterProblem> FindProblem(const Uncertainty& uncertainty);

// The robust problem of `nominal`: its S scenarios first, unchanged (the nominal cases: what the study's model
// says, kept for the report and the drops' verdicts; not in the objective), then scenario s at sample k as
// scenario S + s K + k, named SampleCaseName (the sampled values applied after the design and the scenario).
// `nominal` must have no samples itself; `uncertainty` must be valid (FindProblem).
DesignProblem RobustProblem(const DesignProblem& nominal, const Uncertainty& uncertainty);
// The problem without the uncertainty: the first S scenarios, no samples (a nominal problem is returned as it is).
DesignProblem NominalProblem(const DesignProblem& problem);
// "drop_3000rpm@s3" for sample index 2 (samples count from 1 in names)
std::string SampleCaseName(const std::string& scenario, std::size_t sample);

// ---- what a design does over the samples

// One metric of one scenario over the sample set: its nominal value and its spread.
struct MetricSpread {
  std::string scenario;
  double nominal = kNaN;  // [metric's unit] the nominal case
  double min = kNaN, median = kNaN, max = kNaN;
  double quantile = kNaN;       // at the problem's quantile level (SampleLayout::Level)
  std::vector<double> samples;  // per sample, in sample order (NaN where missing)
};
// Per scenario of a robust problem, `metric` over its samples in `outcomes` (a DesignPoint's scenarios, in the
// problem's order); the quantile at level `q`. Empty for a nominal problem.
std::vector<MetricSpread> SpreadOverSamples(const DesignProblem& problem, const std::vector<ScenarioOutcome>& outcomes,
                                            const std::string& metric, double q);

// The objective J_k of each sample k (the nominal problem's objective over the scenarios at sample k, with the
// robust problem's references): what the objective's statistic is taken over. NaN where a metric is missing.
std::vector<double> SampleObjectives(const DesignProblem& problem, const std::vector<double>& references,
                                     const std::vector<ScenarioOutcome>& outcomes);

}  // namespace tdb::optim

#endif  // TDB_OPTIM_UNCERTAINTY_H_

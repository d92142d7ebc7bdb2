#include "optim/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace tdb::optim {
namespace {

std::string Number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014; the seeding generator of xoshiro): a 64-bit state stepped by
// the golden-ratio increment and mixed; every seed, 0 included, gives a full-period stream. Ours rather than
// std::mt19937 with a std:: distribution, whose outputs the standard leaves to the library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // uniform in (0, 1): the top 53 bits, centred in their cell (never 0 or 1)
  double Open01() { return (static_cast<double>(Next() >> 11) + 0.5) * 0x1.0p-53; }
  // uniform integer in [0, n), n > 0, without modulo bias (rejection of the incomplete last block)
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t r;
    do r = Next();
    while (r >= limit);
    return r % n;
  }

 private:
  std::uint64_t state_;
};

// Joe and Kuo's new-joe-kuo-6.21201, dimensions 2..10: degree s of the primitive polynomial, its coefficients a
// (the inner bits), and the initial direction numbers m_1..m_s. Dimension 1 is van der Corput (every m_k = 1).
struct SobolDirection {
  unsigned s;
  unsigned a;
  unsigned m[5];
};
constexpr SobolDirection kJoeKuo[kSobolMaxDimension - 1] = {
    {1, 0, {1}},          {2, 1, {1, 3}},          {3, 1, {1, 3, 1}},          {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}}, {4, 4, {1, 3, 5, 13}},   {5, 2, {1, 1, 5, 5, 17}},   {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
};
constexpr unsigned kSobolBits = 32;

// The direction numbers V_1..V_32 of dimension `d` (0-based), as 32-bit fractions: V_k = m_k 2^(32-k), then the
// recurrence V_k = V_(k-s) ^ (V_(k-s) >> s) ^ sum_(i=1..s-1) a_i V_(k-i) (Bratley and Fox 1988, eq. 2).
std::vector<std::uint32_t> DirectionNumbers(std::size_t d) {
  std::vector<std::uint32_t> v(kSobolBits + 1, 0);  // 1-based
  if (d == 0) {
    for (unsigned k = 1; k <= kSobolBits; ++k) v[k] = std::uint32_t{1} << (kSobolBits - k);
    return v;
  }
  const SobolDirection& dir = kJoeKuo[d - 1];
  for (unsigned k = 1; k <= kSobolBits; ++k) {
    if (k <= dir.s) {
      v[k] = static_cast<std::uint32_t>(dir.m[k - 1]) << (kSobolBits - k);
      continue;
    }
    std::uint32_t value = v[k - dir.s] ^ (v[k - dir.s] >> dir.s);
    for (unsigned i = 1; i < dir.s; ++i)
      if ((dir.a >> (dir.s - 1 - i)) & 1u) value ^= v[k - i];
    v[k] = value;
  }
  return v;
}

}  // namespace

// ---- the distributions

const char* DistributionName(Distribution distribution) {
  return distribution == Distribution::kNormal ? "normal" : "uniform";
}

double StandardNormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double StandardNormalQuantile(double p) {
  if (!(p > 0)) return p == 0 ? -std::numeric_limits<double>::infinity() : kNaN;
  if (!(p < 1)) return p == 1 ? std::numeric_limits<double>::infinity() : kNaN;
  // Acklam (2003): rational approximations in the central region and the two tails
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  double x;
  if (p < kLow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - kLow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // one Halley step on Phi(x) - p (Acklam's refinement): the error e = Phi(x) - p from erfc, which keeps its
  // relative accuracy in the tails
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

double UncertainParameter::ValueAt(double u) const {
  if (distribution == Distribution::kUniform) return lower + u * (upper - lower);
  // truncated normal by inversion: u mapped into [Phi(a), Phi(b)]; the result clamped to the bounds against
  // rounding at a bound far in a tail
  const double pa = std::isfinite(lower) ? StandardNormalCdf((lower - mean) / std_dev) : 0.0;
  const double pb = std::isfinite(upper) ? StandardNormalCdf((upper - mean) / std_dev) : 1.0;
  const double value = mean + std_dev * StandardNormalQuantile(pa + u * (pb - pa));
  return std::min(upper, std::max(lower, value));
}

// ---- the sample designs

const char* SamplingName(Sampling sampling) { return sampling == Sampling::kSobol ? "sobol" : "lhs"; }

std::optional<Sampling> SamplingFromName(const std::string& name) {
  for (Sampling s : {Sampling::kLatinHypercube, Sampling::kSobol})
    if (name == SamplingName(s)) return s;
  return std::nullopt;
}

std::vector<std::vector<double>> LatinHypercube(std::size_t count, std::size_t dimension, std::uint64_t seed) {
  std::vector<std::vector<double>> points(count, std::vector<double>(dimension));
  SplitMix64 random(seed);
  std::vector<std::size_t> strata(count);
  for (std::size_t j = 0; j < dimension; ++j) {
    // a random pairing of samples and strata (Fisher-Yates), then a uniform position inside each stratum
    for (std::size_t i = 0; i < count; ++i) strata[i] = i;
    for (std::size_t i = count; i > 1; --i) std::swap(strata[i - 1], strata[random.Below(i)]);
    for (std::size_t i = 0; i < count; ++i)
      points[i][j] = (static_cast<double>(strata[i]) + random.Open01()) / static_cast<double>(count);
  }
  return points;
}

std::vector<std::vector<double>> SobolPoints(std::size_t count, std::size_t dimension, std::uint64_t seed) {
  if (dimension > kSobolMaxDimension)
    throw std::invalid_argument("Sobol' points have direction numbers for " + std::to_string(kSobolMaxDimension) +
                                " dimensions here, not " + std::to_string(dimension));
  std::vector<std::vector<double>> points(count, std::vector<double>(dimension));
  SplitMix64 random(seed);
  for (std::size_t j = 0; j < dimension; ++j) {
    const std::vector<std::uint32_t> v = DirectionNumbers(j);
    const std::uint32_t shift = static_cast<std::uint32_t>(random.Next() >> 32);
    // Antonov and Saleev's Gray-code order: x_(i+1) = x_i ^ V_c, c the lowest zero bit of i (1-based)
    std::uint32_t x = 0;
    for (std::size_t i = 0; i < count; ++i) {
      points[i][j] = (static_cast<double>(x ^ shift) + 0.5) * 0x1.0p-32;
      unsigned c = 1;
      for (std::size_t n = i; n & 1u; n >>= 1) ++c;
      if (c <= kSobolBits) x ^= v[c];
    }
  }
  return points;
}

std::vector<std::vector<double>> UnitSamples(Sampling sampling, std::size_t count, std::size_t dimension,
                                             std::uint64_t seed) {
  return sampling == Sampling::kSobol ? SobolPoints(count, dimension, seed) : LatinHypercube(count, dimension, seed);
}

// ---- the uncertainty of a study

std::vector<std::vector<double>> SampleValues(const Uncertainty& u) {
  std::vector<std::vector<double>> values = UnitSamples(u.sampling, u.samples, u.parameters.size(), u.seed);
  for (std::vector<double>& sample : values)
    for (std::size_t j = 0; j < u.parameters.size(); ++j) sample[j] = u.parameters[j].ValueAt(sample[j]);
  return values;
}

std::optional<ParameterProblem> FindProblem(const Uncertainty& u) {
  auto at = [](std::size_t i, const std::string& field) {
    return "uncertain.parameters[" + std::to_string(i) + "]" + (field.empty() ? "" : "." + field);
  };
  if (u.parameters.empty()) return ParameterProblem{"uncertain.parameters", "at least one uncertain parameter is needed"};
  std::set<std::string> names;
  for (std::size_t i = 0; i < u.parameters.size(); ++i) {
    const UncertainParameter& p = u.parameters[i];
    const std::string who = " (" + p.name + ")";
    if (p.name.empty() || !names.insert(p.name).second)
      return ParameterProblem{at(i, "key"), "'" + p.name + "' is empty or uncertain twice"};
    if (!p.set) return ParameterProblem{at(i, "key"), "no setter for '" + p.name + "'"};
    if (p.distribution == Distribution::kUniform) {
      if (!std::isfinite(p.lower) || !std::isfinite(p.upper))
        return ParameterProblem{at(i, "lower"), "a uniform range needs finite lower and upper" + who};
      if (!(p.lower < p.upper))
        return ParameterProblem{at(i, "upper"), Number(p.upper) + " must be > lower " + Number(p.lower) + who};
      continue;
    }
    if (!std::isfinite(p.mean)) return ParameterProblem{at(i, "mean"), Number(p.mean) + " must be finite" + who};
    if (!(std::isfinite(p.std_dev) && p.std_dev > 0))
      return ParameterProblem{at(i, "std"), Number(p.std_dev) + " must be finite and > 0" + who};
    if (!(p.lower < p.upper))
      return ParameterProblem{at(i, "upper"), Number(p.upper) + " must be > lower " + Number(p.lower) + who};
    // the truncated normal's mass must not vanish in double precision: within 8 sigma of the mean
    if (p.lower > p.mean + 8 * p.std_dev || p.upper < p.mean - 8 * p.std_dev)
      return ParameterProblem{at(i, p.lower > p.mean ? "lower" : "upper"),
                              "the truncation [" + Number(p.lower) + ", " + Number(p.upper) +
                                  "] is more than 8 standard deviations from the mean " + Number(p.mean) + who};
  }
  if (u.samples < 1) return ParameterProblem{"uncertain.samples", "at least one sample is needed"};
  if (u.sampling == Sampling::kSobol && u.parameters.size() > kSobolMaxDimension)
    return ParameterProblem{"uncertain.sampling", "sobol takes at most " + std::to_string(kSobolMaxDimension) +
                                                      " uncertain parameters here (have " +
                                                      std::to_string(u.parameters.size()) + "); use lhs"};
  for (const SampleStatistic* s : {&u.objective, &u.constraints})
    if (!(s->quantile >= 0 && s->quantile <= 1))
      return ParameterProblem{"uncertain.quantile", Number(s->quantile) + " must be in [0, 1]"};
  return std::nullopt;
}

std::string SampleCaseName(const std::string& scenario, std::size_t sample) {
  return scenario + "@s" + std::to_string(sample + 1);
}

DesignProblem RobustProblem(const DesignProblem& nominal, const Uncertainty& u) {
  DesignProblem robust = nominal;
  SampleLayout& layout = robust.samples;
  layout.scenarios = nominal.scenarios.size();
  layout.samples = u.samples;
  layout.objective = u.objective;
  layout.constraints = u.constraints;
  layout.values = SampleValues(u);
  for (const UncertainParameter& p : u.parameters) {
    layout.parameters.push_back(p.name);
    layout.distributions.push_back(p.distribution == Distribution::kUniform
                                       ? "uniform [" + Number(p.lower) + ", " + Number(p.upper) + "]"
                                       : "normal (mean " + Number(p.mean) + ", std " + Number(p.std_dev) + ")" +
                                             (std::isfinite(p.lower) || std::isfinite(p.upper)
                                                  ? " truncated to [" + Number(p.lower) + ", " + Number(p.upper) + "]"
                                                  : std::string()));
  }
  // scenario s at sample k: the scenario's modifier, then the sampled values (they win over the scenario's)
  for (std::size_t s = 0; s < nominal.scenarios.size(); ++s)
    for (std::size_t k = 0; k < u.samples; ++k) {
      Scenario scenario;
      scenario.name = SampleCaseName(nominal.scenarios[s].name, k);
      const std::function<void(ModelParameters&)> apply = nominal.scenarios[s].apply;
      std::vector<std::function<void(ModelParameters&, double)>> setters;
      for (const UncertainParameter& p : u.parameters) setters.push_back(p.set);
      const std::vector<double> values = layout.values[k];
      scenario.apply = [apply, setters, values](ModelParameters& model) {
        if (apply) apply(model);
        for (std::size_t j = 0; j < setters.size(); ++j) setters[j](model, values[j]);
      };
      robust.scenarios.push_back(std::move(scenario));
    }
  return robust;
}

DesignProblem NominalProblem(const DesignProblem& problem) {
  if (!problem.samples.robust()) return problem;
  DesignProblem nominal = problem;
  nominal.scenarios.resize(std::min(problem.samples.scenarios, problem.scenarios.size()));
  nominal.samples = SampleLayout{};
  return nominal;
}

// ---- what a design does over the samples

std::vector<MetricSpread> SpreadOverSamples(const DesignProblem& problem, const std::vector<ScenarioOutcome>& outcomes,
                                            const std::string& metric, double q) {
  std::vector<MetricSpread> spreads;
  const SampleLayout& layout = problem.samples;
  if (!layout.robust()) return spreads;
  auto value = [&](std::size_t index) {
    return index < outcomes.size() ? FindMetric(outcomes[index].metrics, metric).value_or(kNaN) : kNaN;
  };
  for (std::size_t s = 0; s < layout.scenarios; ++s) {
    MetricSpread spread;
    spread.scenario = problem.scenarios[s].name;
    spread.nominal = value(s);
    std::vector<double> finite;
    for (std::size_t k = 0; k < layout.samples; ++k) {
      spread.samples.push_back(value(layout.CaseOf(s, k)));
      if (std::isfinite(spread.samples.back())) finite.push_back(spread.samples.back());
    }
    if (finite.size() == layout.samples) {
      spread.min = Quantile(finite, 0);
      spread.median = Quantile(finite, 0.5);
      spread.max = Quantile(finite, 1);
      spread.quantile = Quantile(finite, q);
    }
    spreads.push_back(std::move(spread));
  }
  return spreads;
}

std::vector<double> SampleObjectives(const DesignProblem& problem, const std::vector<double>& references,
                                     const std::vector<ScenarioOutcome>& outcomes) {
  std::vector<double> objectives;
  const SampleLayout& layout = problem.samples;
  for (std::size_t k = 0; k < layout.samples; ++k) {
    double j = 0;
    for (std::size_t i = 0; i < problem.objective.terms.size(); ++i) {
      const ObjectiveTerm& term = problem.objective.terms[i];
      std::vector<double> values;
      for (std::size_t s = 0; s < layout.scenarios; ++s) {
        const std::size_t index = layout.CaseOf(s, k);
        values.push_back(index < outcomes.size() ? FindMetric(outcomes[index].metrics, term.metric).value_or(kNaN)
                                                 : kNaN);
      }
      const double reference = i < references.size() ? references[i] : kNaN;
      j += term.weight * Aggregate(problem.objective.aggregation, values) / std::fabs(reference);
    }
    objectives.push_back(j);
  }
  return objectives;
}

}  // namespace tdb::optim

#include "cli/pareto_output.h"

#include <cmath>

#include <fmt/format.h>

#include "cli/atomic_file.h"
#include "cli/csv.h"
#include "cli/effective_study.h"
#include "study/metric_catalog.h"
#include "study/model_keys.h"

namespace tdb::cli {
namespace {

using optim::ParetoPoint;
using optim::ParetoResult;

nlohmann::ordered_json Number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
}

// 17 significant digits: a point's design is what its study file repeats
std::string Cell(double value) { return std::isfinite(value) ? fmt::format("{:.17g}", value) : std::string(); }

std::string UnitOf(const std::string& metric) {
  const study::MetricInfo* info = study::FindMetricInfo(metric);
  return info && info->unit != "-" ? info->unit : "1";
}

std::string SiUnitOfKey(const std::string& key) {
  const study::KeySpec* spec = study::FindKey(key);
  const std::string unit = spec ? std::string(spec->SiUnit()) : std::string();
  return unit.empty() || unit == "-" ? "1" : unit;
}

// The first objective term's metric, the quantity of the front's first axis.
std::string FirstMetric(const optim::DesignProblem& problem) {
  return problem.objective.terms.empty() ? std::string() : problem.objective.terms[0].metric;
}

}  // namespace

nlohmann::ordered_json ParetoJson(const optim::DesignProblem& problem, const ParetoResult& front) {
  nlohmann::ordered_json j;
  j["method"] = "epsilon-constraint: the objective minimized under the constraints and " + front.metric +
                " <= epsilon, epsilons evenly between the two anchors; each solve warm-started from the one before";
  j["status"] = optim::OptimizationStatusName(front.status);
  j["message"] = front.message;
  j["first_metric"] = FirstMetric(problem);
  j["first_aggregate"] = optim::AggregationName(problem.objective.aggregation);
  j["second_metric"] = front.metric;
  j["second_aggregate"] = front.aggregation;
  j["knee"] = front.knee >= 0 ? nlohmann::ordered_json(front.knee) : nlohmann::ordered_json();
  j["evaluations"] = front.evaluations;
  j["simulated"] = front.simulated;
  j["replayed"] = front.replayed;
  j["wall_time_s"] = front.wall_time_s;
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < front.points.size(); ++k) {
    const ParetoPoint& p = front.points[k];
    nlohmann::ordered_json point;
    point["index"] = k;
    point["kind"] = optim::ParetoPointKindName(p.kind);
    point["epsilon"] = Number(p.epsilon);
    point["status"] = optim::OptimizationStatusName(p.status);
    point["on_front"] = p.on_front;
    point["knee"] = static_cast<int>(k) == front.knee;
    point["feasible"] = p.design.feasible;
    nlohmann::ordered_json x = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < p.design.x_si.size() && i < problem.variables.size(); ++i)
      x[problem.variables[i].name] = Number(p.design.x_si[i]);
    point["x"] = x;
    point["objective"] = Number(p.objective);
    point["first"] = Number(p.first);
    point["second"] = Number(p.second);
    point["tradeoff"] = Number(p.tradeoff);
    point["evaluations"] = p.evaluations;
    point["simulated"] = p.simulated;
    points.push_back(point);
  }
  j["points"] = points;
  return j;
}

void WriteParetoFront(const study::Study& study, const optim::DesignProblem& problem, const ParetoResult& front,
                      const std::filesystem::path& folder) {
  const std::string first = FirstMetric(problem);
  std::string csv = "point,kind,on_front,knee,feasible,status,epsilon [" + UnitOf(front.metric) + "]";
  for (const optim::DesignVariable& v : problem.variables) csv += "," + CsvField(v.name + " [" + SiUnitOfKey(v.name) + "]");
  csv += ",objective [1]," + CsvField(first + " [" + UnitOf(first) + "]") + "," +
         CsvField(front.metric + " [" + UnitOf(front.metric) + "]") + "," +
         CsvField("tradeoff [" + UnitOf(first) + "/" + UnitOf(front.metric) + "]") + ",evaluations,simulated\n";
  std::filesystem::create_directories(folder / "pareto");
  for (std::size_t k = 0; k < front.points.size(); ++k) {
    const ParetoPoint& p = front.points[k];
    csv += fmt::format("{},{},{},{},{},{},{}", k, optim::ParetoPointKindName(p.kind), p.on_front ? 1 : 0,
                       static_cast<int>(k) == front.knee ? 1 : 0, p.design.feasible ? 1 : 0,
                       optim::OptimizationStatusName(p.status), Cell(p.epsilon));
    for (std::size_t i = 0; i < problem.variables.size(); ++i)
      csv += "," + (i < p.design.x_si.size() ? Cell(p.design.x_si[i]) : std::string());
    csv += fmt::format(",{},{},{},{},{},{}\n", Cell(p.objective), Cell(p.first), Cell(p.second), Cell(p.tradeoff),
                       p.evaluations, p.simulated);
    if (!p.on_front) continue;
    // a simulate study of the point (the scenarios' overrides are not applied), as best.yaml is of the optimum
    study::Study point;
    point.name = fmt::format("{}_pareto_{}", study.name, k);
    point.kind = study::StudyKind::kSimulate;
    point.description = fmt::format("point {} of the Pareto front of optimize study '{}': {} {}, {} {}{}", k,
                                    study.name, first, study::ReadableMetricValue(first, p.first), front.metric,
                                    study::ReadableMetricValue(front.metric, p.second),
                                    static_cast<int>(k) == front.knee ? " (the knee)" : "");
    point.parameters.model = problem.ModelAt(p.design.x_si);
    point.parameters.options = study.parameters.options;
    WriteFileAtomically(folder / "pareto" / fmt::format("point_{}.yaml", k), EffectiveStudyYaml(point));
  }
  WriteFileAtomically(folder / "pareto.csv", csv);
}

std::string ParetoBrief(const optim::DesignProblem& problem, const ParetoResult& front) {
  const std::string first = FirstMetric(problem);
  std::string b = fmt::format("  Pareto front of {} against {} ({} of the scenarios): {}\n", first, front.metric,
                              front.aggregation, front.message);
  for (std::size_t k = 0; k < front.points.size(); ++k) {
    const ParetoPoint& p = front.points[k];
    std::string x;
    for (std::size_t i = 0; i < p.design.x_si.size() && i < problem.variables.size(); ++i)
      x += fmt::format("{}{} {}", i ? ", " : "", problem.variables[i].name,
                       study::ReadableKeyValue(problem.variables[i].name, p.design.x_si[i]));
    b += fmt::format("    {:2d} {:13s} {:>12s} {:>12s}{}{}  {}\n", k, optim::ParetoPointKindName(p.kind),
                     study::ReadableMetricValue(first, p.first), study::ReadableMetricValue(front.metric, p.second),
                     p.on_front ? "" : "  (off the front)", static_cast<int>(k) == front.knee ? "  <- knee" : "", x);
  }
  return b;
}

}  // namespace tdb::cli

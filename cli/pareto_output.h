// What a Pareto front (optim/pareto.h) writes into an optimize run's folder and says: `pareto.csv` (one row per
// solve: its kind and epsilon, the design, both objectives, the local trade-off, whether it is on the front and
// the knee), `pareto/point_K.yaml` (a simulate study of each point on the front), summary.json's "pareto" object
// and a few lines for the terminal. The run's optimum (best.yaml, the verdicts, the report's traces) is the knee.
#ifndef TDB_CLI_PARETO_OUTPUT_H_
#define TDB_CLI_PARETO_OUTPUT_H_

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "optim/design_problem.h"
#include "optim/pareto.h"
#include "study/study.h"

namespace tdb::cli {

nlohmann::ordered_json ParetoJson(const optim::DesignProblem& problem, const optim::ParetoResult& front);

// pareto.csv and pareto/point_K.yaml (written atomically; throws OutputError).
void WriteParetoFront(const study::Study& study, const optim::DesignProblem& problem, const optim::ParetoResult& front,
                      const std::filesystem::path& folder);

// The front for a person: the points in engineering units, the knee, the trade-off.
std::string ParetoBrief(const optim::DesignProblem& problem, const optim::ParetoResult& front);

}  // namespace tdb::cli

#endif  // TDB_CLI_PARETO_OUTPUT_H_

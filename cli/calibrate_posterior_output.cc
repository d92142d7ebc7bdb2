#include "cli/calibrate_posterior_output.h"

#include <fmt/format.h>

#include "cli/csv.h"
#include "cli/json_codec.h"
#include "study/model_keys.h"

namespace tdb::cli {

nlohmann::ordered_json PosteriorJson(const calibration::Posterior& posterior) {
  nlohmann::ordered_json out;
  out["computed"] = posterior.computed;
  if (!posterior.computed) return out;
  out["method"] = "affine-invariant ensemble sampler (Goodman and Weare 2010, stretch move)";
  out["walkers"] = posterior.walkers;
  out["steps"] = posterior.steps;
  out["burn_in_steps"] = posterior.burn_in_steps;
  out["seed"] = posterior.seed;
  out["variance_scale"] = JsonNumber(posterior.variance_scale);
  out["acceptance_rate"] = JsonNumber(posterior.acceptance_rate);
  out["converged"] = posterior.converged;
  out["diagnosis"] = posterior.diagnosis;
  out["max_rhat"] = JsonNumber(calibration::kPosteriorMaxRhat);
  out["min_effective_samples"] = JsonNumber(calibration::kPosteriorMinEss);
  out["parameters"] = nlohmann::ordered_json::array();
  for (const calibration::PosteriorParameter& p : posterior.parameters)
    out["parameters"].push_back({{"key", p.name},
                                 {"unit", p.unit},
                                 {"log_scale", p.log_scale},
                                 {"mean", JsonNumber(p.mean)},
                                 {"standard_deviation", JsonNumber(p.standard_deviation)},
                                 {"median", JsonNumber(p.median)},
                                 {"credible_interval", {JsonNumber(p.lower), JsonNumber(p.upper)}},
                                 {"rhat", JsonNumber(p.rhat)},
                                 {"autocorrelation_time", JsonNumber(p.autocorrelation_time)},
                                 {"effective_samples", JsonNumber(p.effective_samples)}});
  nlohmann::ordered_json matrix = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < posterior.correlation.rows(); ++i) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (Eigen::Index j = 0; j < posterior.correlation.cols(); ++j) row.push_back(JsonNumber(posterior.correlation(i, j)));
    matrix.push_back(row);
  }
  out["correlation"] = matrix;
  out["stored_draws"] = posterior.draws.rows();
  out["simulations"] = posterior.simulations;
  out["failed_points"] = posterior.failed_points;
  out["wall_time_s"] = JsonNumber(posterior.wall_time_s);
  return out;
}

std::string PosteriorCsv(const calibration::Posterior& posterior) {
  if (!posterior.computed || posterior.draws.rows() == 0) return "";
  std::string out = "draw";
  for (const calibration::PosteriorParameter& p : posterior.parameters)
    out += "," + CsvField(p.name + " [" + p.unit + "]");
  out += "\n";
  for (Eigen::Index r = 0; r < posterior.draws.rows(); ++r) {
    out += std::to_string(r);
    for (Eigen::Index j = 0; j < posterior.draws.cols(); ++j) out += "," + study::FormatNumber(posterior.draws(r, j));
    out += "\n";
  }
  return out;
}

}  // namespace tdb::cli

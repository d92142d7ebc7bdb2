// The MCMC posterior of a calibration (calibration/posterior.h) as the run writes it: the "posterior" object of
// summary.json's "calibrate" and posterior.csv, the kept draws (thinned) one row per draw in SI.
#ifndef TDB_CLI_CALIBRATE_POSTERIOR_OUTPUT_H_
#define TDB_CLI_CALIBRATE_POSTERIOR_OUTPUT_H_

#include <string>

#include <nlohmann/json.hpp>

#include "calibration/posterior.h"

namespace tdb::cli {

// {computed: false} when no posterior was asked for; else the sampler's settings, acceptance, convergence verdict
// and per parameter mean, standard deviation, median, 95 % credible interval, R-hat, autocorrelation time and
// effective samples, and the correlation matrix.
nlohmann::ordered_json PosteriorJson(const calibration::Posterior& posterior);

// "draw,<key> [unit],..." then one row per stored draw; empty when no posterior was computed.
std::string PosteriorCsv(const calibration::Posterior& posterior);

}  // namespace tdb::cli

#endif  // TDB_CLI_CALIBRATE_POSTERIOR_OUTPUT_H_

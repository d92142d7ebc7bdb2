// The MCMC posterior section of the calibrate report (calibration/posterior.h): the sampler's settings and its
// convergence, per parameter the credible interval beside the profile's, and a histogram of the draws
// (posterior.csv) with both intervals marked.
#ifndef TDB_REPORT_CALIBRATE_POSTERIOR_H_
#define TDB_REPORT_CALIBRATE_POSTERIOR_H_

#include <filesystem>
#include <string>
#include <vector>

#include "report/html.h"

namespace tdb::report {

// "" when the run sampled no posterior. `c` is summary.json's "calibrate"; the plots are appended to *svgs.
std::string PosteriorHtml(const std::filesystem::path& folder, const Json& c, std::vector<std::string>* svgs);

}  // namespace tdb::report

#endif  // TDB_REPORT_CALIBRATE_POSTERIOR_H_

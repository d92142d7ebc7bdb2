// The multi-start section of the calibrate report (calibration/multistart.h): the table of starts (from where,
// to where, cost, delta chi^2 to the best, distance in standard errors, minimum, status), the verdict in words,
// and per parameter a plot of where each start went.
#ifndef TDB_REPORT_CALIBRATE_MULTISTART_H_
#define TDB_REPORT_CALIBRATE_MULTISTART_H_

#include <string>
#include <vector>

#include "report/html.h"

namespace tdb::report {

// summary.json "calibrate"."multistart"; empty when the run computed none. The plots' SVGs land in *svgs.
std::string MultiStartHtml(const Json& multistart, std::vector<std::string>* svgs);

}  // namespace tdb::report

#endif  // TDB_REPORT_CALIBRATE_MULTISTART_H_

# tdb_report: the design-review reports (report.html, optionally report.pdf), built from what a run wrote in its
# folder, so that `tdb report DIR` rebuilds the report of a finished or an interrupted run. Part of the edge: it
# reads the run's files with the command line's readers, and draws with gnuplot.
add_library(tdb_report STATIC
  calibrate.cc
  calibrate_posterior.cc
  calibrate_validation.cc
  calibrate_multistart.cc
  compare.cc
  gnuplot.cc
  html.cc
  optimize.cc
  pareto.cc
  report.cc
  simulate.cc
  sweep.cc)
add_library(tdb::report ALIAS tdb_report)
target_include_directories(tdb_report PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(tdb_report PUBLIC tdb::cli PRIVATE OpenSSL::Crypto)
tdb_warnings(tdb_report)

# tdb_study: the study layer between the solvers and the edge. The study as typed data, the key registry and
# units, sweeps (grid, limit speed, waterfall, trends) and the building of optimization and calibration problems.
# No YAML, no JSON, no files, no printing: the command line reads and writes what this computes.
add_library(tdb_study STATIC
  calibrate_problem.cc
  calibration_verdicts.cc
  compare.cc
  metric_catalog.cc
  model_keys.cc
  optimize_problem.cc
  study.cc
  sweep.cc
  trends.cc
  units.cc
  verdicts.cc)
add_library(tdb::study ALIAS tdb_study)
target_include_directories(tdb_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(tdb_study PUBLIC tdb::core tdb::optim tdb::calibration PRIVATE fmt::fmt)
tdb_warnings(tdb_study)

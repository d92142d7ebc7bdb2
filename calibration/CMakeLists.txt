# tdb_calibration: Ceres fits of contact and support parameters to measured drops. Pure library: no files, no
# printing; the study layer builds its problems and the CLI (kind: calibrate) loads the recordings.
# Ceres and the thread library link PRIVATE, so no Ceres header leaks into the public headers.
find_package(Ceres 2.1 REQUIRED)

add_library(tdb_calibration STATIC
  calibration.cc
  features.cc
  fit_evaluation.cc
  fit_setup.cc
  jacobian_check.cc
  measured_drop.cc
  nuisance.cc
  multistart.cc
  problem.cc
  posterior.cc
  profile.cc
  synthetic_data.cc
  validation.cc)
add_library(tdb::calibration ALIAS tdb_calibration)
target_link_libraries(tdb_calibration PUBLIC tdb::core PRIVATE Ceres::ceres)
tdb_warnings(tdb_calibration)

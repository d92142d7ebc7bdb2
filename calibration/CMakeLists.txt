# tdb_calibration: Ceres fits of contact and support parameters to measured drops (issue 7). Pure library: no
# files, no printing; the CLI (kind: calibrate) loads the measured CSV files and writes calibrated.yaml.
# Ceres and the thread library link PRIVATE, so no Ceres header leaks into the public headers.
find_package(Ceres 2.1 REQUIRED)

add_library(tdb_calibration STATIC
  calibration.cc
  features.cc
  fit_evaluation.cc
  fit_setup.cc
  measured_drop.cc
  synthetic_data.cc)
target_include_directories(tdb_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tdb_calibration PUBLIC tdb_core PRIVATE Ceres::ceres Threads::Threads)
tdb_warnings(tdb_calibration)

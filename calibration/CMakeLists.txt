# tdb_calibration: Ceres fits of contact and support parameters to measured drops. Its sources arrive with the
# calibration issue; until then the target only carries the dependency on the core.
add_library(tdb_calibration INTERFACE)
target_link_libraries(tdb_calibration INTERFACE tdb_core)

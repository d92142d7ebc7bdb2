# tdb_core: the physics. Eigen and SUNDIALS only: no YAML, no files, no printing.
add_library(tdb_core STATIC
  bearing_capacity.cc
  bearing_drag.cc
  channel_sensitivities.cc
  contact_laws.cc
  end_face_friction.cc
  drop_recorder.cc
  drop_summary.cc
  rigid_rotor_model.cc
  rigid_rotor_simulation.cc
  metrics.cc
  multiscale.cc
  parallel_for.cc
  parameters.cc
  sensitivity_probe.cc
  serial_vector_ops.cc
  simulation.cc
  cvodes_common.cc
  thermal_network.cc
  time_series.cc
  touchdown_model.cc
  whirl_spectrum.cc)
add_library(tdb::core ALIAS tdb_core)
target_include_directories(tdb_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(tdb_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE SUNDIALS::cvodes)
tdb_warnings(tdb_core)

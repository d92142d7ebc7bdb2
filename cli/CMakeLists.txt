# tdb_cli: the edge. Study files (YAML) -> the typed study of tdb_study, the runs with their result files and
# stores, the benchmark driver. The only place that sees yaml-cpp, CLI11 (main.cc alone), JSON and files.

# the embedded default study: the text of studies/default_design.yaml (the design optimization) compiled in, so
# `tdb run` works without a file; CMake reconfigures when the study changes
set(TDB_DEFAULT_STUDY_FILE ${PROJECT_SOURCE_DIR}/studies/default_design.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TDB_DEFAULT_STUDY_FILE})
file(READ ${TDB_DEFAULT_STUDY_FILE} TDB_DEFAULT_STUDY_TEXT)
get_filename_component(TDB_DEFAULT_STUDY_NAME ${TDB_DEFAULT_STUDY_FILE} NAME_WE)
# the paper's 3000 r/min drop, which `tdb bench` times
set(TDB_DROP_STUDY_FILE ${PROJECT_SOURCE_DIR}/studies/paper_3000rpm.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TDB_DROP_STUDY_FILE})
file(READ ${TDB_DROP_STUDY_FILE} TDB_DROP_STUDY_TEXT)
get_filename_component(TDB_DROP_STUDY_NAME ${TDB_DROP_STUDY_FILE} NAME_WE)
# and the paper's waterfall, which `tdb bench --waterfall` times
set(TDB_WATERFALL_STUDY_FILE ${PROJECT_SOURCE_DIR}/studies/paper_waterfall.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TDB_WATERFALL_STUDY_FILE})
file(READ ${TDB_WATERFALL_STUDY_FILE} TDB_WATERFALL_STUDY_TEXT)
get_filename_component(TDB_WATERFALL_STUDY_NAME ${TDB_WATERFALL_STUDY_FILE} NAME_WE)
# and the run-down of the soft-support design, which `tdb bench --rundown` times. Until the study exists nothing is
# embedded (the command then asks for --study) and CMake watches the studies folder instead, so that the file's
# arrival reconfigures the build
set(TDB_RUNDOWN_STUDY_FILE ${PROJECT_SOURCE_DIR}/studies/soft_support_6000rpm_rundown.yaml)
if(EXISTS ${TDB_RUNDOWN_STUDY_FILE})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TDB_RUNDOWN_STUDY_FILE})
  file(READ ${TDB_RUNDOWN_STUDY_FILE} TDB_RUNDOWN_STUDY_TEXT)
else()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/studies)
  set(TDB_RUNDOWN_STUDY_TEXT "")
endif()
get_filename_component(TDB_RUNDOWN_STUDY_NAME ${TDB_RUNDOWN_STUDY_FILE} NAME_WE)
configure_file(embedded_study.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_study.cc @ONLY)

add_library(tdb_cli STATIC
  atomic_file.cc
  bench.cc
  bench_jacobian.cc
  calibrate_run.cc
  calibrate_posterior_output.cc
  calibrate_section.cc
  catalog_text.cc
  compare_run.cc
  csv.cc
  effective_study.cc
  json_codec.cc
  measured_data.cc
  optimize_run.cc
  pareto_output.cc
  optimize_study.cc
  progress_bar.cc
  results_writer.cc
  rigid_rotor_run.cc
  run_lock.cc
  run_study.cc
  study_loader.cc
  sweep_store.cc
  text_input.cc
  version.cc
  yaml_reader.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_study.cc)
add_library(tdb::cli ALIAS tdb_cli)
target_include_directories(tdb_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(tdb_cli
  PUBLIC tdb::study fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
# on this one file only, so that a new git revision recompiles one file
set_source_files_properties(version.cc PROPERTIES COMPILE_DEFINITIONS
  "TDB_VERSION=\"${PROJECT_VERSION}\";TDB_GIT_REVISION=\"${TDB_GIT_REVISION}\"")
tdb_warnings(tdb_cli)

add_executable(tdb main.cc)
target_link_libraries(tdb PRIVATE tdb::cli tdb::report CLI11::CLI11)
tdb_warnings(tdb)

# writes the synthetic example recordings of studies/data/ (their header comments give the command)
add_executable(tdb_make_calibration_data make_calibration_data.cc)
target_link_libraries(tdb_make_calibration_data PRIVATE tdb::cli)
tdb_warnings(tdb_make_calibration_data)

# One GoogleTest executable per test file; CTest labels by folder: unit, physics, regression, cli.
find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

function(tdb_add_test_folder folder label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
    target_compile_definitions(${name} PRIVATE TDB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               TDB_BINARY_DIR="${PROJECT_BINARY_DIR}")
    tdb_warnings(${name})
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

tdb_add_test_folder(unit unit tdb_core)
tdb_add_test_folder(physics physics tdb_core)
tdb_add_test_folder(regression regression tdb_core tdb_cli)
tdb_add_test_folder(cli cli tdb_cli)
tdb_add_test_folder(optim optim tdb_optim)
tdb_add_test_folder(calibration calibration tdb_calibration)

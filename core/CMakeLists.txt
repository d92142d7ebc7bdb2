# tdb_core: the physics. Eigen and SUNDIALS only: no YAML, no files, no printing.
file(GLOB TDB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(tdb_core STATIC ${TDB_CORE_SOURCES})
target_include_directories(tdb_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tdb_core PUBLIC Eigen3::Eigen PRIVATE SUNDIALS::cvodes)
tdb_warnings(tdb_core)

# tdb_optim: design optimization over drop scenarios (NLopt, Ipopt). Sees only tdb_core's public headers; the
# solver libraries link PRIVATE so that their headers never leak into the users of optim/ (the CLI, the tests).
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

file(GLOB TDB_OPTIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(tdb_optim STATIC ${TDB_OPTIM_SOURCES})
target_link_libraries(tdb_optim PUBLIC tdb_core Threads::Threads PRIVATE NLopt::nlopt_cxx PkgConfig::IPOPT)
tdb_warnings(tdb_optim)

# tdb_optim: design optimization over drop scenarios (NLopt, Ipopt). Sees only tdb_core's public headers; the
# solver libraries link PRIVATE so that their headers never leak into the users of optim/ (the CLI, the tests).
find_package(NLopt 2.7 REQUIRED CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(tdb_optim STATIC
  design_problem.cc
  design_review.cc
  evaluator.cc
  finite_difference.cc
  gradient_probe.cc
  ipopt_adapter.cc
  nlopt_adapter.cc
  optimize_design.cc
  optimizer.cc
  optimizer_options.cc
  pareto.cc
  sensitivity.cc
  uncertainty.cc)
add_library(tdb::optim ALIAS tdb_optim)
target_link_libraries(tdb_optim PUBLIC tdb::core PRIVATE NLopt::nlopt_cxx PkgConfig::IPOPT)
tdb_warnings(tdb_optim)

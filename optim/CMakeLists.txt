# tdb_optim: design optimization over drop scenarios (NLopt, Ipopt). Its sources arrive with the optimization
# issue; until then the target only carries the dependency on the core so that the module layout is fixed.
add_library(tdb_optim INTERFACE)
target_link_libraries(tdb_optim INTERFACE tdb_core)

# One library per layer, in the order data flows (docs/architecture.md):
# scenario → simulation → trajectory → render and site, the run's analysis
# and its law's theory beside them, campaigns on top of simulation and
# site, and the command line on top. Each folder's CMakeLists.txt says what
# its layer may link.
add_subdirectory(common)
add_subdirectory(scenario)
add_subdirectory(trajectory)
add_subdirectory(analysis)
add_subdirectory(theory)
add_subdirectory(simulation)
add_subdirectory(render)
add_subdirectory(site)
add_subdirectory(campaign)
add_subdirectory(cli)

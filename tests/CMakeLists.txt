find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and integration tests of the simulation core. Test data (scenarios,
# meshes) are found through a configured path, never the working directory.
add_executable(core_tests
  mass_properties_test.cpp
  payload_surface_test.cpp
  scenario_file_test.cpp
  controller_test.cpp
  simulation_test.cpp
  robot_effects_test.cpp
  loads_test.cpp
  grasp_test.cpp
  reference_test.cpp
  wrench_test.cpp
  plugin_test.cpp
  controller_laws_test.cpp
  reference_integrator.cpp
  trajectory_json_test.cpp
  trajectory_reader_test.cpp
  atomic_file_test.cpp
  body_state_test.cpp
  body_alone_test.cpp
  command_heap_test.cpp
  csv_test.cpp
  trajectory_csv_test.cpp
  json_input_test.cpp precession_test.cpp settling_rule_test.cpp lyapunov_record_test.cpp
  worker_pool_test.cpp
  input_integrity_test.cpp
  measures_test.cpp
)
target_link_libraries(core_tests PRIVATE
  cotransport_simulation cotransport_theory cotransport_analysis cotransport_trajectory GTest::gtest_main)

# Plug-ins for the tests (tests/plugins/test_plugin.c): one that misbehaves on
# request, one built for another ABI, one without the export; and the
# example my-pd, built in-tree too so the tests can compare it with "pd".
enable_language(C)
add_library(test_plugin MODULE plugins/test_plugin.c)
add_library(test_plugin_abi2 MODULE plugins/test_plugin.c)
target_compile_definitions(test_plugin_abi2 PRIVATE TEST_PLUGIN_ABI=2)
add_library(test_plugin_no_export MODULE plugins/test_plugin.c)
target_compile_definitions(test_plugin_no_export PRIVATE TEST_PLUGIN_NO_EXPORT)
foreach(plugin test_plugin test_plugin_abi2 test_plugin_no_export)
  target_include_directories(${plugin} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()
add_dependencies(core_tests test_plugin test_plugin_abi2 test_plugin_no_export my-pd)

target_compile_definitions(core_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>"
  COTRANSPORT_TEST_PLUGIN="$<TARGET_FILE:test_plugin>"
  COTRANSPORT_TEST_PLUGIN_ABI2="$<TARGET_FILE:test_plugin_abi2>"
  COTRANSPORT_TEST_PLUGIN_NO_EXPORT="$<TARGET_FILE:test_plugin_no_export>"
  COTRANSPORT_MY_PD_PLUGIN="$<TARGET_FILE:my-pd>")
gtest_discover_tests(core_tests PROPERTIES LABELS core)

# Obstacles: contacts, distances, the safety stage and the scenario keys.
add_executable(obstacle_tests obstacles_test.cpp safety_stage_test.cpp)
target_link_libraries(obstacle_tests PRIVATE
  cotransport_simulation cotransport_analysis cotransport_trajectory GTest::gtest_main)
target_compile_definitions(obstacle_tests PRIVATE COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(obstacle_tests PROPERTIES LABELS core)

add_executable(cli_tests cli_test.cpp cli_export_test.cpp cli_memory_test.cpp cli_law_failure_test.cpp docs_examples_test.cpp
  cli_integrity_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>"
  COTRANSPORT_TEST_PLUGIN="$<TARGET_FILE:test_plugin>"
  COTRANSPORT_MY_PD_PLUGIN="$<TARGET_FILE:my-pd>")
add_dependencies(cli_tests cotransport test_plugin my-pd)
gtest_discover_tests(cli_tests PROPERTIES LABELS cli)

# Campaigns: the plan reader and trials in-process, the command end to end.
add_executable(campaign_tests campaign_test.cpp)
target_link_libraries(campaign_tests PRIVATE cotransport_campaign GTest::gtest_main)
target_compile_definitions(campaign_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>"
  COTRANSPORT_MY_PD_PLUGIN="$<TARGET_FILE:my-pd>"
  COTRANSPORT_TEST_PLUGIN="$<TARGET_FILE:test_plugin>")
add_dependencies(campaign_tests cotransport my-pd test_plugin)
gtest_discover_tests(campaign_tests PROPERTIES LABELS campaign)

add_subdirectory(web)
add_subdirectory(slurm)
add_subdirectory(python)

# The example plug-in builds from its own folder with the host's cmake, as
# docs/controllers.md tells a user to, and runs: the same frames as "pd".
add_test(NAME example_plugin_builds_and_runs
  COMMAND ${CMAKE_COMMAND}
    -DCMAKE_COMMAND_TO_USE=${CMAKE_COMMAND}
    -DSOURCE=${PROJECT_SOURCE_DIR}/controllers/examples/my-pd
    -DBUILD=${PROJECT_BINARY_DIR}/example-my-pd
    -DCOTRANSPORT=$<TARGET_FILE:cotransport>
    -DSCENARIO=${CMAKE_CURRENT_SOURCE_DIR}/plugins/my-pd-box.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/plugins/example_plugin.cmake)
set_tests_properties(example_plugin_builds_and_runs PROPERTIES LABELS cli TIMEOUT 300)

# Style (label `style`): every tracked *.cpp and *.h as clang-format writes it.
add_test(NAME clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77 TIMEOUT 120)

add_subdirectory(render)

# Benchmark, not a test: the cost of a run against bare Bullet stepping the
# same body. See docs/benchmarks.md.
add_executable(bench_simulation benchmarks/bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE
  cotransport_simulation cotransport_theory cotransport_analysis cotransport_physics Bullet::Bullet)
target_compile_definitions(bench_simulation PRIVATE COTRANSPORT_SOURCE_DIR_FOR_BENCH="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_MY_PD_PLUGIN_FOR_BENCH="$<TARGET_FILE:my-pd>")
add_dependencies(bench_simulation my-pd)

# Benchmark, not a test: one campaign trial against a bare simulate() of the
# same scenario; with bench_campaign.sh, trials/s for 1 and 2 jobs.
add_executable(bench_campaign benchmarks/bench_campaign.cpp)
target_link_libraries(bench_campaign PRIVATE cotransport_campaign)
target_compile_definitions(bench_campaign PRIVATE COTRANSPORT_SOURCE_DIR_FOR_BENCH="${PROJECT_SOURCE_DIR}")

# The boundaries the layers' CMakeLists.txt promise (docs/architecture.md).
find_program(COTRANSPORT_READELF NAMES readelf REQUIRED)
add_test(NAME layer_links_no_bullet
  COMMAND ${CMAKE_COMMAND}
    -DLINKS_DIR=${PROJECT_BINARY_DIR}/layer_links
    -DRENDER_MODULE=$<TARGET_FILE:cotransport_render_module>
    -DREADELF=${COTRANSPORT_READELF}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layer_links.cmake)
set_tests_properties(layer_links_no_bullet PROPERTIES LABELS core)

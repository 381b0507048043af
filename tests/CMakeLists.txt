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
  reference_integrator.cpp
  trajectory_json_test.cpp
  trajectory_reader_test.cpp
  atomic_file_test.cpp
  csv_test.cpp
  trajectory_csv_test.cpp
  json_input_test.cpp precession_test.cpp settling_rule_test.cpp lyapunov_record_test.cpp
)
target_link_libraries(core_tests PRIVATE cotransport_simulation cotransport_trajectory GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
gtest_discover_tests(core_tests PROPERTIES LABELS core)

# Obstacles: contacts, distances, the safety stage and the scenario keys.
add_executable(obstacle_tests obstacles_test.cpp safety_stage_test.cpp)
target_link_libraries(obstacle_tests PRIVATE cotransport_simulation cotransport_trajectory GTest::gtest_main)
target_compile_definitions(obstacle_tests PRIVATE COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(obstacle_tests PROPERTIES LABELS core)

add_executable(cli_tests cli_test.cpp cli_export_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
add_dependencies(cli_tests cotransport)
gtest_discover_tests(cli_tests PROPERTIES LABELS cli)

# Campaigns: the plan reader and trials in-process, the command end to end.
add_executable(campaign_tests campaign_test.cpp)
target_link_libraries(campaign_tests PRIVATE cotransport_campaign GTest::gtest_main)
target_compile_definitions(campaign_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
add_dependencies(campaign_tests cotransport)
gtest_discover_tests(campaign_tests PROPERTIES LABELS campaign)

add_subdirectory(web)
add_subdirectory(slurm)

# Style (label `style`): every tracked *.cpp and *.h as clang-format writes it.
add_test(NAME clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77 TIMEOUT 120)

add_subdirectory(render)

# Benchmark, not a test: the cost of a run against bare Bullet stepping the
# same body. See docs/benchmarks.md.
add_executable(bench_simulation benchmarks/bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE cotransport_simulation cotransport_physics Bullet::Bullet)
target_compile_definitions(bench_simulation PRIVATE COTRANSPORT_SOURCE_DIR_FOR_BENCH="${PROJECT_SOURCE_DIR}")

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

find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and integration tests of the simulation core. Test data (scenarios,
# meshes) are found through a configured path, never the working directory.
add_executable(core_tests
  mass_properties_test.cpp
  scenario_file_test.cpp
  controller_test.cpp
  simulation_test.cpp
  reference_integrator.cpp
  trajectory_json_test.cpp
  atomic_file_test.cpp
)
target_link_libraries(core_tests PRIVATE cotransport_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
gtest_discover_tests(core_tests PROPERTIES LABELS core)

add_executable(cli_tests cli_test.cpp)
target_link_libraries(cli_tests PRIVATE GTest::gtest_main)
target_compile_definitions(cli_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
add_dependencies(cli_tests cotransport)
gtest_discover_tests(cli_tests PROPERTIES LABELS cli)

add_subdirectory(web)

# Style (label `style`): every tracked *.cpp and *.h as clang-format writes it.
add_test(NAME clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77 TIMEOUT 120)

add_subdirectory(render)

# Benchmark, not a test: the cost of a run against bare Bullet stepping the
# same body. See docs/benchmarks.md.
add_executable(bench_simulation benchmarks/bench_simulation.cpp)
target_link_libraries(bench_simulation PRIVATE cotransport_core Bullet::Bullet)
target_compile_definitions(bench_simulation PRIVATE COTRANSPORT_SOURCE_DIR_FOR_BENCH="${PROJECT_SOURCE_DIR}")

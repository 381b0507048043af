# `cotransport campaign slurm` (label `slurm`):
# - slurm_scripts_tests: the batch scripts' text, and bash reading them back;
# - campaign_slurm: a real single-node Slurm cluster (single_node_cluster.sh)
#   runs a campaign through `campaign slurm --submit`, and its results.csv
#   must equal a local run's bytes. Skipped (77) only where slurmctld is not
#   installed; fails instead where COTRANSPORT_REQUIRE_ALL_TESTS is set.
add_executable(slurm_scripts_tests slurm_scripts_test.cpp)
target_link_libraries(slurm_scripts_tests PRIVATE cotransport_campaign GTest::gtest_main)
gtest_discover_tests(slurm_scripts_tests PROPERTIES LABELS slurm)

add_test(NAME campaign_slurm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm_test.sh
    $<TARGET_FILE:cotransport> ${CMAKE_CURRENT_SOURCE_DIR}/small-plan.json ${CMAKE_CURRENT_BINARY_DIR}/campaign_slurm)
# The script waits at most 120 s for the jobs; here they take seconds.
set_tests_properties(campaign_slurm PROPERTIES LABELS "slurm;cli" SKIP_RETURN_CODE 77 TIMEOUT 300)

# The command without a cluster: a stand-in sbatch on PATH.
add_executable(campaign_slurm_command_tests campaign_slurm_command_test.cpp)
target_link_libraries(campaign_slurm_command_tests PRIVATE cotransport_campaign GTest::gtest_main)
target_compile_definitions(campaign_slurm_command_tests PRIVATE
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
add_dependencies(campaign_slurm_command_tests cotransport)
gtest_discover_tests(campaign_slurm_command_tests PROPERTIES LABELS slurm)

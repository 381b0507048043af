# `cotransport campaign slurm` (label `slurm`):
# - slurm_scripts_tests: the batch scripts' text, and bash running them with
#   a stand-in for cotransport;
# - campaign_slurm_command_tests: the command without a cluster (a stand-in
#   sbatch on PATH);
# - campaign_slurm: a real single-node Slurm cluster (scripts/slurm-single-node-cluster.sh)
#   runs a campaign through `campaign slurm --submit`, and its results.csv
#   must equal a local run's bytes. Skipped (77) only where slurmctld is not
#   installed; fails instead where COTRANSPORT_REQUIRE_ALL_TESTS is set.
foreach(suite slurm_scripts campaign_slurm_command)
  add_executable(${suite}_tests ${suite}_test.cpp)
  target_link_libraries(${suite}_tests PRIVATE cotransport_campaign GTest::gtest_main)
  target_compile_definitions(${suite}_tests PRIVATE
    COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
  add_dependencies(${suite}_tests cotransport)
  gtest_discover_tests(${suite}_tests PROPERTIES LABELS slurm)
endforeach()

add_test(NAME campaign_slurm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/campaign_slurm_test.sh
    $<TARGET_FILE:cotransport> ${CMAKE_CURRENT_SOURCE_DIR}/small-plan.json ${CMAKE_CURRENT_BINARY_DIR}/campaign_slurm)
# The script waits at most 120 s for each batch of jobs; here they take seconds.
set_tests_properties(campaign_slurm PROPERTIES LABELS "slurm;cli" SKIP_RETURN_CODE 77 TIMEOUT 300)

# `cotransport campaign slurm` (label `slurm`):
# - slurm_scripts_tests: the batch scripts' text, and bash reading them back;
# - campaign_slurm: a real single-node Slurm cluster (single_node_cluster.sh)
#   runs a campaign through `campaign slurm --submit`, and its results.csv
#   must equal a local run's bytes. Skipped (77) only where slurmctld is not
#   installed; fails instead where COTRANSPORT_REQUIRE_ALL_TESTS is set.
add_executable(slurm_scripts_tests slurm_scripts_test.cpp)
target_link_libraries(slurm_scripts_tests PRIVATE cotransport_campaign GTest::gtest_main)
gtest_discover_tests(slurm_scripts_tests PROPERTIES LABELS slurm)

# Campaigns (docs/campaign-format.md): plans, trials as pure functions of
# (plan, cell, trial), shards on worker threads, the merge into results.csv
# and summary.json, the kept trials' viewer site, and the batch scripts that
# run the shards on a Slurm cluster.
find_package(Threads REQUIRED)
add_library(cotransport_campaign
  plan.cpp
  results.cpp
  trial.cpp
  summary.cpp
  campaign.cpp
  slurm_scripts.cpp
)
target_link_libraries(cotransport_campaign
  PUBLIC cotransport_simulation cotransport_site cotransport_trajectory cotransport_scenario cotransport_common
  PRIVATE Threads::Threads)
cotransport_layer(cotransport_campaign)

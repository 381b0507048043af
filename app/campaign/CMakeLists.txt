# Campaigns: many runs of one scenario over a grid and random draws, and the
# batch scripts that run them on a Slurm cluster.
add_library(cotransport_campaign
  slurm_scripts.cpp
)
target_include_directories(cotransport_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cotransport_campaign PUBLIC cotransport_common)
cotransport_layer(cotransport_campaign)

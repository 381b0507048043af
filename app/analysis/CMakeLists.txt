# What every run measures, whatever its controller: settling, grip loads and
# the grasp, the effects' statistics, and the regression checks against the
# summary's prediction and the scenario's `expect` block.
add_library(cotransport_analysis
  robot_states.cpp
  settling.cpp
  grasp.cpp
  grip_loads.cpp
  measure.cpp
  tracking.cpp
  regression.cpp
)
target_link_libraries(cotransport_analysis PUBLIC cotransport_trajectory cotransport_scenario cotransport_common)
cotransport_layer(cotransport_analysis)

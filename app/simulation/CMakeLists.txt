# The step loop, the only place where robots (controllers/) and the body
# (physics/) meet.
add_library(cotransport_simulation
  robot_sensor.cpp
  robot_actuator.cpp
  robot_stack.cpp
  safety_stage.cpp
  obstacle_record.cpp
  simulate.cpp
)
target_link_libraries(cotransport_simulation
  PUBLIC cotransport_scenario cotransport_trajectory cotransport_controllers
  PRIVATE cotransport_physics)
cotransport_layer(cotransport_simulation)

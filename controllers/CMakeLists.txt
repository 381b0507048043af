# Standard library only: a controller cannot include anything that would show
# it the payload, the physics engine or the rest of the team.
add_library(cotransport_controllers
  controller.cpp
  registry.cpp
  pd_controller.cpp
)
target_include_directories(cotransport_controllers PUBLIC ${PROJECT_SOURCE_DIR})
cotransport_layer(cotransport_controllers)

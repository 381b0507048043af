# Standard library only: a controller cannot include anything that would show
# it the payload, the physics engine or the rest of the team.
add_library(cotransport_controllers
  controller.cpp
  registry.cpp
  pd_controller.cpp
  pd_tracking_controller.cpp
  pd_attitude_controller.cpp
  plugin_controller.cpp
  rotation_error.cpp
)
target_include_directories(cotransport_controllers PUBLIC ${PROJECT_SOURCE_DIR})
# dlopen: in glibc's libc since 2.34, in libdl before.
target_link_libraries(cotransport_controllers PRIVATE ${CMAKE_DL_LIBS})
cotransport_layer(cotransport_controllers)

# The example plug-in (controllers/examples/my-pd), built with the tool into
# build/my-pd/ so that the shipped scenario that names it runs after
# `cmake --build build`; it also builds on its own (docs/controllers.md).
add_subdirectory(examples/my-pd ${PROJECT_BINARY_DIR}/my-pd)

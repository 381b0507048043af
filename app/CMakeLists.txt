# The app's core: scenario → simulation → trajectory, and the trajectory's
# JSON form. Rendering (render/) and the web site export (site/) read only
# the trajectory.
add_library(cotransport_core
  scenario/shapes.cpp
  scenario/mass_properties.cpp
  scenario/obj_mesh.cpp
  scenario/scenario.cpp
  scenario/scenario_file.cpp
  simulation/robot_sensor.cpp
  simulation/robot_actuator.cpp
  simulation/robot_stack.cpp
  simulation/simulate.cpp
  trajectory/trajectory.cpp
  trajectory/theory.cpp
  trajectory/trajectory_json.cpp
  trajectory/regression.cpp
  common/atomic_file.cpp
  common/random.cpp
  common/json_node.cpp
  common/number_text.cpp
  common/rotation.cpp
)
target_include_directories(cotransport_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cotransport_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json cotransport_controllers cotransport_physics)

add_subdirectory(render)
add_subdirectory(site)

add_executable(cotransport
  cli/args.cpp
  cli/main.cpp
  cli/scenario_runs.cpp
  cli/cmd_run.cpp
  cli/cmd_verify.cpp
  cli/cmd_site.cpp
  cli/cmd_render.cpp
  cli/render_args.cpp
)
target_link_libraries(cotransport PRIVATE cotransport_core cotransport_site cotransport_render)
# At the top of the build folder, where the README's commands expect it.
set_target_properties(cotransport PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Scenario files → Scenario (plain data) and exact mass properties. A
# scenario names its controller's gains, so it may use controllers/.
add_library(cotransport_scenario
  shapes.cpp
  mass_properties.cpp
  obj_mesh.cpp
  payload_surface.cpp
  reference.cpp
  scenario.cpp
  scenario_file.cpp
)
target_link_libraries(cotransport_scenario PUBLIC cotransport_common cotransport_controllers)
cotransport_layer(cotransport_scenario)

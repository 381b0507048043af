# What a control law's theory predicts (Eq. 23, V, the linearized decay, the
# steady squeeze, the warnings), behind one interface keyed by controller
# type. It counts over what the analysis measured, so it may use that.
add_library(cotransport_theory
  law_theory.cpp
  pd_theory.cpp
  steady_state.cpp
)
target_link_libraries(cotransport_theory
  PUBLIC cotransport_analysis cotransport_trajectory cotransport_controllers cotransport_common)
cotransport_layer(cotransport_theory)

# What a run produced and its files: the trajectory, its JSON and CSV forms,
# and the video sidecar that the renderer writes and the site reads.
# Everything downstream of the simulation reads only this.
add_library(cotransport_trajectory
  trajectory.cpp
  trajectory_json.cpp
  trajectory_reader.cpp
  trajectory_csv.cpp
  measures.cpp
  video_sidecar.cpp
)
target_link_libraries(cotransport_trajectory PUBLIC cotransport_scenario cotransport_common)
cotransport_layer(cotransport_trajectory)

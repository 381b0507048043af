# The small shared pieces every layer may use: strict JSON reading, atomic
# file output and CSV tables, whole-text numbers, rotation conventions, and
# the worker processes that foreign code runs in.
add_library(cotransport_common
  atomic_file.cpp
  command_heap.cpp
  csv.cpp
  json_node.cpp
  number_text.cpp
  printable.cpp
  progress_bar.cpp
  random.cpp
  run_name.cpp
  rotation.cpp
  worker_pool.cpp
)
target_include_directories(cotransport_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cotransport_common PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
cotransport_layer(cotransport_common)

# An example controller plug-in, built on its own against the one header:
#   cmake -S controllers/examples/my-pd -B build-my-pd && cmake --build build-my-pd
# gives build-my-pd/libmy-pd.so, which a scenario names in controller.library.
cmake_minimum_required(VERSION 3.16)
project(my_pd C)

add_library(my-pd MODULE my_pd.c)
# The header lives two folders up (controllers/); a plug-in kept elsewhere
# copies cotransport_controller.h beside its source instead.
target_include_directories(my-pd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set_target_properties(my-pd PROPERTIES PREFIX "lib" C_STANDARD 99 C_VISIBILITY_PRESET hidden)
target_link_libraries(my-pd PRIVATE m)
# The same arithmetic as the built-in law, operation for operation (no fused
# multiply-adds), so that its frames match "type": "pd" exactly.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(my-pd PRIVATE -ffp-contract=off)
endif()

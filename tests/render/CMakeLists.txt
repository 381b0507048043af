# Render tests: need an EGL display (Mesa's llvmpipe will do) and skip when
# none opens. ffprobe, from FFmpeg, reads the videos back.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
add_executable(render_tests
  frame_schedule_test.cpp
  camera_test.cpp
  scene_mesh_test.cpp
  render_options_test.cpp
  egl_context_test.cpp
  projection_test.cpp
  golden_image_test.cpp
  video_test.cpp
  video_encoder_test.cpp
  plots_test.cpp
  chart_svg_test.cpp
  text_test.cpp
  figure_render_test.cpp
  render_command_test.cpp
  pipeline_test.cpp
  look_test.cpp
  effects_render_test.cpp
  loads_render_test.cpp
  obstacles_render_test.cpp
)
target_link_libraries(render_tests PRIVATE cotransport_render opencv_imgcodecs OpenGL::OpenGL GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  COTRANSPORT_RENDER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COTRANSPORT_BINARY="$<TARGET_FILE:cotransport>")
add_dependencies(render_tests cotransport)
gtest_discover_tests(render_tests PROPERTIES LABELS render)

# Benchmark, not a test: frames per second end to end against the encoder
# alone. See docs/benchmarks.md.
add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE cotransport_render)

# The video benchmark's baseline: the same box team rendered by MuJoCo 2.2
# and encoded by OpenCV. Built only where MuJoCo is installed (Debian's
# libmujoco-dev). Found by hand: Debian's mujocoConfig.cmake names an include
# folder (libqhull_r) that the package does not install, which fails the
# generate step. See docs/benchmarks.md.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  add_executable(bench_mujoco_render ${PROJECT_SOURCE_DIR}/tests/benchmarks/bench_mujoco_render.cpp)
  target_include_directories(bench_mujoco_render PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(bench_mujoco_render PRIVATE ${MUJOCO_LIBRARY} OpenGL::EGL opencv_core opencv_imgproc opencv_videoio)
endif()

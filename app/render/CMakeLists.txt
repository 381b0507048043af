# Headless rendering: trajectory → video, snapshot and plots. Reads only the
# trajectory (app/trajectory), never the simulator. EGL and OpenGL stay in
# here; OpenCV draws the overlay and plots and drives the encoder.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Threads REQUIRED)
# libavformat remuxes the encoder's file so its index comes first; it is
# what OpenCV's FFmpeg backend links anyway.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)

# The video's sidecar (video_sidecar.h): the renderer writes it and the site
# reads it, so it is a library of its own, without the renderer's dependencies.
add_library(cotransport_video_sidecar video_sidecar.cpp)
target_include_directories(cotransport_video_sidecar PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cotransport_video_sidecar PUBLIC cotransport_core)

# One look for the video and the web viewer (app/render/look.h): web/look.json
# is compiled in here and bundled into the viewer by web/build.mjs. Read at
# configure time; editing it reconfigures.
set(look_json ${PROJECT_SOURCE_DIR}/web/look.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${look_json})
file(READ ${look_json} COTRANSPORT_LOOK_JSON)
configure_file(look_json.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/app/render/look_json.h @ONLY)

add_library(cotransport_render
  look.cpp
  egl_context.cpp
  gl_check.cpp
  frame_schedule.cpp
  scene_state.cpp
  camera.cpp
  scene_mesh.cpp
  scene_renderer.cpp
  pixel_readback.cpp
  chart.cpp
  error_history.cpp
  overlay.cpp
  plots.cpp
  stream_remux.cpp
  video_encoder.cpp
  progress_bar.cpp
  frame_pipeline.cpp
  render.cpp
  render_options.cpp
)
target_include_directories(cotransport_render PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(cotransport_render
  PUBLIC cotransport_core cotransport_video_sidecar Eigen3::Eigen opencv_core opencv_imgproc opencv_videoio
  PRIVATE OpenGL::EGL OpenGL::OpenGL opencv_imgcodecs PkgConfig::LIBAV Threads::Threads)

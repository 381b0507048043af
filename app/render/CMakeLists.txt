# Headless rendering: trajectory → video, snapshot and plots. Reads only the
# trajectory layer, never the simulator. EGL and OpenGL stay in here; OpenCV
# draws the overlay and plots and drives the encoder.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Threads REQUIRED)
# Text is drawn with DejaVu Sans through FreeType (text.h), which has the
# glyphs OpenCV's Hershey font lacks ("°", "·", "ρ", "×").
find_package(Freetype REQUIRED)
find_path(DEJAVU_FONT_DIR DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu
          DOC "the folder of DejaVuSans.ttf and DejaVuSans-Bold.ttf (Debian's fonts-dejavu-core)" REQUIRED)
# libavformat remuxes the encoder's file so its index comes first; it is
# what OpenCV's FFmpeg backend links anyway.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)

# What the command line needs of the renderer without loading it: the
# options, and the loader of the render module (render_module.h).
add_library(cotransport_render_client
  render_options.cpp
  render_client.cpp
)
target_link_libraries(cotransport_render_client PUBLIC cotransport_trajectory cotransport_common PRIVATE ${CMAKE_DL_LIBS})
cotransport_layer(cotransport_render_client)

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
  text.cpp
  chart.cpp
  chart_svg.cpp
  error_history.cpp
  effects_overlay.cpp
  loads_overlay.cpp
  obstacles_overlay.cpp
  overlay.cpp
  plots.cpp
  stream_remux.cpp
  video_encoder.cpp
  frame_pipeline.cpp
  render.cpp
)
target_include_directories(cotransport_render PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_property(SOURCE text.cpp APPEND PROPERTY COMPILE_DEFINITIONS COTRANSPORT_FONT_DIR="${DEJAVU_FONT_DIR}")
target_link_libraries(cotransport_render
  PUBLIC cotransport_render_client cotransport_trajectory cotransport_common Eigen3::Eigen
         opencv_core opencv_imgproc opencv_videoio
  PRIVATE OpenGL::EGL OpenGL::OpenGL opencv_imgcodecs PkgConfig::LIBAV Freetype::Freetype Threads::Threads)
cotransport_layer(cotransport_render)

# The module `cotransport` opens to render, beside the executable. Only its
# entry point is exported (--exclude-libs): the layers it holds copies of
# stay its own, and never bind to the executable's.
add_library(cotransport_render_module MODULE render_module.cpp)
target_link_libraries(cotransport_render_module PRIVATE cotransport_render)
target_link_options(cotransport_render_module PRIVATE LINKER:--no-undefined LINKER:--exclude-libs,ALL)
set_target_properties(cotransport_render_module PROPERTIES
  OUTPUT_NAME cotransport-render
  PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The command line. It links every layer but the renderer, which it opens as
# a module only to render (app/render/render_module.h), so that commands
# that draw nothing start without loading EGL, OpenGL, OpenCV or libav.
add_executable(cotransport
  args.cpp
  main.cpp
  scenario_runs.cpp
  cmd_run.cpp
  cmd_verify.cpp
  cmd_site.cpp
  cmd_render.cpp
  cmd_export.cpp
  cmd_campaign.cpp
  cmd_campaign_slurm.cpp
  render_args.cpp
  site_report.cpp
)
target_link_libraries(cotransport PRIVATE
  cotransport_campaign cotransport_simulation cotransport_analysis cotransport_trajectory cotransport_site
  cotransport_render_client cotransport_common)
add_dependencies(cotransport cotransport_render_module)
# At the top of the build folder, where the README's commands expect it.
set_target_properties(cotransport PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(cotransport PRIVATE COTRANSPORT_VERSION="${PROJECT_VERSION}")

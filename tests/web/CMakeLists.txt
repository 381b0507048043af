# Tests of the web viewer and the site export (label `web`).
# - web_viewer_units: the viewer's pure modules and the test server, in Node.js.
# - web_viewer_browser: the site of real runs in Debian's headless Chromium,
#   driven by playwright-core from web/node_modules; skipped (exit 77) only
#   when no Chromium is installed.
# - web_viewer_effects_browser: robot effects in the viewer, on two shipped
#   Astrobee runs; skipped as web_viewer_browser is.
# - web_viewer_loads_browser: gripper loads in the viewer, on a short copy of
#   paper-2 and the same run without its load keys; skipped as web_viewer_browser is.
# - web_viewer_obstacles_browser: obstacles, contacts, the clearance plot and a
#   moving target in the viewer, on fixture runs; skipped as web_viewer_browser is.
# - web_viewer_teams_browser: large teams: envelope plots beyond 12 robots,
#   1000 robots drawn instanced, compared runs labelled by short name, on
#   fixture runs; skipped as web_viewer_browser is.
# - web_plot_units: what the viewer's plots draw of a long run (plot_envelope.js),
#   on CPU-backed canvases (cpu_canvas.js), and a large team's envelope
#   across robots (robot_envelope.js).
# - web_index_links: the index page's links stay inside the site's folder.
# - web_report_units: the campaign report's data (summary, results, curves).
# - site_tests: the site export in C++, with the schedules of its videos, and
#   the campaign report's files.
# - web_campaign_report_browser: the campaign report page on fixture
#   campaigns, and a kept trial opening in the viewer; skipped as
#   web_viewer_browser is.
add_test(NAME web_viewer_units
  COMMAND ${COTRANSPORT_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/trajectory.test.mjs)
add_test(NAME web_viewer_browser
  COMMAND ${COTRANSPORT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer.test.mjs)
add_test(NAME web_viewer_effects_browser
  COMMAND ${COTRANSPORT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_effects.test.mjs)
add_test(NAME web_viewer_loads_browser
  COMMAND ${COTRANSPORT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_loads.test.mjs)
add_test(NAME web_viewer_obstacles_browser
  COMMAND ${COTRANSPORT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_obstacles.test.mjs)
add_test(NAME web_viewer_teams_browser
  COMMAND ${COTRANSPORT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer_teams.test.mjs)
add_test(NAME web_plot_units
  COMMAND ${COTRANSPORT_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/plot_envelope.test.mjs ${CMAKE_CURRENT_SOURCE_DIR}/cpu_canvas.test.mjs
    ${CMAKE_CURRENT_SOURCE_DIR}/robot_envelope.test.mjs ${CMAKE_CURRENT_SOURCE_DIR}/renderer.test.mjs)
add_test(NAME web_index_links
  COMMAND ${COTRANSPORT_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/index_links.test.mjs)
add_test(NAME web_report_units
  COMMAND ${COTRANSPORT_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/report_data.test.mjs)
set_tests_properties(web_viewer_units web_plot_units web_index_links web_report_units PROPERTIES LABELS web TIMEOUT 60)
set_tests_properties(web_viewer_browser web_viewer_effects_browser web_viewer_loads_browser web_viewer_obstacles_browser
  web_viewer_teams_browser PROPERTIES
  LABELS web
  TIMEOUT 600
  SKIP_RETURN_CODE 77
  ENVIRONMENT "COTRANSPORT_BINARY=$<TARGET_FILE:cotransport>")

add_executable(site_tests site_test.cpp campaign_report_test.cpp)
target_link_libraries(site_tests PRIVATE cotransport_site cotransport_simulation GTest::gtest_main)
target_compile_definitions(site_tests PRIVATE COTRANSPORT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(site_tests PROPERTIES LABELS web)

# Writes the report into fixture campaign folders, as a campaign's merge does.
add_executable(write_campaign_report write_campaign_report.cpp)
target_link_libraries(write_campaign_report PRIVATE cotransport_site)
add_test(NAME web_campaign_report_browser
  COMMAND ${COTRANSPORT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign_report.test.mjs)
set_tests_properties(web_campaign_report_browser PROPERTIES
  LABELS web
  TIMEOUT 300
  SKIP_RETURN_CODE 77
  ENVIRONMENT "COTRANSPORT_BINARY=$<TARGET_FILE:cotransport>;COTRANSPORT_REPORT_WRITER=$<TARGET_FILE:write_campaign_report>")

# Needs the renderer too (Mesa's EGL here): the browser plays a video the binary made.
add_test(NAME web_video_playback
  COMMAND ${COTRANSPORT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/video_playback.test.mjs)
set_tests_properties(web_video_playback PROPERTIES
  LABELS "web;render"
  TIMEOUT 300
  SKIP_RETURN_CODE 77
  ENVIRONMENT "COTRANSPORT_BINARY=$<TARGET_FILE:cotransport>")

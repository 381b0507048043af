# The web site export (docs/web-viewer.md): the run list, the packed runs the
# viewer loads, standalone pages, and the viewer itself compiled in from web/;
# and a campaign's report page (docs/campaign-format.md#report).
# web/build.mjs bundles the viewer with three.js and uPlot from web/node_modules,
# so the build needs Node.js and `npm ci --prefix web` first.
find_program(COTRANSPORT_NODE node REQUIRED)

set(web_dir ${PROJECT_SOURCE_DIR}/web)
set(embedded_viewer_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_viewer_files.cpp)
# Every module the bundles import: a hand-kept list missed effects.js and
# loads.js, so editing only those left the embedded viewer stale.
file(GLOB web_sources CONFIGURE_DEPENDS ${web_dir}/src/*.js)
add_custom_command(
  OUTPUT ${embedded_viewer_cpp}
  COMMAND ${COTRANSPORT_NODE} ${web_dir}/build.mjs --cpp ${embedded_viewer_cpp}
  DEPENDS
    ${web_dir}/build.mjs
    ${web_dir}/package-lock.json
    ${web_dir}/index.html
    ${web_dir}/viewer.html
    ${web_dir}/report.html
    ${web_dir}/style.css
    ${web_sources}
    ${web_dir}/look.json
  COMMENT "Bundling the web viewer (web/build.mjs)"
  VERBATIM)
# The generated file holds the viewer as long string literals, past the
# length ISO C++ promises to support (GCC and Clang take them).
set_source_files_properties(${embedded_viewer_cpp} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)

add_library(cotransport_site
  site.cpp
  packed_trajectory.cpp
  campaign_report.cpp
  ${embedded_viewer_cpp}
)
target_link_libraries(cotransport_site PUBLIC cotransport_trajectory cotransport_common)
cotransport_layer(cotransport_site)

# CTest: the render and site layers link no Bullet, physics or simulation,
# nor the run's analysis or its law's theory (they read a trajectory and
# draw or list what its summary holds); the analysis and the theory link no
# Bullet, physics or simulation (they work from the recorded frames).
# Reads the link closures CMake wrote at configure time
# (cmake/layers.cmake: LINKS_DIR/<layer>.txt), and the NEEDED entries of the
# render module as built (RENDER_MODULE), so that it fails whether someone
# adds such a library to a layer's CMakeLists.txt or links it another way.
#   cmake -DLINKS_DIR=... -DRENDER_MODULE=... -DREADELF=... -P check_layer_links.cmake
set(below_simulation "[Bb]ullet|cotransport_physics|cotransport_simulation")
set(readers "${below_simulation}|cotransport_analysis|cotransport_theory")
set(failures "")
foreach(rule
    "cotransport_render=${readers}"
    "cotransport_render_client=${readers}"
    "cotransport_site=${readers}"
    "cotransport_analysis=${below_simulation}"
    "cotransport_theory=${below_simulation}")
  string(REGEX REPLACE "=.*" "" layer "${rule}")
  string(REGEX REPLACE "^[^=]*=" "" forbidden "${rule}")
  set(file ${LINKS_DIR}/${layer}.txt)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "${file} is missing: is ${layer} still declared with cotransport_layer()?")
  endif()
  file(STRINGS ${file} links)
  foreach(link IN LISTS links)
    if(link MATCHES "${forbidden}")
      list(APPEND failures "${layer} links ${link}")
    endif()
  endforeach()
endforeach()
execute_process(COMMAND ${READELF} -d ${RENDER_MODULE} OUTPUT_VARIABLE dynamic RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${READELF} -d ${RENDER_MODULE} failed")
endif()
string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*" needed "${dynamic}")
if(NOT needed)
  message(FATAL_ERROR "${RENDER_MODULE} lists no NEEDED libraries: the check would pass for nothing")
endif()
foreach(entry IN LISTS needed)
  if(entry MATCHES "[Bb]ullet")
    list(APPEND failures "${RENDER_MODULE} needs ${entry}")
  endif()
endforeach()
if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "layers link what they may not use:\n  ${text}")
endif()
message(STATUS "render and site link no Bullet, physics, simulation, analysis or theory; analysis and theory no Bullet, physics or simulation")

# Builds controllers/examples/my-pd on its own, as docs/controllers.md says,
# then runs SCENARIO with "type": "pd" and with the plug-in: the frames
# must be the same bytes, but for the lyapunov column, which is the PD
# theory's V and so null for a plug-in (a law without a theory). Arguments: CMAKE_COMMAND_TO_USE, SOURCE, BUILD,
# COTRANSPORT, SCENARIO.
file(REMOVE_RECURSE "${BUILD}")
execute_process(COMMAND "${CMAKE_COMMAND_TO_USE}" -S "${SOURCE}" -B "${BUILD}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the example plug-in failed: ${rc}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND_TO_USE}" --build "${BUILD}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the example plug-in failed: ${rc}")
endif()
if(NOT EXISTS "${BUILD}/libmy-pd.so")
  message(FATAL_ERROR "the build made no ${BUILD}/libmy-pd.so")
endif()

file(READ "${SCENARIO}" pd_text)
string(REPLACE "\"controller\": {\"type\": \"pd\", \"kp\": 0.5, \"kd\": 5.0}"
       "\"controller\": {\"type\": \"plugin\", \"library\": \"libmy-pd.so\", \"params\": {\"kp\": 0.5, \"kd\": 5.0}}"
       plugin_text "${pd_text}")
if(plugin_text STREQUAL pd_text)
  message(FATAL_ERROR "${SCENARIO} has not the controller line this test replaces")
endif()
# The library path is relative to the scenario file: write it beside the library.
file(WRITE "${BUILD}/with-plugin.json" "${plugin_text}")

foreach(kind pd plugin)
  if(kind STREQUAL "pd")
    set(file "${SCENARIO}")
  else()
    set(file "${BUILD}/with-plugin.json")
  endif()
  execute_process(COMMAND "${COTRANSPORT}" run "${file}" --no-video --out "${BUILD}/out-${kind}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "cotransport run with ${kind} exited ${rc}:\n${out}\n${err}")
  endif()
  file(READ "${BUILD}/out-${kind}/my-pd-box.trajectory.json" text)
  string(JSON frames GET "${text}" frames)
  string(JSON frames_${kind} REMOVE "${frames}" lyapunov)
endforeach()
if(NOT frames_pd STREQUAL frames_plugin)
  message(FATAL_ERROR "the plug-in's frames differ from those of \"type\": \"pd\"")
endif()
message(STATUS "my-pd built from its folder and gave the frames of \"pd\"")

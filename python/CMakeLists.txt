# The Python module (docs/python.md): the same libraries the command line
# links, behind a pybind11 binding, built into build/python/cotransport so that
# `PYTHONPATH=build/python python3 -c "import cotransport"` works, and
# installed where Debian's python3 finds it. Without pybind11 (Debian's
# pybind11-dev) the rest of the tool still builds, and the Python tests
# skip (or fail under COTRANSPORT_REQUIRE_ALL_TESTS).
# Debian's python3 (which has python3-numpy and python3-pandas), not the
# first python3 on the PATH (a pyenv shim, say), unless one is named.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "cotransport Python module: not built (needs python3-dev and pybind11-dev)")
  set(COTRANSPORT_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(COTRANSPORT_PYTHON_MODULE ON PARENT_SCOPE)
set(COTRANSPORT_PYTHON ${Python3_EXECUTABLE} PARENT_SCOPE)

set(package_dir ${PROJECT_BINARY_DIR}/python/cotransport)
# NO_EXTRAS: no link-time optimisation, so the module's engine is compiled
# exactly as the command line's (the same frames, bit for bit).
pybind11_add_module(cotransport_python MODULE NO_EXTRAS
  src/module.cpp
  src/python_law.cpp
  src/run_arrays.cpp
)
target_link_libraries(cotransport_python PRIVATE
  cotransport_campaign cotransport_simulation cotransport_site cotransport_trajectory cotransport_scenario
  cotransport_common)
target_compile_definitions(cotransport_python PRIVATE COTRANSPORT_VERSION="${PROJECT_VERSION}")
set_target_properties(cotransport_python PROPERTIES OUTPUT_NAME _engine LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The package's Python files, copied beside the module (CMake copies again
# when one changes).
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cotransport/*.py)
foreach(source ${package_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${package_dir}/${name} COPYONLY)
endforeach()

# /usr/local/lib/python3.X/dist-packages under the default prefix: a folder
# Debian's python3 has on its path.
set(COTRANSPORT_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
  CACHE STRING "Where `cmake --install` puts the cotransport package, under the prefix")
install(TARGETS cotransport_python LIBRARY DESTINATION ${COTRANSPORT_PYTHON_INSTALL_DIR}/cotransport)
install(FILES ${package_sources} DESTINATION ${COTRANSPORT_PYTHON_INSTALL_DIR}/cotransport)

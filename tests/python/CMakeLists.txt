# The Python module (label `python`, docs/python.md):
# - python_api: the API against the command line's own outputs (unittest);
# - python_notebook: python/examples/quickstart.ipynb executed end to end.
# Both skip (exit 77), or fail under COTRANSPORT_REQUIRE_ALL_TESTS, where the
# module was not built or numpy, pandas, matplotlib or nbconvert are missing.
set(module_dir ${PROJECT_BINARY_DIR}/python)
if(NOT COTRANSPORT_PYTHON_MODULE)
  set(module_dir "")
endif()
set(python ${COTRANSPORT_PYTHON})
if(NOT python)
  set(python python3)
endif()
add_test(NAME python_api
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_python_test.sh api "${module_dir}" ${python}
    ${CMAKE_CURRENT_SOURCE_DIR}/test_cotransport.py)
add_test(NAME python_notebook
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_python_test.sh notebook "${module_dir}" ${python}
    ${PROJECT_SOURCE_DIR}/python/examples/quickstart.ipynb)
set_tests_properties(python_api python_notebook PROPERTIES
  LABELS python
  TIMEOUT 600
  SKIP_RETURN_CODE 77
  ENVIRONMENT "COTRANSPORT_SOURCE_DIR=${PROJECT_SOURCE_DIR};COTRANSPORT_BINARY=$<TARGET_FILE:cotransport>")

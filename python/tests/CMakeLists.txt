# SPDX-License-Identifier: BSD-3-Clause
# pytest files, each a ctest test run by the interpreter the module is built for.
add_executable(octoray_tree_oracle tree_oracle.cpp)
target_link_libraries(octoray_tree_oracle PRIVATE octoray::octoray)

set(octoray_python_test_env
  PYTHONPATH=$<TARGET_FILE_DIR:octoray_python>
  OCTORAY_TEST_DATA=${PROJECT_SOURCE_DIR}/tests/data
  OCTORAY_TREE_ORACLE=$<TARGET_FILE:octoray_tree_oracle>)
if(OCTORAY_BUILD_APPS)
  list(APPEND octoray_python_test_env OCTORAY_CLI=$<TARGET_FILE:octoray_cli>)
endif()

foreach(name test_mapper test_tree test_scans test_mls test_docstrings test_npy)
  add_test(NAME python_${name}
    COMMAND ${CMAKE_COMMAND} -E env ${octoray_python_test_env}
            ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py)
  set_tests_properties(python_${name} PROPERTIES TIMEOUT 300 LABELS python)
endforeach()

# The example docs/python.md shows runs as it is written there.
add_test(NAME python_example
  COMMAND ${CMAKE_COMMAND} -E env ${octoray_python_test_env}
          ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/python/examples/map_ouster.py ${CMAKE_CURRENT_BINARY_DIR}/example)
set_tests_properties(python_example PROPERTIES TIMEOUT 300 LABELS python)

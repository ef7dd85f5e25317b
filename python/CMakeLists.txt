# SPDX-License-Identifier: BSD-3-Clause
# The `octoray` Python module: the library linked in statically, numpy arrays in and out.
pybind11_add_module(octoray_python MODULE
  src/module.cpp src/arrays.cpp src/leaf_columns.cpp src/mapper_bindings.cpp src/tree_bindings.cpp
  src/scan_bindings.cpp src/mls_bindings.cpp src/elevation_bindings.cpp)
# Built as build/python/octoray.cpython-*.so: PYTHONPATH=build/python imports it.
set_target_properties(octoray_python PROPERTIES OUTPUT_NAME octoray
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(octoray_python PRIVATE octoray::octoray TBB::tbb)
target_compile_options(octoray_python PRIVATE -ffp-contract=off -Wall -Wextra)

# Default: the chosen interpreter's own site-packages, relative to the install prefix when
# it lies under it (/usr/bin/python3 and the default prefix /usr/local:
# lib/python3.X/dist-packages, which Debian's python3 searches), else absolute (a venv's
# site-packages when Python_EXECUTABLE is the venv's python).
set(OCTORAY_PYTHON_INSTALL_DIR "" CACHE PATH
    "Folder `cmake --install` puts the Python module in (empty: the interpreter's site-packages)")
set(octoray_python_install_dir "${OCTORAY_PYTHON_INSTALL_DIR}")
if(NOT octoray_python_install_dir)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE octoray_python_install_dir OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
  cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${octoray_python_install_dir}" NORMALIZE under_prefix)
  if(under_prefix)
    cmake_path(RELATIVE_PATH octoray_python_install_dir BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}")
  endif()
endif()
message(STATUS "octoray Python module installs into ${octoray_python_install_dir}")
install(TARGETS octoray_python LIBRARY DESTINATION ${octoray_python_install_dir} COMPONENT python)

if(OCTORAY_BUILD_TESTS)
  add_subdirectory(tests)
endif()

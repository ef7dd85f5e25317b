# SPDX-License-Identifier: BSD-3-Clause
# The `octoray` Python module: the library linked in statically, numpy arrays in and out.
pybind11_add_module(octoray_python MODULE
  src/module.cpp src/arrays.cpp src/leaf_columns.cpp src/mapper_bindings.cpp src/tree_bindings.cpp
  src/scan_bindings.cpp src/mls_bindings.cpp)
# Built as build/python/octoray.cpython-*.so: PYTHONPATH=build/python imports it.
set_target_properties(octoray_python PROPERTIES OUTPUT_NAME octoray
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(octoray_python PRIVATE octoray::octoray TBB::tbb)
target_compile_options(octoray_python PRIVATE -ffp-contract=off -Wall -Wextra)

# Default: the chosen interpreter's own site-packages (a venv's when Python_EXECUTABLE is
# the venv's python; /usr/local/lib/python3.X/dist-packages for Debian's /usr/bin/python3).
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE octoray_python_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
set(OCTORAY_PYTHON_INSTALL_DIR "${octoray_python_platlib}" CACHE PATH
    "Folder `cmake --install` puts the Python module in (absolute, or relative to the prefix)")
install(TARGETS octoray_python LIBRARY DESTINATION ${OCTORAY_PYTHON_INSTALL_DIR} COMPONENT python)

if(OCTORAY_BUILD_TESTS)
  add_subdirectory(tests)
endif()

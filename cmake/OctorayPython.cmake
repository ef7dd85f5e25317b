# SPDX-License-Identifier: BSD-3-Clause
# The Python module needs an interpreter with its headers and pybind11 (Debian: python3-dev,
# pybind11-dev); OCTORAY_BUILD_PYTHON defaults to ON when both are found.
#
# Debian's /usr/bin/python3 is preferred over any other python3 first on PATH (pyenv,
# conda): python3-numpy and python3-pytest are installed for it, and the module only
# loads into the interpreter it was built for. -DPython_EXECUTABLE=... picks another one
# (e.g. a venv's python, whose site-packages then receives `cmake --install`).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python module is built for")
endif()
find_package(Python 3.8 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  set(PYBIND11_FINDPYTHON ON)  # pybind11 takes the Python found above
  find_package(pybind11 2.6 CONFIG QUIET)
endif()

set(octoray_python_default OFF)
if(Python_FOUND AND pybind11_FOUND AND NOT OCTORAY_SANITIZE)
  set(octoray_python_default ON)  # a sanitized module would not load into python
endif()
option(OCTORAY_BUILD_PYTHON "Build the Python module (needs pybind11 and the Python headers)"
       ${octoray_python_default})
if(OCTORAY_BUILD_PYTHON AND NOT (Python_FOUND AND pybind11_FOUND))
  message(FATAL_ERROR "OCTORAY_BUILD_PYTHON needs Python ${Python_EXECUTABLE} with its headers "
                      "and pybind11 (Debian: apt-get install python3-dev pybind11-dev)")
endif()
if(OCTORAY_BUILD_PYTHON)
  message(STATUS "octoray Python module for ${Python_EXECUTABLE} (${Python_VERSION})")
endif()

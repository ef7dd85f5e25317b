# SPDX-License-Identifier: BSD-3-Clause
# `octoray simulate` and `octoray bench` end to end: exit codes, the table, the JSON, and
# scripts/plot_bench.py's PNGs when matplotlib is installed. Run by ctest with -P.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(ouster ${SOURCE_DIR}/tests/data/ouster-os1-128/scans.graph)

function(run expected_code)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL expected_code)
    message(FATAL_ERROR "${ARGN}\nexited ${code}, expected ${expected_code}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

run(0 ${OCTORAY} bench ${ouster} --resolution 0.4 --max-range 20 --backends serial,tbb --threads 1,2 --repeat 1
    --json ${WORK_DIR}/ouster.json)
foreach(row "octomap  serial" "octoray  serial" "octoray  tbb       1" "octoray  tbb       2")
  if(NOT out MATCHES "${row}")
    message(FATAL_ERROR "no row '${row}' in:\n${out}")
  endif()
endforeach()
file(READ ${WORK_DIR}/ouster.json json)
string(JSON rows LENGTH "${json}" rows)
if(NOT rows EQUAL 4)
  message(FATAL_ERROR "expected 4 rows in the JSON, got ${rows}")
endif()

# Bad input is one line and exit 2, before any measuring.
run(2 ${OCTORAY} bench ${WORK_DIR}/missing.graph --repeat 1)
if(NOT err MATCHES "^octoray: .*missing.graph")
  message(FATAL_ERROR "unexpected error text: ${err}")
endif()
run(2 ${OCTORAY} simulate --world ${WORK_DIR}/missing.bt -o ${WORK_DIR}/x.graph)
run(2 ${OCTORAY} simulate --world ${ouster} -o ${WORK_DIR}/x.graph)

# The first python3 with matplotlib: the one on PATH (maybe a pyenv shim) or the system's.
find_program(PATH_PYTHON3 python3)
set(plotting_python "")
foreach(candidate ${PATH_PYTHON3} /usr/bin/python3)
  if(NOT plotting_python AND EXISTS ${candidate})
    execute_process(COMMAND ${candidate} -c "import matplotlib" RESULT_VARIABLE no_matplotlib
                    OUTPUT_QUIET ERROR_QUIET)
    if(NOT no_matplotlib)
      set(plotting_python ${candidate})
    endif()
  endif()
endforeach()
if(NOT plotting_python)
  message(STATUS "no python3 with matplotlib: plot_bench.py not tested")
  return()
endif()
run(0 ${plotting_python} ${SOURCE_DIR}/scripts/plot_bench.py ${WORK_DIR}/ouster.json -o ${WORK_DIR}/ouster)
foreach(png ouster_throughput.png ouster_stages.png)
  if(NOT EXISTS ${WORK_DIR}/${png})
    message(FATAL_ERROR "plot_bench.py wrote no ${png}")
  endif()
endforeach()

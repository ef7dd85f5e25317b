# SPDX-License-Identifier: BSD-3-Clause
# ctest script: install octoray from BUILD_DIR into a fresh prefix under WORK_DIR, then
# configure, build and run the consumer project against that prefix only.
# Inputs: BUILD_DIR, CONSUMER_DIR, WORK_DIR, GENERATOR, GRAPH (scans for the OctoMap program).
cmake_minimum_required(VERSION 3.22)

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}):\n${output}")
  endif()
  message(STATUS "${what}: ok")
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
run_step("install" "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}")
run_step("configure consumer" "${CMAKE_COMMAND}" -S "${CONSUMER_DIR}" -B "${WORK_DIR}/build" -G "${GENERATOR}"
         -DCMAKE_BUILD_TYPE=Release "-DCMAKE_PREFIX_PATH=${prefix}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
run_step("build consumer" "${CMAKE_COMMAND}" --build "${WORK_DIR}/build")
run_step("run consumer" "${WORK_DIR}/build/octoray_consumer" "${WORK_DIR}/consumer.bt")
if(NOT EXISTS "${WORK_DIR}/consumer.bt")
  message(FATAL_ERROR "the consumer wrote no ${WORK_DIR}/consumer.bt")
endif()
run_step("run the OctoMap program" "${WORK_DIR}/build/octomap_program" "${GRAPH}" "${WORK_DIR}/octomap.ot")
run_step("run it accelerated" "${WORK_DIR}/build/octomap_program_accelerated" "${GRAPH}" "${WORK_DIR}/accelerated.ot")
run_step("compare their .ot files" "${CMAKE_COMMAND}" -E compare_files "${WORK_DIR}/octomap.ot" "${WORK_DIR}/accelerated.ot")
file(REMOVE_RECURSE "${WORK_DIR}")

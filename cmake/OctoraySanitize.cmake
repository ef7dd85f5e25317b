# SPDX-License-Identifier: BSD-3-Clause
# OCTORAY_SANITIZE: AddressSanitizer + UndefinedBehaviorSanitizer on every target this
# project defines, set as target options (never CMAKE_CXX_FLAGS), so imported targets and
# an including project keep their flags. Any UB report aborts the test that hit it.
set(OCTORAY_SANITIZE_FLAGS
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
if(OCTORAY_BUILD_FUZZERS)
  # Coverage feedback for libFuzzer in the library too; fuzz/ links libFuzzer's main.
  list(APPEND OCTORAY_SANITIZE_FLAGS -fsanitize=fuzzer-no-link)
endif()

# Applies the sanitizer flags to every built target defined under `directory`.
function(octoray_sanitize_targets directory)
  get_property(targets DIRECTORY ${directory} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY)$")
      target_compile_options(${target} PRIVATE ${OCTORAY_SANITIZE_FLAGS})
      target_link_options(${target} PRIVATE ${OCTORAY_SANITIZE_FLAGS})
    endif()
  endforeach()
  get_property(subdirectories DIRECTORY ${directory} PROPERTY SUBDIRECTORIES)
  foreach(subdirectory IN LISTS subdirectories)
    octoray_sanitize_targets(${subdirectory})
  endforeach()
endfunction()

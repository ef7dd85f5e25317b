# SPDX-License-Identifier: BSD-3-Clause
# The Vulkan backend: SPIR-V compiled from shaders/*.comp at build time into headers in
# the build tree (never at run time, never checked in).
find_package(Vulkan REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

set(OCTORAY_SHADER_DIR ${PROJECT_SOURCE_DIR}/shaders)
set(OCTORAY_SPIRV_DIR ${PROJECT_BINARY_DIR}/generated/spirv)
file(GLOB OCTORAY_SHADER_INCLUDES CONFIGURE_DEPENDS ${OCTORAY_SHADER_DIR}/common/*)
set(spirv_headers)
foreach(shader traverse compact cast_rays)
  set(header ${OCTORAY_SPIRV_DIR}/${shader}_spv.h)
  add_custom_command(OUTPUT ${header}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${OCTORAY_SPIRV_DIR}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -I${OCTORAY_SHADER_DIR}
            --vn ${shader}_spv -o ${header} ${OCTORAY_SHADER_DIR}/${shader}.comp
    DEPENDS ${OCTORAY_SHADER_DIR}/${shader}.comp ${OCTORAY_SHADER_INCLUDES}
    COMMENT "glslangValidator ${shader}.comp"
    VERBATIM)
  list(APPEND spirv_headers ${header})
endforeach()
add_custom_target(octoray_spirv DEPENDS ${spirv_headers})
# Where the generated headers and shaders/common live, for the library and its tests.
set(OCTORAY_SPIRV_INCLUDE_DIRS ${OCTORAY_SPIRV_DIR} ${OCTORAY_SHADER_DIR} CACHE INTERNAL "")

add_dependencies(octoray octoray_spirv)
target_include_directories(octoray PRIVATE ${OCTORAY_SPIRV_INCLUDE_DIRS})
target_compile_definitions(octoray PRIVATE OCTORAY_HAVE_VULKAN)
target_link_libraries(octoray PRIVATE Vulkan::Vulkan)
set(vulkan_sources
  buffer.cpp
  command_stream.cpp
  compute_pipeline.cpp
  device.cpp
  error.cpp
  instance.cpp
  physical_device.cpp
  vulkan_backend.cpp
  vulkan_ray_caster.cpp
  vulkan_stage.cpp)
# Vulkan structs are initialised as `T info{sType}`, the rest zeroed on purpose.
set_source_files_properties(${vulkan_sources} TARGET_DIRECTORY octoray PROPERTIES COMPILE_OPTIONS -Wno-missing-field-initializers)
target_sources(octoray PRIVATE ${vulkan_sources})

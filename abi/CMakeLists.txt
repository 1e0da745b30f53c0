# The host-kernel ABI: a header-only library, and the GLSL view generated from it.
add_library(slvk_abi INTERFACE)
target_include_directories(slvk_abi INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(slvk_abi_glsl gen_glsl.cpp)
target_link_libraries(slvk_abi_glsl PRIVATE slvk_abi)
set(SLVK_ABI_GLSL ${CMAKE_CURRENT_BINARY_DIR}/abi.glsl CACHE INTERNAL "generated GLSL ABI")
add_custom_command(
  OUTPUT ${SLVK_ABI_GLSL}
  COMMAND slvk_abi_glsl ${SLVK_ABI_GLSL}
  DEPENDS slvk_abi_glsl ${CMAKE_CURRENT_SOURCE_DIR}/slvk_abi.h
  COMMENT "Generating the GLSL view of the ABI")
add_custom_target(slvk_abi_glsl_file DEPENDS ${SLVK_ABI_GLSL})

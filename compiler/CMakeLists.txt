set(PRELUDE_CPP ${CMAKE_CURRENT_BINARY_DIR}/prelude_sources.cpp)
add_custom_command(
  OUTPUT ${PRELUDE_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/glsl_prelude -DGENDIR=${PROJECT_BINARY_DIR}/abi -DOUT=${PRELUDE_CPP}
          -DHEADER=prelude_sources.h -DNAMESPACE=slc::prelude
          "-DITEMS=glsl=prelude.glsl\;stdlibSl=stdlib.sl\;hideKernel=hide.comp\;filterKernel=filter.comp\;resolveKernel=resolve.comp\;cullKernel=cull.comp\;tileDepthKernel=tile_depth.comp\;abiGlsl=abi.glsl"
          -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${PROJECT_SOURCE_DIR}/glsl_prelude/prelude.glsl
          ${PROJECT_SOURCE_DIR}/glsl_prelude/stdlib.sl ${PROJECT_SOURCE_DIR}/glsl_prelude/hide.comp
          ${PROJECT_SOURCE_DIR}/glsl_prelude/filter.comp ${PROJECT_SOURCE_DIR}/glsl_prelude/resolve.comp ${PROJECT_SOURCE_DIR}/glsl_prelude/cull.comp ${PROJECT_SOURCE_DIR}/glsl_prelude/tile_depth.comp
          ${PROJECT_SOURCE_DIR}/glsl_prelude/sample_pattern.glsl ${PROJECT_SOURCE_DIR}/glsl_prelude/sample_keys.glsl
          ${PROJECT_SOURCE_DIR}/glsl_prelude/noise.glsl ${PROJECT_SOURCE_DIR}/glsl_prelude/color.glsl
          ${PROJECT_SOURCE_DIR}/glsl_prelude/derivs.glsl ${PROJECT_SOURCE_DIR}/glsl_prelude/hash.glsl
          ${PROJECT_SOURCE_DIR}/glsl_prelude/maps.glsl
          ${PROJECT_SOURCE_DIR}/cmake/embed.cmake ${SLVK_ABI_GLSL}
  COMMENT "Embedding glsl_prelude")

add_library(slc STATIC
  source.cpp ast_print.cpp lexer.cpp preprocessor.cpp parser.cpp types.cpp globals.cpp builtins.cpp
  string_table.cpp sema.cpp symtab.cpp check_decl.cpp check_stmt.cpp check_expr.cpp
  check_call.cpp check_maps.cpp varying.cpp hoist.cpp fold.cpp split.cpp glsl_emit.cpp emit_program.cpp emit_stmt.cpp emit_masked.cpp
  emit_illuminance.cpp emit_expr.cpp emit_call.cpp emit_maps.cpp string_format.cpp compiler.cpp spirv.cpp spirv_cache.cpp shader_info.cpp ${PRELUDE_CPP})
# The runtime sees the compiler through these headers alone (no syntax tree): they are
# linked into build/compiler/public/. The compiler's tests and the tools that need its
# internals (sl2spv's optimiser figures) link slc_internals.
set(SLC_PUBLIC_HEADERS compiler.h glsl_emit.h shader_interface.h types.h string_table.h globals.h
  prelude_sources.h spirv_cache.h)
set(SLC_PUBLIC_DIR ${CMAKE_CURRENT_BINARY_DIR}/public)
file(MAKE_DIRECTORY ${SLC_PUBLIC_DIR})
foreach(h ${SLC_PUBLIC_HEADERS})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${h} ${SLC_PUBLIC_DIR}/${h} SYMBOLIC)
endforeach()
target_include_directories(slc PUBLIC ${SLC_PUBLIC_DIR} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_library(slc_internals INTERFACE)
target_include_directories(slc_internals INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slc_internals INTERFACE slc)
target_link_libraries(slc PUBLIC slvk_abi glslang::glslang glslang::SPIRV
  glslang::glslang-default-resource-limits SPIRV-Tools-static)
add_dependencies(slc slvk_abi_glsl_file)

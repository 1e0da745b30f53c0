add_library(slvk_runtime STATIC
  vk/context.cpp
  geom/surface.cpp geom/dicer.cpp geom/triangulate.cpp
  shade/shader_library.cpp shade/instance_record.cpp shade/instance_init.cpp shade/kernel_runner.cpp
  shade/print_buffer.cpp
  render/params.cpp render/scene.cpp render/renderer.cpp render/hider.cpp render/primvars.cpp render/demo_scene.cpp
  image/write_image.cpp
  ri/rib_reader.cpp ri/ri_api.cpp
  scene/teapot_data.cpp)
target_include_directories(slvk_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(slvk_runtime PRIVATE
  SLVK_BUILTIN_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
target_link_libraries(slvk_runtime PUBLIC slc Vulkan::Vulkan ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY} Threads::Threads ZLIB::ZLIB)

# The renderer, one static library per layer, lowest first. A layer sees its own folder
# and the folders of the layers it links (include folders travel with PUBLIC links), so
# an include of a layer above it fails to build. Each layer's folder is exposed through
# build/runtime/layers/<layer>/, which holds only a link to runtime/<layer>.
function(slvk_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPS" ${ARGN})
  set(inc ${CMAKE_CURRENT_BINARY_DIR}/layers/${name})
  file(MAKE_DIRECTORY ${inc})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${name} ${inc}/${name} SYMBOLIC)
  add_library(slvk_${name} STATIC ${L_SOURCES})
  target_include_directories(slvk_${name} PUBLIC ${inc})
  target_link_libraries(slvk_${name} PUBLIC ${L_DEPS})
endfunction()

# Name-value parameter lists and declarations: what every front end and layer shares.
slvk_layer(core SOURCES core/params.cpp core/declarations.cpp core/memory.cpp)
# The Vulkan device, buffers and compute pipelines.
slvk_layer(vk SOURCES vk/context.cpp vk/device_timer.cpp DEPS slvk_core Vulkan::Vulkan)
# Surfaces, splitting, dicing into grid planes, primitive variables.
slvk_layer(geom SOURCES geom/surface.cpp geom/curves.cpp geom/particles.cpp geom/dicer.cpp geom/triangulate.cpp geom/primvars.cpp
  geom/subdivision.cpp geom/blobby.cpp geom/nurbs.cpp geom/motion_blend.cpp geom/trim.cpp
  DEPS slvk_core slvk_abi)
# Shaders on the device: the library of compiled shaders, instance records and their
# initialisation, the kernel harness, printf.
slvk_layer(shade SOURCES shade/shader_library.cpp shade/instance_record.cpp
  shade/instance_init.cpp shade/kernel_runner.cpp shade/print_buffer.cpp shade/param_records.cpp
  shade/kernel_pipeline.cpp
  DEPS slvk_core slvk_vk slc)
target_compile_definitions(slvk_shade PRIVATE SLVK_BUILTIN_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
# The scene: options, attributes, lights, primitives; the built-in demo.
slvk_layer(scene SOURCES scene/scene.cpp scene/scene_edit.cpp scene/scene_subdivision.cpp scene/scene_blobby.cpp
  scene/scene_nurbs.cpp scene/scene_motion.cpp scene/scene_procedural.cpp scene/solids.cpp scene/demo_scene.cpp scene/teapot_data.cpp
  DEPS slvk_geom slvk_shade)
# Rendered images and their files.
# OpenImageIO only in the image process, which the layer starts at run time, and in
# the map tools (map files: sltex, the tests).
add_library(slvk_map_files STATIC image/map_files.cpp image/map_image.cpp)
target_include_directories(slvk_map_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${OIIO_INCLUDE_DIR})
target_link_libraries(slvk_map_files PUBLIC ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
add_executable(slvk_image_writer image/image_writer_main.cpp)
target_link_libraries(slvk_image_writer PRIVATE slvk_map_files)
slvk_layer(image SOURCES image/write_image.cpp image/tiff_file.cpp image/image_io.cpp image/map_image.cpp
  DEPS slvk_scene)
target_compile_definitions(slvk_image PRIVATE
  SLVK_IMAGE_WRITER_PATH="$<TARGET_FILE:slvk_image_writer>")
add_dependencies(slvk_image slvk_image_writer)
# Maps on the device: read through the image process, kept within a budget.
slvk_layer(texture SOURCES texture/map_store.cpp DEPS slvk_image slvk_vk)
# A frame: its stages, from planning to the displays.
slvk_layer(render SOURCES render/renderer.cpp render/frame_plan.cpp render/kernel_cache.cpp
  render/split.cpp render/buckets.cpp render/dice.cpp render/shade.cpp render/hider.cpp render/filter_kernel.cpp
  render/imager.cpp render/frame_maps.cpp render/kept_frame.cpp render/recolour_map.cpp render/procedurals.cpp DEPS slvk_scene slvk_image slvk_texture Threads::Threads)
# The front ends: RIB and the C binding.
slvk_layer(ri SOURCES ri/requests.cpp ri/rib_reader.cpp ri/ri_api.cpp ri/procedural.cpp
  DEPS slvk_render ZLIB::ZLIB ${CMAKE_DL_LIBS})

# Everything, for the tools and tests.
add_library(slvk_runtime INTERFACE)
target_link_libraries(slvk_runtime INTERFACE slvk_ri)

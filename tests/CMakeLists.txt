find_package(GTest REQUIRED)
include(GoogleTest)

# Compiler-only tests: no Vulkan, linked against the compiler alone.
add_executable(slc_tests compiler_test.cpp diagnostics_test.cpp hostile_input_test.cpp
  compile_util.cpp)
target_link_libraries(slc_tests PRIVATE slc_internals GTest::gtest GTest::gtest_main)
target_compile_definitions(slc_tests PRIVATE SLVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(slc_tests DISCOVERY_TIMEOUT 60)

# Runtime tests: kernels, geometry, scenes and frames on the Vulkan device.
add_executable(slvk_tests
  abi_test.cpp derivative_test.cpp kernel_test.cpp language_test.cpp noise_test.cpp
  render_test.cpp hider_test.cpp geometry_test.cpp primvar_test.cpp rib_requests_test.cpp
  ri_api_test.cpp ri_vforms_test.cpp front_end_test.cpp image_regression_test.cpp map_test.cpp shadow_test.cpp occlusion_test.cpp curves_test.cpp
  filter_test.cpp tiff_file_test.cpp hostile_rib_test.cpp kept_grids_test.cpp
  classic_idioms_test.cpp subdivision_test.cpp blobby_test.cpp procedural_test.cpp
  nurbs_test.cpp motion_test.cpp trim_test.cpp solid_test.cpp context_test.cpp
  test_util.cpp compile_util.cpp)
# The tests read images with OpenImageIO themselves (the renderer writes them through
# its plugin).
target_link_libraries(slvk_tests PRIVATE slvk_runtime slc_internals GTest::gtest GTest::gtest_main
  slvk_map_files ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
target_include_directories(slvk_tests PRIVATE ${OIIO_INCLUDE_DIR})
# A DynamicLoad procedural of the tests' own, which calls the binary's Ri functions.
add_library(slvk_test_procedural MODULE procedural_dso.cpp)
target_include_directories(slvk_test_procedural PRIVATE ${PROJECT_SOURCE_DIR}/runtime)
set_target_properties(slvk_tests PROPERTIES ENABLE_EXPORTS ON)
add_dependencies(slvk_tests slvk_test_procedural)
target_compile_definitions(slvk_tests PRIVATE
  SLVK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLVK_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SLVK_TEST_PROCEDURAL="$<TARGET_FILE:slvk_test_procedural>")
# Every Vulkan test runs with the validation layers on; a validation error fails it.
gtest_discover_tests(slvk_tests PROPERTIES ENVIRONMENT "SLVK_VALIDATION=1" DISCOVERY_TIMEOUT 60)

# slview under Xvfb against slrender (skipped where xvfb-run is missing).
add_executable(slview_tests slview_test.cpp)
target_link_libraries(slview_tests PRIVATE GTest::gtest GTest::gtest_main ${OIIO_LIBRARY}
  ${OIIO_UTIL_LIBRARY})
target_include_directories(slview_tests PRIVATE ${OIIO_INCLUDE_DIR})
target_compile_definitions(slview_tests PRIVATE SLVK_SLVIEW="$<TARGET_FILE:slview>"
  SLVK_SLRENDER="$<TARGET_FILE:slrender>")
add_dependencies(slview_tests slview slrender)
gtest_discover_tests(slview_tests PROPERTIES ENVIRONMENT "SLVK_VALIDATION=1" DISCOVERY_TIMEOUT 60)

add_test(NAME cli_contract
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE_DIR:sl2spv> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_contract PROPERTIES ENVIRONMENT "SLVK_VALIDATION=1")

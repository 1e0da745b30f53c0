cmake_minimum_required(VERSION 3.25)
project(slvk LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra)

option(SLVK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SLVK_SANITIZE)
  # glslang is built without RTTI, so the vptr check cannot see its typeinfo.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

# libFuzzer targets (tests/fuzz, run by tools/fuzz.sh): every library is built with
# the fuzzer's coverage and the sanitizers; needs clang.
option(SLVK_FUZZ "Build the libFuzzer targets (clang) with ASan and UBSan" OFF)
if(SLVK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize=vptr)
endif()

find_program(CCACHE ccache)
if(CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
endif()

find_package(glslang CONFIG REQUIRED)
find_package(SPIRV-Tools CONFIG REQUIRED)
find_package(Vulkan REQUIRED)
# Debian's OpenImageIO CMake config names an OpenCV include folder that may be absent,
# so the library is found directly.
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)

add_subdirectory(abi)
add_subdirectory(compiler)
add_subdirectory(runtime)
add_subdirectory(tools)

if(SLVK_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

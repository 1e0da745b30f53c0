# libFuzzer targets (SLVK_FUZZ=ON, clang): tools/fuzz.sh builds and runs them.
foreach(target preprocess compile rib)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_preprocess PRIVATE slc_internals)
target_link_libraries(fuzz_compile PRIVATE slc_internals)
target_link_libraries(fuzz_rib PRIVATE slvk_ri)

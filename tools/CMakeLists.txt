add_executable(sl2spv sl2spv.cpp)
target_link_libraries(sl2spv PRIVATE slc)
add_executable(slrender slrender.cpp)
target_link_libraries(slrender PRIVATE slvk_runtime)

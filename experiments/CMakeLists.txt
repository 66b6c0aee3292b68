# Experiment runners (each writes its results under results/).
add_executable(tailor_kernel_regions kernel_regions.cpp)
target_link_libraries(tailor_kernel_regions PRIVATE tailor_core CLI11::CLI11)
set_target_properties(tailor_kernel_regions PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

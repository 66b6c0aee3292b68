# Google Benchmark suites: every *_benchmark.cpp is linked into one executable,
# with allocator_setup.cpp (the CLI's allocator settings).
file(GLOB TAILOR_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/allocator_setup.cpp)
add_executable(tailor_benchmarks ${TAILOR_BENCH_SOURCES})
target_link_libraries(tailor_benchmarks PRIVATE tailor_core benchmark::benchmark benchmark::benchmark_main)
target_include_directories(tailor_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
set_target_properties(tailor_benchmarks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

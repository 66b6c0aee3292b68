# libFuzzer targets, one per mesh reader (clang only; see scripts/fuzz.sh).
foreach(format off obj ply stl)
  add_executable(fuzz_${format} reader_fuzz.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE TAILOR_FUZZ_EXT=".${format}")
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${format} PRIVATE tailor_core)
  set_target_properties(fuzz_${format} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()

# libFuzzer targets, one per mesh reader (clang only; see scripts/fuzz.sh).
# They link only the readers, checks and topology (framework/io, mesh,
# topology, and the profile counters the mesh loader adds to), so the
# sanitized fuzz build compiles a fraction of the project.
file(GLOB TAILOR_READER_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/framework/core/profile.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/*.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/*.cpp
  ${PROJECT_SOURCE_DIR}/framework/topology/*.cpp)
# Result writers with their own libraries (HDF5, libpng) are not readers.
list(FILTER TAILOR_READER_SOURCES EXCLUDE REGEX "framework/io/(hdf5_file|png_image)\\.cpp$")
add_library(tailor_readers STATIC ${TAILOR_READER_SOURCES})
target_include_directories(tailor_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tailor_readers PUBLIC
  Eigen3::Eigen TBB::tbb OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json fmt::fmt)
foreach(format off obj ply stl)
  add_executable(fuzz_${format} reader_fuzz.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE TAILOR_FUZZ_EXT=".${format}")
  target_compile_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${format} PRIVATE tailor_readers)
  set_target_properties(fuzz_${format} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()

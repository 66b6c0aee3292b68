# libFuzzer targets (clang only; see scripts/fuzz.sh): one per mesh reader,
# linking only the readers, checks and topology (framework/io, mesh,
# topology, and the profile counters the mesh loader adds to), and one per
# reader of Tailor's own formats (output_fuzz.cpp), which link the library.
file(GLOB TAILOR_READER_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/framework/core/profile.cpp
  ${PROJECT_SOURCE_DIR}/framework/io/*.cpp
  ${PROJECT_SOURCE_DIR}/framework/mesh/*.cpp
  ${PROJECT_SOURCE_DIR}/framework/topology/*.cpp)
# Files with their own libraries (the HDF5 and libpng writers, the guarded
# HDF5 read) are not mesh readers.
list(FILTER TAILOR_READER_SOURCES EXCLUDE REGEX
     "framework/io/(hdf5_file|png_image|guarded_read)\\.cpp$")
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

# The readers of Tailor's own formats (output_readers.h); TAILOR_FUZZ_READER
# selects one, in the order of kOutputReaders. They link the library without
# framework/map (no reader here uses it, and clang 14 cannot compile its
# lambdas that capture structured bindings), with the CLI's suite and map
# file readers.
file(GLOB_RECURSE TAILOR_FUZZ_LIBRARY_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/framework/*.cpp
  ${PROJECT_SOURCE_DIR}/criteria/*.cpp
  ${PROJECT_SOURCE_DIR}/search/*.cpp)
list(FILTER TAILOR_FUZZ_LIBRARY_SOURCES EXCLUDE REGEX "framework/map/")
list(APPEND TAILOR_FUZZ_LIBRARY_SOURCES ${PROJECT_SOURCE_DIR}/apps/experiment_suite.cpp
                                        ${PROJECT_SOURCE_DIR}/apps/map_file_checks.cpp)
# An object library, as tailor_core: criteria and strategies register
# themselves from their own files, which a static archive would drop.
add_library(tailor_fuzz_library OBJECT ${TAILOR_FUZZ_LIBRARY_SOURCES})
target_include_directories(tailor_fuzz_library PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(tailor_fuzz_library SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(tailor_fuzz_library PUBLIC
  Eigen3::Eigen TBB::tbb OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json fmt::fmt
  ${HDF5_C_LIBRARIES} PRIVATE CGAL::CGAL Ceres::ceres PNG::PNG OpenSSL::Crypto)
target_compile_definitions(tailor_fuzz_library PUBLIC
  TAILOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TAILOR_VERSION="${PROJECT_VERSION}")
set(TAILOR_FUZZ_READER 0)
foreach(reader decomposition correspondence surgery loops suite trajectory map)
  math(EXPR TAILOR_FUZZ_READER "${TAILOR_FUZZ_READER} + 1")
  add_executable(fuzz_${reader} output_fuzz.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE TAILOR_FUZZ_READER=${TAILOR_FUZZ_READER})
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${reader} PRIVATE tailor_fuzz_library)
  set_target_properties(fuzz_${reader} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()

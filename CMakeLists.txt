# Tailor: geometry-aware pants decomposition of triangle-mesh surfaces.
cmake_minimum_required(VERSION 3.25)
project(Tailor VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes the C API with a C compiler

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TAILOR_ASSERTIONS "Keep assert() active in Release builds (used for tests/CI)" ON)
option(TAILOR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TAILOR_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(TAILOR_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TAILOR_FUZZ "Build the libFuzzer targets of the mesh readers (clang; implies TAILOR_SANITIZE)" OFF)
if(TAILOR_SANITIZE OR TAILOR_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TAILOR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TAILOR_FUZZ needs clang (libFuzzer): configure with CXX=clang++ "
                        "(Debian packages clang and libclang-rt-14-dev; scripts/fuzz.sh does it)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Designated initializers are our named parameters (STYLE.md): fields left
# out take their defaults on purpose, so that -Wextra warning is off.
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
if(TAILOR_ASSERTIONS)
  # CMake's Release flags add -DNDEBUG; strip it so assertions stay on.
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")
endif()

# Finds a dependency and, when it is missing, names the Debian package.
macro(tailor_require package debian_package)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR
      "Tailor needs ${package}. Install the Debian package '${debian_package}' "
      "(or run scripts/install-deps.sh, which installs every dependency).")
  endif()
endmacro()

tailor_require(Eigen3 libeigen3-dev NO_MODULE)
tailor_require(TBB libtbb-dev)
tailor_require(OpenMP libgomp1)
tailor_require(Ceres libceres-dev)
tailor_require(HDF5 libhdf5-dev COMPONENTS C)  # the log uses the C API only
tailor_require(OpenSSL libssl-dev)  # SHA-256 of inputs (libcrypto's EVP)
tailor_require(CGAL libcgal-dev)
tailor_require(PNG libpng-dev)  # result pictures (flattened hexagons)
tailor_require(ZLIB zlib1g-dev)  # gzip of the viewer pages' buffers (apps/view_page.cpp)
tailor_require(CLI11 libcli11-dev)
tailor_require(nlohmann_json nlohmann-json3-dev)
tailor_require(fmt libfmt-dev)
tailor_require(MPI libopenmpi-dev COMPONENTS C)  # `mpirun tailor experiment` (apps/experiment_mpi.cpp)
if(TAILOR_BUILD_TESTS)
  tailor_require(GTest libgtest-dev)
endif()
if(TAILOR_BUILD_BENCHMARKS)
  tailor_require(benchmark libbenchmark-dev)
endif()

# Core library: every .cpp under framework/, criteria/ and search/. An object
# library, so every program links all of it: criteria and strategies register
# themselves from their own files (framework/core/registry.h), which a static
# archive would drop when nothing else references them.
file(GLOB_RECURSE TAILOR_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/framework/*.cpp
  ${PROJECT_SOURCE_DIR}/criteria/*.cpp
  ${PROJECT_SOURCE_DIR}/search/*.cpp)
add_library(tailor_core OBJECT ${TAILOR_SOURCES})
target_include_directories(tailor_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tailor_core PUBLIC
  Eigen3::Eigen TBB::tbb OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE CGAL::CGAL Ceres::ceres PNG::PNG ${HDF5_C_LIBRARIES} OpenSSL::Crypto)
target_include_directories(tailor_core PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(tailor_core PUBLIC
  TAILOR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TAILOR_VERSION="${PROJECT_VERSION}")

add_subdirectory(apps)
add_subdirectory(experiments)
if(TAILOR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TAILOR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(TAILOR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

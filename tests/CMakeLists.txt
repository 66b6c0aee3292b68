# GoogleTest suite: every *_test.cpp below tests/, one executable, run by ctest.
file(GLOB_RECURSE TAILOR_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The CLI's pieces with unit tests of their own (file handling, map file checks,
# summary cells, the suite reader of the fuzz corpus test) are built in too.
add_executable(tailor_tests ${TAILOR_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cpp
                            ${PROJECT_SOURCE_DIR}/apps/consistent_backup.cpp
                            ${PROJECT_SOURCE_DIR}/apps/experiment_suite.cpp
                            ${PROJECT_SOURCE_DIR}/apps/map_file_checks.cpp
                            ${PROJECT_SOURCE_DIR}/apps/summary_text.cpp)
target_link_libraries(tailor_tests PRIVATE tailor_core GTest::gtest GTest::gtest_main PNG::PNG
                                           CLI11::CLI11)
target_include_directories(tailor_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Tests that tamper with output .h5 files use the HDF5 C API directly.
target_include_directories(tailor_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(tailor_tests PRIVATE ${HDF5_C_LIBRARIES})
# Tests that run the CLI find it here; shared models are found relative to the source tree.
target_compile_definitions(tailor_tests PRIVATE
  TAILOR_CLI="$<TARGET_FILE:tailor>"
  TAILOR_TEST_TMP="${PROJECT_BINARY_DIR}/test-tmp"
  TAILOR_BUILD_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(tailor_tests tailor)
include(GoogleTest)
gtest_discover_tests(tailor_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The benchmark comparison script (results/compare_benchmarks.py) on synthetic files.
add_test(NAME compare_benchmarks_script
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/compare_benchmarks_test.sh)

# The `tailor` command line: thin wrappers that parse options and call the library.
file(GLOB TAILOR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tailor ${TAILOR_APP_SOURCES})
target_link_libraries(tailor PRIVATE tailor_core CLI11::CLI11 MPI::MPI_C)
set_target_properties(tailor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

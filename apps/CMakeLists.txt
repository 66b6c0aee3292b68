# The `tailor` command line: thin wrappers that parse options and call the library.
file(GLOB TAILOR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tailor ${TAILOR_APP_SOURCES})
target_link_libraries(tailor PRIVATE tailor_core CLI11::CLI11 MPI::MPI_C ZLIB::ZLIB)
set_target_properties(tailor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The browser viewer (apps/viewer): its npm packages install from the
# lockfile into the build folder, esbuild bundles src/viewer.js (three.js,
# d3-force) into one script that `tailor view` inlines into its pages, and
# render.mjs / check.mjs drive Debian's chromium through playwright-core.
find_program(TAILOR_NODE node)
find_program(TAILOR_NPM npm)
find_program(TAILOR_CHROMIUM chromium)
set(TAILOR_VIEWER_SRC ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
set(TAILOR_VIEWER_OUT ${PROJECT_BINARY_DIR}/viewer)
if(TAILOR_NODE AND TAILOR_NPM)
  add_custom_command(
    OUTPUT ${TAILOR_VIEWER_OUT}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E make_directory ${TAILOR_VIEWER_OUT}
    COMMAND ${CMAKE_COMMAND} -E copy ${TAILOR_VIEWER_SRC}/package.json
            ${TAILOR_VIEWER_SRC}/package-lock.json ${TAILOR_VIEWER_OUT}/
    COMMAND ${TAILOR_NPM} ci --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${TAILOR_VIEWER_OUT}
    DEPENDS ${TAILOR_VIEWER_SRC}/package.json ${TAILOR_VIEWER_SRC}/package-lock.json
    COMMENT "viewer: npm ci (three.js, d3-force, esbuild, playwright-core, pngjs)")
  add_custom_command(
    OUTPUT ${TAILOR_VIEWER_OUT}/viewer.bundle.js ${TAILOR_VIEWER_OUT}/page.html
           ${TAILOR_VIEWER_OUT}/render.mjs ${TAILOR_VIEWER_OUT}/check.mjs
    COMMAND ${CMAKE_COMMAND} -E copy ${TAILOR_VIEWER_SRC}/src/viewer.js ${TAILOR_VIEWER_OUT}/viewer.js
    COMMAND ${TAILOR_VIEWER_OUT}/node_modules/.bin/esbuild ${TAILOR_VIEWER_OUT}/viewer.js --bundle
            --minify --format=esm --target=es2022 --log-level=warning
            --outfile=${TAILOR_VIEWER_OUT}/viewer.bundle.js
    COMMAND ${CMAKE_COMMAND} -E copy ${TAILOR_VIEWER_SRC}/src/page.html ${TAILOR_VIEWER_SRC}/render.mjs
            ${TAILOR_VIEWER_SRC}/check.mjs ${TAILOR_VIEWER_OUT}/
    WORKING_DIRECTORY ${TAILOR_VIEWER_OUT}
    DEPENDS ${TAILOR_VIEWER_OUT}/node_modules/.package-lock.json ${TAILOR_VIEWER_SRC}/src/viewer.js
            ${TAILOR_VIEWER_SRC}/src/page.html ${TAILOR_VIEWER_SRC}/render.mjs ${TAILOR_VIEWER_SRC}/check.mjs
    COMMENT "viewer: bundling with esbuild")
  add_custom_target(tailor_viewer ALL DEPENDS ${TAILOR_VIEWER_OUT}/viewer.bundle.js)
  add_dependencies(tailor tailor_viewer)
  target_compile_definitions(tailor PRIVATE TAILOR_VIEWER_BUILD_DIR="${TAILOR_VIEWER_OUT}"
                                            TAILOR_NODE_EXECUTABLE="${TAILOR_NODE}")
else()
  message(WARNING "Node.js/npm not found: `tailor view` and `tailor render` are unavailable "
                  "(scripts/install-deps.sh installs them)")
endif()
if(TAILOR_CHROMIUM)
  target_compile_definitions(tailor PRIVATE TAILOR_CHROMIUM_EXECUTABLE="${TAILOR_CHROMIUM}")
endif()

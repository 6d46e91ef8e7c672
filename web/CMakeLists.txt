# The page of `kinsweep serve`: npm packages (three.js) bundled by esbuild at build time and
# embedded in the kinsweep binary. node_modules lives in the build tree, so build trees never
# share or race on it.
find_program(KINSWEEP_NODE node)
find_program(KINSWEEP_NPM npm)
if(NOT KINSWEEP_NODE OR NOT KINSWEEP_NPM)
  message(FATAL_ERROR "The page of `kinsweep serve` (web/) is built with Node.js and npm, which were not found. "
                      "Install them (Node >= 18), or configure with -DKINSWEEP_BUILD_CLI=OFF.")
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(KINSWEEP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)

set(KINSWEEP_WEB_BUILD ${CMAKE_CURRENT_BINARY_DIR})
# Where the page's npm packages are installed; the browser test (tests/web) uses playwright-core from here.
set(KINSWEEP_WEB_NODE_MODULES ${KINSWEEP_WEB_BUILD}/node_modules CACHE INTERNAL "")
configure_file(package.json ${KINSWEEP_WEB_BUILD}/package.json COPYONLY)
configure_file(package-lock.json ${KINSWEEP_WEB_BUILD}/package-lock.json COPYONLY)

# npm writes node_modules/.package-lock.json on every install: it stands for node_modules.
set(installed ${KINSWEEP_WEB_BUILD}/node_modules/.package-lock.json)
add_custom_command(OUTPUT ${installed}
  COMMAND ${KINSWEEP_NPM} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${KINSWEEP_WEB_BUILD}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci (web/)"
  VERBATIM)

file(GLOB page_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
set(dist ${KINSWEEP_WEB_BUILD}/dist)
add_custom_command(OUTPUT ${dist}/app.js
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${KINSWEEP_WEB_BUILD}/node_modules
          ${KINSWEEP_WEB_BUILD}/node_modules/.bin/esbuild
          ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --minify --format=esm --target=es2020
          --outfile=${dist}/app.js --log-level=warning
  DEPENDS ${page_sources} ${installed}
  COMMENT "Bundling the page (esbuild)"
  VERBATIM)

set(page_files
  /index.html=${CMAKE_CURRENT_SOURCE_DIR}/index.html
  /style.css=${CMAKE_CURRENT_SOURCE_DIR}/style.css
  /app.js=${dist}/app.js)
add_custom_command(OUTPUT ${KINSWEEP_WEB_BUILD}/web_assets.cpp
  COMMAND ${KINSWEEP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed.mjs ${KINSWEEP_WEB_BUILD}/web_assets.cpp ${page_files}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/embed.mjs ${CMAKE_CURRENT_SOURCE_DIR}/index.html
          ${CMAKE_CURRENT_SOURCE_DIR}/style.css ${dist}/app.js
  COMMENT "Embedding the page"
  VERBATIM)

add_library(kinsweep_web_assets STATIC ${KINSWEEP_WEB_BUILD}/web_assets.cpp)
target_include_directories(kinsweep_web_assets PRIVATE ${PROJECT_SOURCE_DIR}/cli)

# The server half (cli/cmd_serve.cpp, cli/serve_*.cpp) is part of the kinsweep binary.
target_link_libraries(kinsweep_cli PRIVATE kinsweep_web_assets PkgConfig::KINSWEEP_HTTPLIB Threads::Threads)

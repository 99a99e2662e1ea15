# hrcscan::live — the live view of a session (`hrcscan run/deploy --live`, `hrcscan view`):
# an HTTP server on threads of its own (Debian's cpp-httplib, only in live_server.cpp)
# that reads the tick ring, and its page. Linked into the hrcscan executable and the
# tests only: not part of the installed library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: the tests use its client

file(GLOB HRCSCAN_LIVE_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(hrcscan_live STATIC ${HRCSCAN_LIVE_SOURCES})
# On core only: `deploy --live` and `view` need no simulator (the simulator's feed is run/sim_live_feed).
target_link_libraries(hrcscan_live PUBLIC hrcscan_core PRIVATE PkgConfig::CPP_HTTPLIB hrcscan_warnings)

# The page (source files here) and uPlot (npm's `uplot`, installed by scripts/setup into
# third_party/, not committed) are copied into the build tree at configure time (a change
# re-runs the copy) and installed beside the data: hrcscan finds them from its own path
# (live_page_dir.hpp), so the page works offline from a build tree or an install.
set(HRCSCAN_UPLOT_DIR ${PROJECT_SOURCE_DIR}/third_party/npm/node_modules/uplot/dist CACHE PATH
  "uPlot's dist folder (npm install uplot@1.6.32; scripts/setup does it)")
# The demo's build (scripts/build --demo: no tests) goes without it: `--live` and `view`
# then refuse to start, naming the missing file and scripts/setup.
set(HRCSCAN_LIVE_PAGE_OUT ${CMAKE_BINARY_DIR}/share/hrcscan/live)
if(NOT EXISTS ${HRCSCAN_UPLOT_DIR}/uPlot.iife.min.js)
  if(HRCSCAN_BUILD_TESTS)
    message(FATAL_ERROR "uPlot not found in ${HRCSCAN_UPLOT_DIR} (the live view's plots): run scripts/setup")
  endif()
  message(STATUS "uPlot not found in ${HRCSCAN_UPLOT_DIR}: the live view is built but will not start "
    "until scripts/setup installs it")
else()
  foreach(f uPlot.iife.min.js uPlot.min.css)
    configure_file(${HRCSCAN_UPLOT_DIR}/${f} ${HRCSCAN_LIVE_PAGE_OUT}/${f} COPYONLY)
  endforeach()
endif()
foreach(f index.html live.js live.css)
  configure_file(page/${f} ${HRCSCAN_LIVE_PAGE_OUT}/${f} COPYONLY)
endforeach()
install(DIRECTORY ${HRCSCAN_LIVE_PAGE_OUT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hrcscan/live)

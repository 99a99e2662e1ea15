cmake_minimum_required(VERSION 3.25)
project(hrcscan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HRCSCAN_WERROR "Treat warnings as errors" OFF)
option(HRCSCAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HRCSCAN_TSAN "Build with ThreadSanitizer (scripts/build --tsan; not with HRCSCAN_SANITIZE)" OFF)
option(HRCSCAN_BUILD_TESTS "Build tests and benchmarks" ON)
# The PC beside the robot: `hrcscan` with the robot verbs only (deploy, identify-latency,
# collect-calibration, calibrate, collect-friction, identify-friction, keygen, view) on core
# (with drivers and deploy), identification without gain tuning and the live view; no
# simulator, studies or tests, and none of Bullet, NLopt, TBB or MuJoCo found or linked.
option(HRCSCAN_ROBOT_ONLY "Build only what runs beside the real robot (no Bullet, NLopt, TBB)" OFF)
if(HRCSCAN_ROBOT_ONLY AND HRCSCAN_BUILD_TESTS)
  message(STATUS "hrcscan: HRCSCAN_ROBOT_ONLY: the tests are not built (they need the simulator)")
  set(HRCSCAN_BUILD_TESTS OFF CACHE BOOL "Build tests and benchmarks" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HrcscanDependencies)
include(GNUInstallDirs)

# Warnings and sanitizers for our own targets only.
add_library(hrcscan_warnings INTERFACE)
target_compile_options(hrcscan_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${HRCSCAN_WERROR}>:-Werror>
  # GCC 12's -Wrestrict fires falsely inside libstdc++'s std::string operator+ (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  # GCC's manual: sanitizer instrumentation makes -Wmaybe-uninitialized report false positives
  # (at -O1 it fired inside libstdc++'s std::regex, CI stop 26). Printed there, not fatal.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<OR:$<BOOL:${HRCSCAN_SANITIZE}>,$<BOOL:${HRCSCAN_TSAN}>>>:-Wno-error=maybe-uninitialized>)
if(HRCSCAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HRCSCAN_TSAN)
  if(HRCSCAN_SANITIZE)
    message(FATAL_ERROR "HRCSCAN_TSAN and HRCSCAN_SANITIZE cannot be combined (ThreadSanitizer excludes ASan)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Where the shipped data lives, for tests and for the CLI's defaults.
set(HRCSCAN_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# libFuzzer harnesses (scripts/fuzz configures build-fuzz/ with clang): core and the
# harnesses only, every object instrumented for coverage, ASan and UBSan.
option(HRCSCAN_FUZZ "Build only core and the libFuzzer harnesses of tests/fuzz (clang)" OFF)
if(HRCSCAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HRCSCAN_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_subdirectory(core)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Arrows point down only: experiments -> {sim, identification} -> core.
add_subdirectory(core)
set(HRCSCAN_PARTS "sim;identification" CACHE STRING "Optional parts to build (experiments always builds)")
if(HRCSCAN_ROBOT_ONLY)
  set(HRCSCAN_PARTS identification)
endif()
foreach(part IN LISTS HRCSCAN_PARTS ITEMS experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

if(HRCSCAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Installation and the exported package.
include(CMakePackageConfigHelpers)
install(EXPORT hrcscanTargets NAMESPACE hrcscan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hrcscan)
configure_package_config_file(cmake/hrcscanConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hrcscanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hrcscan)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hrcscanConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hrcscanConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/hrcscanConfigVersion.cmake
  cmake/HrcscanDependencies.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/hrcscan)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/hrcscan)

# Tests: one folder per ctest label. GoogleTest executables; benchmarks in bench/.
find_package(GTest REQUIRED)
include(GoogleTest)

# hrcscan_add_test(NAME name LABEL label [label...] SOURCES a.cpp b.cpp LIBS lib...)
# Several labels: `LABEL unit faults` (or `LABEL "unit;faults"`); `ctest -L` matches any.
function(hrcscan_add_test)
  cmake_parse_arguments(ARG "" "NAME;TIMEOUT" "LABEL;SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main hrcscan_warnings)
  target_compile_definitions(${ARG_NAME} PRIVATE HRCSCAN_DATA_DIR="${HRCSCAN_DATA_DIR}"
    HRCSCAN_BINARY_DIR="${CMAKE_BINARY_DIR}" HRCSCAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # CMake 3.25's gtest_discover_tests splits a list-valued property: it gets the first
  # label, and a script run after its own (same directory) sets them all.
  list(GET ARG_LABEL 0 first_label)
  gtest_discover_tests(${ARG_NAME} PROPERTIES LABELS ${first_label} TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
  list(LENGTH ARG_LABEL n_labels)
  if(n_labels GREATER 1)
    set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}_labels.cmake")
    file(WRITE "${labels_file}"
      "if(${ARG_NAME}_TESTS)\n  set_tests_properties(\${${ARG_NAME}_TESTS} PROPERTIES LABELS \"${ARG_LABEL}\")\nendif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
  endif()
endfunction()

set(HRCSCAN_TEST_DIRS "unit;physics;identification;emulator;experiments;integration;bench"
  CACHE STRING "Test folders to build (one per ctest label)")
foreach(dir IN LISTS HRCSCAN_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

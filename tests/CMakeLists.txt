# Tests: one folder per ctest label. GoogleTest executables; benchmarks in bench/.
find_package(GTest REQUIRED)
include(GoogleTest)

# The EC emulator's TT models other than the default ("keeps") that `ctest -L conformance` runs
# the emulator tests under (tests/emulator/ec_controller_emulator.hpp, EcTtBehaviour).
set(HRCSCAN_EC_CONFORMANCE_MODELS "v3_11_2;strict" CACHE STRING "EC emulator models for ctest -L conformance")

# hrcscan_add_test(NAME name LABEL label SOURCES a.cpp b.cpp LIBS lib... [CONFORMANCE]); LABEL may be a
# list ("emulator;faults"). CONFORMANCE: the binary's tests are registered once more per model of
# HRCSCAN_EC_CONFORMANCE_MODELS, named <model>/<test>, with HRCSCAN_EC_MODEL set, label conformance.
function(hrcscan_add_test)
  cmake_parse_arguments(ARG "CONFORMANCE" "NAME;TIMEOUT" "SOURCES;LIBS;LABEL" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main hrcscan_warnings)
  target_compile_definitions(${ARG_NAME} PRIVATE HRCSCAN_DATA_DIR="${HRCSCAN_DATA_DIR}"
    HRCSCAN_BINARY_DIR="${CMAKE_BINARY_DIR}" HRCSCAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # gtest_discover_tests flattens a list property: the first label here, all of them
  # (LABEL "emulator;faults") set by a script ctest includes after the discovered tests.
  list(GET ARG_LABEL 0 first_label)
  gtest_discover_tests(${ARG_NAME} TEST_LIST ${ARG_NAME}_TESTS PROPERTIES LABELS ${first_label} TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
  list(LENGTH ARG_LABEL n_labels)
  if(n_labels GREATER 1)
    set(script "${CMAKE_CURRENT_BINARY_DIR}/${ARG_NAME}_labels.cmake")
    file(WRITE "${script}" "foreach(t IN LISTS ${ARG_NAME}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${ARG_LABEL}\")\nendforeach()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${script}")
  endif()
  if(ARG_CONFORMANCE)
    foreach(model IN LISTS HRCSCAN_EC_CONFORMANCE_MODELS)
      gtest_discover_tests(${ARG_NAME} TEST_PREFIX "${model}/" TEST_LIST ${ARG_NAME}_${model}_TESTS
        PROPERTIES LABELS conformance TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "HRCSCAN_EC_MODEL=${model}"
        DISCOVERY_TIMEOUT 60)
    endforeach()
  endif()
endfunction()

set(HRCSCAN_TEST_DIRS "unit;physics;identification;emulator;experiments;integration;bench"
  CACHE STRING "Test folders to build (one per ctest label)")
foreach(dir IN LISTS HRCSCAN_TEST_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# ctest -L live: the live view (experiments/live) — its frames, token and server, the CLI's
# bad input, and the page in headless Chromium — whatever HRCSCAN_TEST_DIRS an older cache holds
# (but for the ThreadSanitizer build: the unit and emulator folders only, scripts/build --tsan).
if(NOT HRCSCAN_TSAN)
  add_subdirectory(live)
endif()

# The cluster tests run scripts against a real Slurm, not GoogleTest binaries: in every
# build but the sanitizer one (whose hrcscan is several times slower and not what a
# cluster runs), whatever HRCSCAN_TEST_DIRS an older cache holds.
if(NOT HRCSCAN_SANITIZE AND NOT HRCSCAN_TSAN)
  add_subdirectory(cluster)
endif()

# ctest label `unit`: core (control laws, config, I/O, kinematics, session, replay).
file(GLOB HRCSCAN_UNIT_TESTS CONFIGURE_DEPENDS test_*.cpp)
hrcscan_add_test(NAME hrcscan_unit_tests LABEL unit SOURCES ${HRCSCAN_UNIT_TESTS}
  LIBS hrcscan_experiments)
# The zero-allocation proof replaces the global operator new, so it gets its own binary.
hrcscan_add_test(NAME hrcscan_no_alloc_test LABEL unit SOURCES alloc/no_alloc_test.cpp LIBS hrcscan_core)
# fk/ik with a workspace, the same way (and malloc counted too: Eigen's dynamic types use it).
hrcscan_add_test(NAME hrcscan_kinematics_no_alloc_test LABEL unit SOURCES alloc/kinematics_no_alloc_test.cpp
  LIBS hrcscan_core)
# Protective stops under faults (raw force limit, retract, stop bookkeeping): labels unit and faults.
file(GLOB HRCSCAN_FAULT_UNIT_TESTS CONFIGURE_DEPENDS faults/test_*.cpp)
hrcscan_add_test(NAME hrcscan_unit_fault_tests LABEL unit faults SOURCES ${HRCSCAN_FAULT_UNIT_TESTS}
  LIBS hrcscan_experiments)
target_include_directories(hrcscan_unit_fault_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Issue 23's hardening of core's threads (ctest -L security): the tick ring's lossy readers,
# the status line off the log writer, bounded lateness percentiles, control characters escaped.
file(GLOB HRCSCAN_SECURITY_UNIT_TESTS CONFIGURE_DEPENDS security/test_*.cpp)
hrcscan_add_test(NAME hrcscan_unit_security_tests LABEL "unit;security" SOURCES ${HRCSCAN_SECURITY_UNIT_TESTS}
  LIBS hrcscan_drivers)

# The include graph obeys docs/ARCHITECTURE.md (scripts/check-layers); and the check itself
# finds a lower part including a higher one (a tree of one offending include).
add_test(NAME check_layers COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers)
set_tests_properties(check_layers PROPERTIES LABELS unit)
set(HRCSCAN_LAYER_FIXTURE ${CMAKE_CURRENT_BINARY_DIR}/layer_fixture)
file(WRITE ${HRCSCAN_LAYER_FIXTURE}/core/control/upward.hpp "#include \"sim/world.hpp\"\n")
add_test(NAME check_layers_finds_an_upward_include
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-layers --root ${HRCSCAN_LAYER_FIXTURE})
set_tests_properties(check_layers_finds_an_upward_include PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "core/control/upward.hpp:1: core/control includes sim/world.hpp")

# Every tracked C++ source as .clang-format says (scripts/check-format; once, not per sanitizer).
if(NOT HRCSCAN_SANITIZE AND NOT HRCSCAN_TSAN)
  add_test(NAME check_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format)
  set_tests_properties(check_format PROPERTIES LABELS unit)
endif()

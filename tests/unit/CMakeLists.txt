# ctest label `unit`: core (control laws, config, I/O, kinematics, session, replay).
file(GLOB HRCSCAN_UNIT_TESTS CONFIGURE_DEPENDS test_*.cpp)
hrcscan_add_test(NAME hrcscan_unit_tests LABEL unit SOURCES ${HRCSCAN_UNIT_TESTS}
  LIBS hrcscan_experiments)
# The zero-allocation proof replaces the global operator new, so it gets its own binary.
hrcscan_add_test(NAME hrcscan_no_alloc_test LABEL unit SOURCES alloc/no_alloc_test.cpp LIBS hrcscan_core)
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

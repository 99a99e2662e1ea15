# ctest label `emulator`: the hardware drivers against protocol-faithful
# emulators of the Elite EC controller, the ATI Net F/T and a haptic master,
# all on 127.0.0.1 with ephemeral ports.
add_library(hrcscan_emulators STATIC
  ec_controller_emulator.cpp
  haptic_emulator.cpp
  netft_emulator.cpp)
target_link_libraries(hrcscan_emulators PUBLIC hrcscan_drivers PRIVATE hrcscan_warnings)

file(GLOB HRCSCAN_EMULATOR_TESTS CONFIGURE_DEPENDS test_*.cpp)
list(FILTER HRCSCAN_EMULATOR_TESTS EXCLUDE REGEX "/test_touch_bridge\\.cpp$")  # its own target, below
hrcscan_add_test(NAME hrcscan_emulator_tests LABEL emulator TIMEOUT 120 SOURCES ${HRCSCAN_EMULATOR_TESTS}
  LIBS hrcscan_emulators CONFORMANCE)
# The deploy tests run the `hrcscan` CLI as a process.
if(TARGET hrcscan)
  add_dependencies(hrcscan_emulator_tests hrcscan)
endif()

# Issue 22's HIL figures over the undamped stiffness range at every validated latency, in the
# default EC model only (the models' differences are test_deploy_hil.cpp's, under conformance).
hrcscan_add_test(NAME hrcscan_hil_range_tests LABEL emulator TIMEOUT 120 SOURCES hil_stiffness_range.cpp
  LIBS hrcscan_emulators)
if(TARGET hrcscan)
  add_dependencies(hrcscan_hil_range_tests hrcscan)
endif()

# The fault reflexes (ctest -L faults): each fault injected into an emulator, through the
# driver or the `hrcscan deploy` process, must stop with its reason and send `stop`.
file(GLOB HRCSCAN_FAULT_TESTS CONFIGURE_DEPENDS faults_*.cpp)
list(FILTER HRCSCAN_FAULT_TESTS EXCLUDE REGEX "/faults_haptic_auth\\.cpp$")  # with the security tests, below
hrcscan_add_test(NAME hrcscan_emulator_fault_tests LABEL "emulator;faults" TIMEOUT 180
  SOURCES ${HRCSCAN_FAULT_TESTS} LIBS hrcscan_emulators CONFORMANCE)
if(TARGET hrcscan)
  add_dependencies(hrcscan_emulator_fault_tests hrcscan)
endif()

# ctest -L security: the attacks on the deploy runtime and their failure modes (issues 12
# and 23): the haptic link's attacks (faults_haptic_auth.cpp, also `faults`), one session
# per run and a fresh one, the MAC, the key file, the keyless flood, the signals.
file(GLOB HRCSCAN_SECURITY_TESTS CONFIGURE_DEPENDS security_*.cpp)
list(FILTER HRCSCAN_SECURITY_TESTS EXCLUDE REGEX "/security_no_alloc_test\\.cpp$")  # its own binary, below
hrcscan_add_test(NAME hrcscan_emulator_security_tests LABEL "emulator;faults;security" TIMEOUT 180
  SOURCES faults_haptic_auth.cpp ${HRCSCAN_SECURITY_TESTS} LIBS hrcscan_emulators OpenSSL::Crypto)
if(TARGET hrcscan)
  add_dependencies(hrcscan_emulator_security_tests hrcscan)
endif()
# Verifying and receiving haptic datagrams allocates nothing (it replaces operator new).
hrcscan_add_test(NAME hrcscan_haptic_no_alloc_test LABEL "emulator;security" TIMEOUT 120
  SOURCES security_no_alloc_test.cpp LIBS hrcscan_drivers OpenSSL::Crypto)

# Integration: deploy against the emulators with the simulator behind them.
if(TARGET hrcscan_sim AND TARGET hrcscan)
  hrcscan_add_test(NAME hrcscan_deploy_sim_test LABEL emulator TIMEOUT 180 SOURCES sim_deploy_test.cpp
    tt_model_test.cpp LIBS hrcscan_emulators hrcscan_experiments CONFORMANCE)
  add_dependencies(hrcscan_deploy_sim_test hrcscan)
endif()

# The emulators on their standard loopback ports, for `hrcscan deploy --config data/deploy/loopback.yaml`.
add_executable(hrcscan_emulate emulate_main.cpp)
target_link_libraries(hrcscan_emulate PRIVATE hrcscan_emulators hrcscan_warnings)
target_compile_definitions(hrcscan_emulate PRIVATE HRCSCAN_DATA_DIR="${HRCSCAN_DATA_DIR}")

# The real Touch bridge (core/drivers/touch_bridge.cpp) against a fake HDAPI
# (fake_openhaptics/: a scripted stylus, no OpenHaptics), run as a process by its test.
add_executable(hrcscan_touch_bridge_fake ${PROJECT_SOURCE_DIR}/core/drivers/touch_bridge.cpp
  fake_openhaptics/fake_hd.cpp)
target_include_directories(hrcscan_touch_bridge_fake PRIVATE fake_openhaptics)
target_link_libraries(hrcscan_touch_bridge_fake PRIVATE hrcscan_drivers Threads::Threads hrcscan_warnings)
hrcscan_add_test(NAME hrcscan_touch_bridge_test LABEL emulator TIMEOUT 120 SOURCES test_touch_bridge.cpp
  LIBS hrcscan_drivers)
target_compile_definitions(hrcscan_touch_bridge_test PRIVATE
  HRCSCAN_TOUCH_BRIDGE_FAKE="$<TARGET_FILE:hrcscan_touch_bridge_fake>")
add_dependencies(hrcscan_touch_bridge_test hrcscan_touch_bridge_fake)

# The collection verbs with --robot DEPLOY.yaml against the emulators, then the fits.
if(TARGET hrcscan_identification AND TARGET hrcscan)
  hrcscan_add_test(NAME hrcscan_collect_emulator_test LABEL emulator TIMEOUT 600 SOURCES collect_emulator_test.cpp
    LIBS hrcscan_emulators hrcscan_identification)
  add_dependencies(hrcscan_collect_emulator_test hrcscan)
endif()

# The real-time Session with the real drivers in this process (watchdog, skip), and the
# zero-allocation proof of a whole deploy tick (its own binary: it replaces operator new).
if(TARGET hrcscan_experiments)
  hrcscan_add_test(NAME hrcscan_session_rt_test LABEL emulator TIMEOUT 120 SOURCES session_rt_test.cpp
    LIBS hrcscan_emulators hrcscan_experiments)
  hrcscan_add_test(NAME hrcscan_session_no_alloc_test LABEL emulator TIMEOUT 120 SOURCES session_no_alloc_test.cpp
    LIBS hrcscan_emulators hrcscan_experiments)
endif()

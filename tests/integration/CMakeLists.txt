# ctest label `integration`: hrcscan as a package — `cmake --install` into a
# temporary prefix, then a tiny outside project builds against it with
# find_package(hrcscan) and runs.
add_test(NAME install_and_find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install_and_find_package PROPERTIES LABELS integration TIMEOUT 600)

# The robot-only build of this source tree (README, "The PC beside the robot"): configure,
# build, ldd. Not under the sanitizers (a build check: nothing there to instrument).
if(NOT HRCSCAN_SANITIZE AND NOT HRCSCAN_TSAN)
  cmake_host_system_information(RESULT HRCSCAN_NPROC QUERY NUMBER_OF_LOGICAL_CORES)
  add_test(NAME robot_only_build
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/robot_only
            -DWERROR=${HRCSCAN_WERROR} -DJOBS=${HRCSCAN_NPROC} -P ${CMAKE_CURRENT_SOURCE_DIR}/robot_only_build.cmake)
  # ccache with the release build's base folder (scripts/build's): what the two builds share hits.
  set_tests_properties(robot_only_build PROPERTIES LABELS integration TIMEOUT 1200 RUN_SERIAL TRUE
    ENVIRONMENT "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR};CCACHE_NOHASHDIR=true")
endif()

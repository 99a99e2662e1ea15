# hrcscan::identification — what learns parameters from data: load and F/T bias
# calibration (the paper's least squares, Eqs. 5–16, and a robust Ceres fit),
# friction identification (Eq. 24 and a robust fit), synthetic data for tests.
# Ceres stays private: no public header includes it (it brings glog's macros).
file(GLOB HRCSCAN_IDENTIFICATION_SOURCES CONFIGURE_DEPENDS *.cpp)
# Gain tuning (NLopt) is for studies in simulation: not on a robot-only build.
if(HRCSCAN_ROBOT_ONLY)
  list(REMOVE_ITEM HRCSCAN_IDENTIFICATION_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/gain_tuning.cpp)
endif()

add_library(hrcscan_identification STATIC ${HRCSCAN_IDENTIFICATION_SOURCES})
add_library(hrcscan::identification ALIAS hrcscan_identification)
set_target_properties(hrcscan_identification PROPERTIES EXPORT_NAME identification)
target_link_libraries(hrcscan_identification
  PUBLIC hrcscan_core
  PRIVATE hrcscan_dep::ceres $<BUILD_INTERFACE:hrcscan_warnings>)
if(NOT HRCSCAN_ROBOT_ONLY)
  target_link_libraries(hrcscan_identification PRIVATE hrcscan_dep::nlopt)
endif()

install(TARGETS hrcscan_identification EXPORT hrcscanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrcscan/identification
  FILES_MATCHING PATTERN "*.hpp" PATTERN detail EXCLUDE)

# hrcscan::deploy — a deploy on the real hardware, from its YAML to its summary: the
# configuration, the devices (EliteRobot, NetFtSensor, WallClock), the preflight (no silent
# default for what must be identified), the free-space F/T check, the real-time set-up, the
# summary, and DeployRun, the one order of operations `hrcscan deploy` and the in-process
# tests follow. Part of core: core and drivers only (never Bullet, Ceres, NLopt or TBB).
file(GLOB HRCSCAN_DEPLOY_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(hrcscan_deploy STATIC ${HRCSCAN_DEPLOY_SOURCES})
add_library(hrcscan::deploy ALIAS hrcscan_deploy)
set_target_properties(hrcscan_deploy PROPERTIES EXPORT_NAME deploy)
target_link_libraries(hrcscan_deploy PUBLIC hrcscan_drivers hrcscan_core
  PRIVATE $<BUILD_INTERFACE:hrcscan_warnings>)

install(TARGETS hrcscan_deploy EXPORT hrcscanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrcscan/core/deploy FILES_MATCHING PATTERN "*.hpp")

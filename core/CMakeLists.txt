# hrcscan::core — what runs on the real robot: control laws, interfaces, the tick log (log/),
# kinematics, configuration and file I/O. Depends on Eigen, KDL, urdfdom,
# yaml-cpp and nlohmann-json only (never Bullet, Ceres or NLopt).
#
# Sources are globbed per folder (CONFIGURE_DEPENDS): each folder is one part of
# the design and every .cpp in it belongs to that part.
file(GLOB HRCSCAN_CORE_SOURCES CONFIGURE_DEPENDS
  control/*.cpp config/*.cpp io/*.cpp log/*.cpp robot/*.cpp)

add_library(hrcscan_core STATIC ${HRCSCAN_CORE_SOURCES})
add_library(hrcscan::core ALIAS hrcscan_core)
set_target_properties(hrcscan_core PROPERTIES EXPORT_NAME core)
target_include_directories(hrcscan_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/hrcscan>)
target_link_libraries(hrcscan_core
  PUBLIC Eigen3::Eigen hrcscan_dep::yaml hrcscan_dep::kdl hrcscan_dep::urdfdom nlohmann_json::nlohmann_json
  Threads::Threads PRIVATE $<BUILD_INTERFACE:hrcscan_warnings>)

install(TARGETS hrcscan_core EXPORT hrcscanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY control config io log robot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrcscan/core
  FILES_MATCHING PATTERN "*.hpp")

add_subdirectory(drivers)
add_subdirectory(deploy)

# A sanitized library must be compiled against and linked with the same flags
# everywhere, including projects that find the installed package: Eigen picks its
# aligned allocator by __SANITIZE_ADDRESS__, so mixed code frees what it did not allocate.
if(HRCSCAN_SANITIZE)
  target_compile_options(hrcscan_core INTERFACE -fsanitize=address,undefined)
  target_link_options(hrcscan_core INTERFACE -fsanitize=address,undefined)
endif()

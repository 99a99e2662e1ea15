# hrcscan::sim — what stands in for the world: the Bullet arm, the phantoms,
# the F/T sensor and operator models, and the physics verification.
#
# Bullet is PRIVATE: only arm_physics.cpp and phantom_collision.cpp include it,
# and no public header does (pimpl), so users of hrcscan::sim never see it.
# MuJoCo likewise, optional: only mujoco_physics.cpp includes it, compiled
# when libmujoco-dev is found (HRCSCAN_HAVE_MUJOCO).
file(GLOB HRCSCAN_SIM_SOURCES CONFIGURE_DEPENDS *.cpp)
if(NOT HRCSCAN_HAVE_MUJOCO)
  list(REMOVE_ITEM HRCSCAN_SIM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mujoco_physics.cpp)
endif()

add_library(hrcscan_sim STATIC ${HRCSCAN_SIM_SOURCES})
add_library(hrcscan::sim ALIAS hrcscan_sim)
set_target_properties(hrcscan_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(hrcscan_sim
  PUBLIC hrcscan_core
  PRIVATE hrcscan_dep::bullet $<BUILD_INTERFACE:hrcscan_warnings>)
target_compile_definitions(hrcscan_sim PRIVATE HRCSCAN_DATA_DIR="${HRCSCAN_DATA_DIR}")
if(HRCSCAN_HAVE_MUJOCO)
  message(STATUS "hrcscan: MuJoCo found (${HRCSCAN_MUJOCO_LIBRARY}): the mujoco engine is built")
  target_link_libraries(hrcscan_sim PRIVATE hrcscan_dep::mujoco)
  set_property(SOURCE mujoco_physics.cpp physics_engine.cpp physics_checks.cpp APPEND PROPERTY COMPILE_DEFINITIONS HRCSCAN_HAVE_MUJOCO)
else()
  message(STATUS "hrcscan: MuJoCo not found: the mujoco engine is not built (install libmujoco-dev)")
endif()

install(TARGETS hrcscan_sim EXPORT hrcscanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrcscan/sim FILES_MATCHING PATTERN "*.hpp"
  PATTERN detail EXCLUDE)

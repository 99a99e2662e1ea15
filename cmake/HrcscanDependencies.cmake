# Imported targets for every third-party dependency, all Debian 12 packages.
#
# Several Debian packages ship broken or target-less CMake configs (see
# DESIGN.md, "Known sharp edges"); we wrap each in an `hrcscan_dep::<name>`
# imported target here, so the rest of the build links targets only.
# Included both by the project itself and by the installed hrcscanConfig.cmake.

include_guard(GLOBAL)

set(HRCSCAN_DEP_LIBDIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE})

function(_hrcscan_dep_library target)
  cmake_parse_arguments(ARG "" "" "NAMES;INCLUDES;DEFINES;LINKS" ${ARGN})
  if(TARGET ${target})
    return()
  endif()
  set(libs "")
  foreach(name IN LISTS ARG_NAMES)
    find_library(_hrcscan_lib_${name} NAMES ${name} REQUIRED)
    list(APPEND libs ${_hrcscan_lib_${name}})
  endforeach()
  add_library(${target} INTERFACE IMPORTED GLOBAL)
  target_link_libraries(${target} INTERFACE ${libs} ${ARG_LINKS})
  if(ARG_INCLUDES)
    target_include_directories(${target} SYSTEM INTERFACE ${ARG_INCLUDES})
  endif()
  if(ARG_DEFINES)
    target_compile_definitions(${target} INTERFACE ${ARG_DEFINES})
  endif()
endfunction()

find_package(Threads REQUIRED)

# Eigen: the config is fine.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# yaml-cpp 0.7: the target is `yaml-cpp`.
find_package(yaml-cpp REQUIRED)
if(NOT TARGET hrcscan_dep::yaml)
  add_library(hrcscan_dep::yaml INTERFACE IMPORTED GLOBAL)
  target_link_libraries(hrcscan_dep::yaml INTERFACE yaml-cpp)
endif()

# urdfdom: no version file and no usable imported targets; find the libraries.
_hrcscan_dep_library(hrcscan_dep::urdfdom NAMES urdfdom_model console_bridge)

# KDL: variables only, no target.
_hrcscan_dep_library(hrcscan_dep::kdl NAMES orocos-kdl LINKS Eigen3::Eigen)

# nlohmann-json: header only.
find_package(nlohmann_json 3 REQUIRED)

# Ceres: the exported target points at the static archive; use libceres.so.
_hrcscan_dep_library(hrcscan_dep::ceres NAMES ceres glog gflags LINKS Eigen3::Eigen Threads::Threads)

# OpenSSL libcrypto (libssl-dev): HMAC-SHA256 and RAND_bytes for the haptic packet v2.
# CMake's FindOpenSSL gives OpenSSL::Crypto.
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)


# The simulator's and the studies' dependencies: not on a robot-only build
# (HRCSCAN_ROBOT_ONLY, the PC beside the robot), nor in its installed package.
if(HRCSCAN_ROBOT_ONLY)
  set(HRCSCAN_HAVE_MUJOCO OFF)
  return()
endif()

# Bullet, double precision: the config has relative paths and no targets.
_hrcscan_dep_library(hrcscan_dep::bullet
  NAMES BulletDynamics-float64 BulletCollision-float64 LinearMath-float64
  INCLUDES /usr/include/bullet
  DEFINES BT_USE_DOUBLE_PRECISION)

# NLopt: the C++ flavour lives in cmake/nlopt_cxx.
_hrcscan_dep_library(hrcscan_dep::nlopt NAMES nlopt_cxx)

# TBB: the config is fine.
find_package(TBB REQUIRED)

# MuJoCo 2.2.2 (libmujoco-dev), optional: the second physics engine of the simulator
# (sim/mujoco_physics.cpp, the verify-physics cross checks). HRCSCAN_HAVE_MUJOCO says
# whether it was found; nothing else needs it.
if(NOT TARGET hrcscan_dep::mujoco)
  find_path(HRCSCAN_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(HRCSCAN_MUJOCO_LIBRARY NAMES mujoco)
  if(HRCSCAN_MUJOCO_INCLUDE_DIR AND HRCSCAN_MUJOCO_LIBRARY)
    add_library(hrcscan_dep::mujoco INTERFACE IMPORTED GLOBAL)
    target_link_libraries(hrcscan_dep::mujoco INTERFACE ${HRCSCAN_MUJOCO_LIBRARY})
    target_include_directories(hrcscan_dep::mujoco SYSTEM INTERFACE ${HRCSCAN_MUJOCO_INCLUDE_DIR})
  endif()
endif()
if(TARGET hrcscan_dep::mujoco)
  set(HRCSCAN_HAVE_MUJOCO ON)
else()
  set(HRCSCAN_HAVE_MUJOCO OFF)
endif()

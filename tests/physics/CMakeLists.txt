# ctest label `physics`: the simulator against closed forms (the checks of
# `hrcscan verify-physics`), and its parts: phantoms, arm model, sensor,
# operator and the World's interfaces.
file(GLOB HRCSCAN_PHYSICS_TESTS CONFIGURE_DEPENDS test_*.cpp)
hrcscan_add_test(NAME hrcscan_physics_tests LABEL physics SOURCES ${HRCSCAN_PHYSICS_TESTS} LIBS hrcscan_sim)
# The raw force limit behind the simulator's sensor model: labels physics and faults.
file(GLOB HRCSCAN_FAULT_PHYSICS_TESTS CONFIGURE_DEPENDS faults/test_*.cpp)
hrcscan_add_test(NAME hrcscan_physics_fault_tests LABEL physics faults SOURCES ${HRCSCAN_FAULT_PHYSICS_TESTS}
  LIBS hrcscan_sim)
# The MuJoCo engine's own tests (sim/mujoco_physics.hpp) where it is built.
if(HRCSCAN_HAVE_MUJOCO)
  target_compile_definitions(hrcscan_physics_tests PRIVATE HRCSCAN_HAVE_MUJOCO_TESTS)
endif()

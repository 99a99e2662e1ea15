# hrcscan::experiments — what runs sessions in simulation, one folder per concept:
#   run/     one run: scenarios, the scenario run, replay, traces, metrics, output, the live feed
#   study/   many runs compared: batch spec and runner, conditions, gain and mode comparisons,
#            the tuning cost
#   exec/    where runs execute: in parallel here, on Slurm, in a subprocess; run recipes
#   report/  plots and the progress bar
# and the `hrcscan` CLI (cli/, one file per verb) and the live view (live/, on core only).
# The deploy on the real robot is core/deploy/.
file(GLOB HRCSCAN_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS run/*.cpp study/*.cpp exec/*.cpp report/*.cpp)
file(GLOB HRCSCAN_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)

# The robot-only build (HRCSCAN_ROBOT_ONLY): the robot verbs on core/deploy, identification
# and the live view; no hrcscan_experiments (the simulator's runs and studies). The verbs that
# can also collect on the simulator (`--robot sim`) refuse it there, naming the build.
if(HRCSCAN_ROBOT_ONLY)
  # Every CLI source but the simulation's verbs and their options (a new simulation verb goes
  # here too: the robot_only_build test fails on a sim/ or experiments/ include otherwise).
  set(HRCSCAN_ROBOT_CLI_SOURCES ${HRCSCAN_CLI_SOURCES})
  foreach(sim_only verb_batch verb_compare_gains verb_replay verb_report verb_run verb_run_task verb_tune
          verb_verify_physics common_options)
    list(REMOVE_ITEM HRCSCAN_ROBOT_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/${sim_only}.cpp)
  endforeach()
  add_subdirectory(live)
  add_executable(hrcscan ${HRCSCAN_ROBOT_CLI_SOURCES})
  target_compile_definitions(hrcscan PRIVATE HRCSCAN_ROBOT_ONLY=1)
  target_link_libraries(hrcscan PRIVATE hrcscan_deploy hrcscan_identification hrcscan_live hrcscan_warnings)
  install(TARGETS hrcscan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  return()
endif()

set(HRCSCAN_UPPER_LIBS "")
foreach(lib hrcscan_sim hrcscan_identification hrcscan_deploy hrcscan_drivers)
  if(TARGET ${lib})
    list(APPEND HRCSCAN_UPPER_LIBS ${lib})
  endif()
endforeach()

add_library(hrcscan_experiments STATIC ${HRCSCAN_EXPERIMENTS_SOURCES})
add_library(hrcscan::experiments ALIAS hrcscan_experiments)
set_target_properties(hrcscan_experiments PROPERTIES EXPORT_NAME experiments)
target_link_libraries(hrcscan_experiments PUBLIC hrcscan_core ${HRCSCAN_UPPER_LIBS} TBB::tbb
  PRIVATE $<BUILD_INTERFACE:hrcscan_warnings>)
install(TARGETS hrcscan_experiments EXPORT hrcscanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY run study exec report DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrcscan/experiments
  FILES_MATCHING PATTERN "*.hpp")

add_subdirectory(live)
add_executable(hrcscan ${HRCSCAN_CLI_SOURCES})
target_link_libraries(hrcscan PRIVATE hrcscan_experiments hrcscan_live hrcscan_warnings)
install(TARGETS hrcscan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(hrcscan_experiments PRIVATE HRCSCAN_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")

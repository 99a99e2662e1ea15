# hrcscan::experiments — what runs sessions: replay, scenarios, batches,
# metrics, reports, deploy; and the `hrcscan` CLI (one file per verb in cli/).
file(GLOB HRCSCAN_EXPERIMENTS_SOURCES CONFIGURE_DEPENDS *.cpp)
file(GLOB HRCSCAN_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)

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
install(DIRECTORY ./ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrcscan/experiments FILES_MATCHING PATTERN "*.hpp"
  PATTERN cli EXCLUDE PATTERN live EXCLUDE)

add_subdirectory(live)
add_executable(hrcscan ${HRCSCAN_CLI_SOURCES})
target_link_libraries(hrcscan PRIVATE hrcscan_experiments hrcscan_live hrcscan_warnings)
install(TARGETS hrcscan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(hrcscan_experiments PRIVATE HRCSCAN_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")

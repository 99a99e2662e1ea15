# hrcscan::drivers — real hardware on POSIX sockets: the Elite EC controller
# (JSON-RPC 8055 + monitor 8056), the ATI Net F/T (RDT over UDP), the haptic
# UDP packet (HMAC-SHA256 through OpenSSL's libcrypto, linked here only), and the wall clock. Part of core: never Bullet, Ceres or NLopt.
add_library(hrcscan_drivers STATIC
  elite_monitor_frame.cpp
  elite_monitor_reassembler.cpp
  elite_monitor_stream.cpp
  elite_robot.cpp
  elite_rpc_client.cpp
  elite_rpc_reply_scan.cpp
  haptic_key_file.cpp
  haptic_mac.cpp
  haptic_packet.cpp
  haptic_send_thread.cpp
  haptic_udp.cpp
  json_object_framer.cpp
  netft_config_page.cpp
  netft_sensor.cpp
  posix_socket.cpp
  wall_clock.cpp)
add_library(hrcscan::drivers ALIAS hrcscan_drivers)
set_target_properties(hrcscan_drivers PROPERTIES EXPORT_NAME drivers)
target_link_libraries(hrcscan_drivers
  PUBLIC hrcscan_core nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE OpenSSL::Crypto $<BUILD_INTERFACE:hrcscan_warnings>)

install(TARGETS hrcscan_drivers EXPORT hrcscanTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES
  byte_order.hpp elite_monitor_frame.hpp elite_monitor_reassembler.hpp elite_monitor_stream.hpp elite_robot.hpp elite_rpc_client.hpp
  haptic_key_file.hpp haptic_mac.hpp haptic_packet.hpp haptic_send_thread.hpp haptic_udp.hpp json_object_framer.hpp netft_config_page.hpp netft_sensor.hpp posix_socket.hpp wall_clock.hpp
  HAPTIC_PACKET.md
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hrcscan/core/drivers)

# The Touch / Touch X bridge: only where OpenHaptics is installed.
include(CheckIncludeFileCXX)
check_include_file_cxx(HD/hd.h HRCSCAN_HAVE_OPENHAPTICS)
if(HRCSCAN_HAVE_OPENHAPTICS)
  find_library(HRCSCAN_OPENHAPTICS_HD NAMES HD)
  if(HRCSCAN_OPENHAPTICS_HD)
    add_executable(hrcscan_touch_bridge touch_bridge.cpp)
    target_link_libraries(hrcscan_touch_bridge PRIVATE hrcscan_drivers ${HRCSCAN_OPENHAPTICS_HD} hrcscan_warnings)
    install(TARGETS hrcscan_touch_bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  else()
    message(STATUS "hrcscan: HD/hd.h found but not libHD: the Touch bridge is not built")
  endif()
else()
  message(STATUS "hrcscan: OpenHaptics (HD/hd.h) not found: the Touch bridge is not built")
endif()

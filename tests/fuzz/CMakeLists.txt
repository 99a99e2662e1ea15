# libFuzzer harnesses, one per parser that sees bytes from outside (the network or a
# file): built only with HRCSCAN_FUZZ=ON (clang), run by scripts/fuzz.
#
# Adding a harness: tests/fuzz/fuzz_NAME.cpp (defining LLVMFuzzerTestOneInput), its
# seeds in tests/fuzz/corpus/NAME/, and one line below. SOURCES: files from outside
# core that the parser lives in (identification/: built here alone, without the rest of
# that library); LIBS: core's own libraries beyond drivers (deploy).
function(hrcscan_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARG_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE hrcscan_drivers ${ARG_LIBS} hrcscan_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE HRCSCAN_DATA_DIR="${HRCSCAN_DATA_DIR}")
endfunction()

hrcscan_add_fuzzer(haptic_packet)
hrcscan_add_fuzzer(haptic_packet_v2)
hrcscan_add_fuzzer(haptic_receiver_v1)
hrcscan_add_fuzzer(rdt_record)
hrcscan_add_fuzzer(elite_monitor_frame)
hrcscan_add_fuzzer(monitor_reassembly)
hrcscan_add_fuzzer(json_framer)
hrcscan_add_fuzzer(rpc_reply)
hrcscan_add_fuzzer(rpc_reply_scan)
hrcscan_add_fuzzer(netft_config_page)
hrcscan_add_fuzzer(controller_config)
hrcscan_add_fuzzer(parameters)
hrcscan_add_fuzzer(robot_timing)
hrcscan_add_fuzzer(deploy_config LIBS hrcscan_deploy)
hrcscan_add_fuzzer(csv_table SOURCES ${PROJECT_SOURCE_DIR}/identification/calibration_samples.cpp
  ${PROJECT_SOURCE_DIR}/identification/friction_samples.cpp ${PROJECT_SOURCE_DIR}/identification/sample_columns.cpp)
hrcscan_add_fuzzer(tick_log)
hrcscan_add_fuzzer(urdf)

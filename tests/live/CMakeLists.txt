# ctest -L live: the live view. Frames, token, endpoint and log reading (pure), the
# server against an HTTP client, the CLI's bad input, and the page in headless
# Chromium during a simulated run (not in the sanitizer build: a real-time run there
# is a different program's timing). Without Chromium: a failure in CI (CI=true), else skipped.
hrcscan_add_test(NAME hrcscan_live_tests LABEL live
  SOURCES test_live_frame.cpp test_live_server.cpp LIBS hrcscan_live PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json)
# Issue 23 item 5, also `ctest -L security`: the Host check (DNS rebinding), idle and slow
# clients, the bounded connections and the descriptors left to the rest of the process.
hrcscan_add_test(NAME hrcscan_live_security_tests LABEL "live;security"
  SOURCES test_live_security.cpp LIBS hrcscan_live)

add_test(NAME live.cli_bad_input
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_live_cli.sh $<TARGET_FILE:hrcscan> ${CMAKE_CURRENT_SOURCE_DIR}/data
          ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(live.cli_bad_input PROPERTIES LABELS live TIMEOUT 120)

if(NOT HRCSCAN_SANITIZE)
  add_test(NAME live.browser
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_live_browser.py $<TARGET_FILE:hrcscan>
            ${CMAKE_CURRENT_SOURCE_DIR}/data/stop_scenario.yaml ${CMAKE_BINARY_DIR}/test-artifacts/live)
  set_tests_properties(live.browser PROPERTIES LABELS live TIMEOUT 180 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()

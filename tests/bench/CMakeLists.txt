# build/bin/hrcscan_bench: Google Benchmark targets for the hot paths (one file per area).
find_package(benchmark REQUIRED)
file(GLOB HRCSCAN_BENCH_SOURCES CONFIGURE_DEPENDS bench_*.cpp)
add_executable(hrcscan_bench ${HRCSCAN_BENCH_SOURCES})
target_link_libraries(hrcscan_bench PRIVATE hrcscan_experiments benchmark::benchmark benchmark::benchmark_main
  hrcscan_warnings)
target_compile_definitions(hrcscan_bench PRIVATE HRCSCAN_DATA_DIR="${HRCSCAN_DATA_DIR}")

# Tick lateness of `hrcscan deploy` against the emulators, without and with --realtime (60 s each).
if(TARGET hrcscan_emulators AND TARGET hrcscan)
  add_executable(hrcscan_tick_lateness_bench deploy_tick_lateness.cpp)
  target_link_libraries(hrcscan_tick_lateness_bench PRIVATE hrcscan_emulators benchmark::benchmark
    benchmark::benchmark_main hrcscan_warnings)
  target_compile_definitions(hrcscan_tick_lateness_bench PRIVATE HRCSCAN_DATA_DIR="${HRCSCAN_DATA_DIR}"
    HRCSCAN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  add_dependencies(hrcscan_tick_lateness_bench hrcscan)
endif()

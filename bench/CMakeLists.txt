# Google Benchmark programs (speed is never a unit test: the machines are shared).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(bench_sources)
  add_executable(furrow_benchmarks ${bench_sources})
  target_link_libraries(furrow_benchmarks PRIVATE furrow_app benchmark::benchmark_main)
endif()

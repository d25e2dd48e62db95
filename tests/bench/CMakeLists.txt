# Google Benchmark executables: one per tests/bench/bench_*.cpp, linked to skinbot_lib.
# They report timings only and never gate CI (run them with `make bench`).
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE skinbot_lib benchmark::benchmark)
endforeach()

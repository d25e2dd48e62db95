# Google Benchmark executables: every tests/bench/bench_*.cpp becomes one executable of the same
# name. Benchmarks never gate CI on an absolute time; run them by hand, e.g.
#   build/tests/bench/bench_bullet_peer --benchmark_counters_tabular=true
file(GLOB SKINBOT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SKINBOT_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE skinbot_lib benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  if(TARGET skinbot_bullet_peer)
    target_link_libraries(${name} PRIVATE skinbot_bullet_peer)
    target_compile_definitions(${name} PRIVATE SKINBOT_HAVE_BULLET_PEER=1)
  endif()
endforeach()

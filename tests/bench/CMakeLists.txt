# One Google Benchmark executable per tests/bench/bench_*.cpp (named after the file), linked to
# skinbot_lib and benchmark::benchmark, with tests/ on the include path for shared fixtures and
# the Bullet peer (tests/peers) linked in. Extra dependencies of bench_<name>.cpp go in
# bench_<name>.deps.cmake (target name: ${exe}). Benchmarks report times; they never gate CI.
#   make bench   or   build/tests/bench/bench_bullet_peer --benchmark_counters_tabular=true
file(GLOB SKINBOT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SKINBOT_BENCH_SOURCES})
  get_filename_component(exe ${src} NAME_WE)
  add_executable(${exe} ${src})
  target_link_libraries(${exe} PRIVATE skinbot_lib benchmark::benchmark)
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${exe} PRIVATE SKINBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(TARGET skinbot_bullet_peer)
    target_link_libraries(${exe} PRIVATE skinbot_bullet_peer)
    target_compile_definitions(${exe} PRIVATE SKINBOT_HAVE_BULLET_PEER=1)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${exe}.deps.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${exe}.deps.cmake)
  endif()
endforeach()

# One GoogleTest executable per top-level tests/ folder; the files below it mirror src/ path for
# path (tests/physics/fem/neo_hookean_test.cpp tests src/physics/fem/neo_hookean.cpp), and
# tests/pipeline runs the commands end to end. Fixtures (*.h) sit next to their tests and are
# included from tests/ ("physics/coupling/leg_fixture.h"); tests/<folder>/deps.cmake adds what
# one folder's executables need besides skinbot_lib.
# Files named *_heavy_test.cpp go into a second executable per folder, labelled "heavy":
# they run at a reduced default size in CI and at full size with SKINBOT_FULL=1.
# The start order of `ctest -j` on a fresh build directory: ctest starts the tests it knows to be
# long first, and a fresh clone knows none (scripts/update_test_costs.sh explains and refreshes).
set(_skinbot_cost_data ${PROJECT_BINARY_DIR}/Testing/Temporary/CTestCostData.txt)
if(NOT EXISTS ${_skinbot_cost_data} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ctest_costs.txt)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/ctest_costs.txt ${_skinbot_cost_data} COPYONLY)
endif()

set(SKINBOT_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(SKINBOT_GOLDEN_DIR ${CMAKE_CURRENT_SOURCE_DIR}/golden)

# Peer simulations (independent engines) used by tests and benchmarks; before the bench folder.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/peers/CMakeLists.txt)
  add_subdirectory(peers)
endif()

file(GLOB TEST_DIRS LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${TEST_DIRS})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} OR dir STREQUAL "data" OR dir STREQUAL "golden" OR dir STREQUAL "bench"
     OR dir STREQUAL "peers")
    continue()
  endif()
  file(GLOB_RECURSE all_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  set(light_src)
  set(heavy_src)
  foreach(f ${all_src})
    if(f MATCHES "_heavy_test\\.cpp$")
      list(APPEND heavy_src ${f})
    else()
      list(APPEND light_src ${f})
    endif()
  endforeach()
  foreach(kind light heavy)
    if(kind STREQUAL "light")
      set(srcs ${light_src})
      set(exe test_${dir})
    else()
      set(srcs ${heavy_src})
      set(exe test_${dir}_heavy)
    endif()
    if(NOT srcs)
      continue()
    endif()
    add_executable(${exe} ${srcs})
    # Only the layers a test calls are loaded: every test is its own process (ctest runs each
    # discovered test alone), and loading the report layer's OpenCV (imgcodecs, videoio) and
    # OSMesa pulls in 276 shared libraries, 0.4 s CPU per process. With --as-needed the core,
    # mesh, physics, motion and design tests no longer load them. libstdc++ comes first on the
    # link line: every layer library also exports the std::string members it instantiates
    # (C++20), and the first library that defines a symbol the test needs becomes needed.
    target_link_libraries(${exe} PRIVATE stdc++ skinbot_lib GTest::gtest GTest::gtest_main
                          GTest::gmock)
    target_link_options(${exe} PRIVATE -Wl,--as-needed)
    target_compile_definitions(${exe} PRIVATE
      SKINBOT_TEST_DATA_DIR="${SKINBOT_TEST_DATA_DIR}"
      SKINBOT_GOLDEN_DIR="${SKINBOT_GOLDEN_DIR}"
      SKINBOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      SKINBOT_BINARY="$<TARGET_FILE:skinbot>")
    target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    add_dependencies(${exe} skinbot)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/deps.cmake)
      include(${CMAKE_CURRENT_SOURCE_DIR}/${dir}/deps.cmake)
    endif()
    # One ctest entry per test suite (tests/discover_suites.cmake says why), labelled
    # "<folder>;light|heavy" (ctest -L heavy, -LE heavy), listed after every build of the
    # executable. OpenBLAS threads come from the caller's environment (make test sets
    # OPENBLAS_NUM_THREADS).
    set(suites_file ${CMAKE_CURRENT_BINARY_DIR}/${exe}_suites.cmake)
    string(REGEX REPLACE "^test_" "" entry_prefix ${exe})
    add_custom_command(TARGET ${exe} POST_BUILD
      COMMAND ${CMAKE_COMMAND} -D EXE=$<TARGET_FILE:${exe}> -D NAME=${entry_prefix}
              -D OUT=${suites_file} -D WORKDIR=${CMAKE_CURRENT_BINARY_DIR}
              -D LABELS=${dir},${kind}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/discover_suites.cmake
      BYPRODUCTS ${suites_file}
      VERBATIM)
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${exe}_include.cmake
      "if(EXISTS \"${suites_file}\")\n"
      "  include(\"${suites_file}\")\n"
      "else()\n"
      "  add_test(${exe}_NOT_BUILT ${exe}_NOT_BUILT)\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
                 ${CMAKE_CURRENT_BINARY_DIR}/${exe}_include.cmake)
  endforeach()
endforeach()

if(SKINBOT_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench)
  add_subdirectory(bench)
endif()

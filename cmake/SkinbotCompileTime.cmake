# Compile-time measures: a clean build and the tests inside the CI budget (15 minutes on the
# 2-core CI machine, issue 9). They change compile flags only, never what is built or tested,
# and lower optimisation only where the run time does not matter:
#
#  1. Test executables (test_*) compile at -O1 and share one precompiled header (GoogleTest,
#     Eigen, nlohmann-json, the standard library). Their own code is assertions and fixtures;
#     the code under test is in the libraries, still at -O3. Measured on this machine for
#     tests/design/fabrication_mold_test.cpp: 10.9 s at -O3, 6.9 s at -O1 with the header.
#  2. Library code whose run time does not matter (SKINBOT_LOW_OPT_DIRS: the command line, the
#     command drivers and their reports, scene builders, file readers and writers, PDF layout,
#     plots) compiles at -O1: about 20% less compile time for these translation units
#     (pipeline/design_report.cpp: 11.5 s -> 9.2 s). The numerical layers (mesh, physics,
#     design, motion) and the per-pixel report code (render, imgdiff, video, image) keep -O3.
#  3. Library targets get one precompiled header each (Eigen and the standard library, the
#     headers most of their sources parse: about 3 s CPU per source at -O3 without it).
#  4. Test executables are unity builds (SKINBOT_TEST_UNITY_BATCH sources per translation
#     unit, 6 by default): a test file's gtest and Eigen instantiations are compiled once per
#     batch. test_physics (20 files), CPU s: 251 one file each -> 149 in 4 unity units. A test
#     file's helpers in `namespace {}` therefore share a translation unit with its neighbours':
#     give them names of their own or put them in a fixture header (tests/pipeline/
#     cli_short_names.h, tests/physics/multibody/test_models.h); a clash is a compile error.
#
#  5. Library targets are unity builds too (SKINBOT_SRC_UNITY_BATCH sources per translation
#     unit, 8 by default; the sources that include CGAL one unit per library). CPU s, one
#     source per unit (with 3.) -> unity, measured under load: skinbot_physics 151 -> 125; the
#     CGAL sources of skinbot_mesh (mesh_repair, mesh_boolean, remesh, mesh_distance) 164 as one
#     unit (242 one each in an earlier profile); all library sources 706 (1190 one each,
#     before 3.). As for the tests, helpers in `namespace {}` need names of their own (shared
#     constants live in core/, e.g. core/units.h).
#
# 1 and 2 apply to optimised builds (Release, RelWithDebInfo) only; a Debug build keeps -O0.
# SKINBOT_FAST_BUILD=OFF builds everything with the build type's flags.
#
# Call skinbot_apply_compile_time_measures() once, after every target is defined (end of the
# top-level CMakeLists.txt): it finds the targets by folder, so it follows the library split
# (one target or one per layer) without naming them.

option(SKINBOT_FAST_BUILD
       "Compile tests and run-time-insensitive code at -O1, tests with a precompiled header" ON)

set(SKINBOT_LOW_OPT_DIRS cli pipeline scenes io report/pdf report/plot report/format_quantity
    CACHE STRING "Folders under src/ (or single files without .cpp) compiled at -O1 by SKINBOT_FAST_BUILD")

set(SKINBOT_SRC_UNITY_BATCH 8 CACHE STRING
    "Library sources compiled together per translation unit by SKINBOT_FAST_BUILD (0: one each)")

set(SKINBOT_TEST_UNITY_BATCH 6 CACHE STRING
    "Test sources compiled together per translation unit by SKINBOT_FAST_BUILD (0: one each)")

# Headers most library sources include (Eigen through core/types.h; parsed once per library
# into its precompiled header). No CGAL, OpenCV, OpenGL, Ipopt or libharu header: those stay in
# the .cpp files that use them.
set(SKINBOT_SRC_PCH_HEADERS
    <Eigen/Core> <Eigen/Geometry> <Eigen/SparseCore> <algorithm> <array> <cmath> <cstdio>
    <filesystem> <functional> <limits> <map> <memory> <numbers> <optional> <sstream> <string>
    <string_view> <utility> <vector>)

# Headers nearly every test includes (parsed once into the precompiled header).
set(SKINBOT_TEST_PCH_HEADERS
    <gtest/gtest.h> <Eigen/Core> <Eigen/Dense> <Eigen/Geometry> <Eigen/Sparse>
    <nlohmann/json.hpp> <algorithm> <array> <chrono> <cmath> <cstdio> <filesystem> <fstream>
    <functional> <map> <memory> <numbers> <optional> <random> <set> <sstream> <string>
    <unordered_map> <vector>)

# Every buildsystem target defined in `dir` and the folders below it.
function(_skinbot_targets_below dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    _skinbot_targets_below(${sub} below)
    list(APPEND targets ${below})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# One precompiled header of `ARGN` for the executables among `targets`: built with the first
# (in name order), reused by the others.
function(_skinbot_share_pch targets)
  list(SORT targets)
  set(owner)
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "EXECUTABLE")
      continue()
    endif()
    if(NOT owner)
      set(owner ${t})
      target_precompile_headers(${t} PRIVATE ${ARGN})
    else()
      target_precompile_headers(${t} REUSE_FROM ${owner})
    endif()
  endforeach()
endfunction()

function(skinbot_apply_compile_time_measures)
  if(NOT SKINBOT_FAST_BUILD OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    return()
  endif()
  set(low_opt $<$<CONFIG:Release,RelWithDebInfo>:-O1>)

  # 2. Run-time-insensitive library sources.
  set(dir_regex)
  foreach(d IN LISTS SKINBOT_LOW_OPT_DIRS)
    list(APPEND dir_regex "${d}/" "${d}\\.cpp$")
  endforeach()
  list(JOIN dir_regex "|" dir_regex)
  _skinbot_targets_below(${PROJECT_SOURCE_DIR}/src src_targets)
  foreach(t IN LISTS src_targets)
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      continue()
    endif()
    get_target_property(t_dir ${t} SOURCE_DIR)
    get_target_property(sources ${t} SOURCES)
    set(low)
    set(all_low TRUE)
    foreach(s IN LISTS sources)
      get_filename_component(abs ${s} ABSOLUTE BASE_DIR ${t_dir})
      file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/src ${abs})
      if(rel MATCHES "^(${dir_regex})")
        list(APPEND low ${abs})
      elseif(rel MATCHES "\\.cpp$")
        set(all_low FALSE)
      endif()
    endforeach()
    # A target whose sources are all run-time-insensitive (a whole layer: cli, pipeline, io,
    # scenes) gets -O1 as a target option, so that its sources can still share unity
    # translation units (5.); CMake compiles a source with its own options alone.
    if(low AND all_low)
      target_compile_options(${t} PRIVATE ${low_opt})
    else()
      foreach(abs IN LISTS low)
        set_property(SOURCE ${abs} TARGET_DIRECTORY ${t} APPEND PROPERTY COMPILE_OPTIONS ${low_opt})
      endforeach()
    endif()
  endforeach()

  # 3. Library sources: one precompiled header per target (a -O1 source may use the -O3
  #    header: GCC accepts it while __OPTIMIZE__ is defined in both).
  foreach(t IN LISTS src_targets)
    get_target_property(type ${t} TYPE)
    if(type MATCHES "^(SHARED_LIBRARY|STATIC_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
      target_precompile_headers(${t} PRIVATE ${SKINBOT_SRC_PCH_HEADERS})
    endif()
  endforeach()

  # 5. Library targets as unity builds: SKINBOT_SRC_UNITY_BATCH sources per translation unit,
  #    except that the sources including CGAL headers are one unit of their own per target
  #    (they parse the same CGAL headers and instantiate the same Surface_mesh, AABB tree and
  #    polygon-mesh-processing templates) and the others are batched (UNITY_GROUP per batch).
  if(SKINBOT_SRC_UNITY_BATCH GREATER 0)
    foreach(t IN LISTS src_targets)
      get_target_property(type ${t} TYPE)
      if(NOT type MATCHES "^(SHARED_LIBRARY|STATIC_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
        continue()
      endif()
      get_target_property(t_dir ${t} SOURCE_DIR)
      get_target_property(sources ${t} SOURCES)
      set(n 0)
      foreach(s IN LISTS sources)
        if(NOT s MATCHES "\\.cpp$")
          continue()
        endif()
        get_filename_component(abs ${s} ABSOLUTE BASE_DIR ${t_dir})
        file(STRINGS ${abs} cgal_includes REGEX "^#include <CGAL/" LIMIT_COUNT 1)
        if(cgal_includes)
          set(group cgal)
        else()
          math(EXPR group "${n} / ${SKINBOT_SRC_UNITY_BATCH}")
          math(EXPR n "${n} + 1")
        endif()
        set_property(SOURCE ${abs} TARGET_DIRECTORY ${t} PROPERTY UNITY_GROUP ${group})
      endforeach()
      set_target_properties(${t} PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
    endforeach()
  endif()

  if(NOT EXISTS ${PROJECT_SOURCE_DIR}/tests)
    return()
  endif()
  _skinbot_targets_below(${PROJECT_SOURCE_DIR}/tests test_targets)

  # 6. Benchmark executables (one source each, -O3: they measure speed): one shared precompiled
  #    header (Google Benchmark, Eigen, the standard library), built with the first one.
  set(bench_targets ${test_targets})
  list(FILTER bench_targets INCLUDE REGEX "^bench_")
  _skinbot_share_pch("${bench_targets}" <benchmark/benchmark.h> <Eigen/Dense>
                     ${SKINBOT_SRC_PCH_HEADERS})

  # 1. Test executables: -O1 and one shared precompiled header (built with the first one).
  if(NOT TARGET GTest::gtest)
    return()
  endif()
  list(FILTER test_targets INCLUDE REGEX "^test_")
  foreach(t IN LISTS test_targets)
    get_target_property(type ${t} TYPE)
    if(NOT type STREQUAL "EXECUTABLE")
      continue()
    endif()
    target_compile_options(${t} PRIVATE ${low_opt})
    if(SKINBOT_TEST_UNITY_BATCH GREATER 0)
      set_target_properties(${t} PROPERTIES UNITY_BUILD ON
                            UNITY_BUILD_BATCH_SIZE ${SKINBOT_TEST_UNITY_BATCH})
    endif()
  endforeach()
  _skinbot_share_pch("${test_targets}" ${SKINBOT_TEST_PCH_HEADERS})
endfunction()

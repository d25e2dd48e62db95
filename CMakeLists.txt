cmake_minimum_required(VERSION 3.22)
project(skinbot VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Computational design of skinned quadruped robots")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SKINBOT_BUILD_TESTS "Build the test suite" ON)
option(SKINBOT_BUILD_BENCH "Build the Google Benchmark executables" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SkinbotDependencies)
include(GNUInstallDirs)

add_subdirectory(src)
if(SKINBOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Compile-time measures for the CI budget (cmake/SkinbotCompileTime.cmake): tests at -O1 with one
# shared precompiled header, run-time-insensitive library code at -O1. After every target.
include(SkinbotCompileTime)
skinbot_apply_compile_time_measures()

# Install, the exported CMake package (skinbot::skinbot, skinbot::cli) and the Debian package.
include(SkinbotInstall)

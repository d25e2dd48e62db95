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

# ---- package config so another project can find_package(skinbot) ----
include(CMakePackageConfigHelpers)
install(TARGETS skinbot_lib ${SKINBOT_LAYER_LIBRARIES} skinbot EXPORT skinbotTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/skinbot
        FILES_MATCHING PATTERN "*.h")
install(EXPORT skinbotTargets NAMESPACE skinbot::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skinbot)
configure_package_config_file(cmake/skinbotConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/skinbotConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skinbot)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/skinbotConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/skinbotConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/skinbotConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skinbot)
# robots/cow holds a third-party mesh of unknown licence (robots/cow/ORIGIN.md): it is for tests
# and stays out of any installed package.
install(DIRECTORY robots report_templates DESTINATION ${CMAKE_INSTALL_DATADIR}/skinbot
        REGEX "/robots/cow$" EXCLUDE)

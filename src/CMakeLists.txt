# libskinbot: every .cpp under src/ except the command line.
# Sources are globbed per stage folder so a new algorithm file pair needs no CMake edit.
file(GLOB_RECURSE SKINBOT_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesh/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/design/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/physics/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/motion/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp)

configure_file(core/build_config.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/build_config.h @ONLY)

add_library(skinbot_lib SHARED ${SKINBOT_SOURCES})
set_target_properties(skinbot_lib PROPERTIES OUTPUT_NAME skinbot EXPORT_NAME skinbot)
add_library(skinbot::skinbot ALIAS skinbot_lib)
target_include_directories(skinbot_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/skinbot>)
target_compile_options(skinbot_lib PRIVATE -Wall -Wextra -Wno-unused-parameter)
target_link_options(skinbot_lib PRIVATE -Wl,--no-undefined)
target_link_libraries(skinbot_lib
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE PkgConfig::IPOPT skinbot_cholmod PkgConfig::OSMESA
          skinbot_opencv skinbot_hpdf CGAL::CGAL tomlplusplus::tomlplusplus
)
target_link_libraries(skinbot_lib PUBLIC nlohmann_json::nlohmann_json)
target_include_directories(skinbot_lib PRIVATE ${CLI11_INCLUDE_DIR} ${MUSTACHE_INCLUDE_DIR})

add_executable(skinbot cli/main.cpp)
target_link_libraries(skinbot PRIVATE skinbot_lib)
target_include_directories(skinbot PRIVATE ${CLI11_INCLUDE_DIR})

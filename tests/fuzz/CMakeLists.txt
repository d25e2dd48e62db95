# libFuzzer targets for every reader of outside input (issue 16). A separate CMake project,
# configured by `make fuzz` into build-fuzz/ with clang (Debian's clang + libfuzzer-14-dev):
#
#   cmake -S tests/fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
#         -DSKINBOT_GCC_BUILD=build
#
# Only the reader sources are compiled here, instrumented (-fsanitize=fuzzer,address,undefined):
# io (mesh_io, config, atomic_file), the TOML validation (design/robot_spec, motor_override,
# motion/motion_spec, pipeline/scenario), the CSV reader (pipeline/joint_targets) and the PNG
# reader (report/image). toml++ is compiled header-only so its parser is instrumented too.
# The robot and scenario targets call into the rest of the project (template embedding,
# variants) through the gcc-built libraries of SKINBOT_GCC_BUILD: the instrumented copies
# defined in the executable take precedence over the libraries' for the reader code.
cmake_minimum_required(VERSION 3.20)
project(skinbot_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

get_filename_component(SKINBOT_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(SKINBOT_GCC_BUILD ${SKINBOT_ROOT}/build CACHE PATH "gcc build of skinbot (its libraries)")
get_filename_component(SKINBOT_GCC_BUILD ${SKINBOT_GCC_BUILD} ABSOLUTE BASE_DIR ${SKINBOT_ROOT})
set(SKINBOT_SRC ${SKINBOT_ROOT}/src)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(OPENCV_CORE opencv_core REQUIRED)
find_library(OPENCV_IMGPROC opencv_imgproc REQUIRED)
find_library(OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)

set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
    -fno-sanitize=vptr -fno-omit-frame-pointer)
add_compile_options(${FUZZ_FLAGS})
add_link_options(${FUZZ_FLAGS})
include_directories(${SKINBOT_SRC} ${SKINBOT_GCC_BUILD}/src/generated ${CMAKE_CURRENT_SOURCE_DIR})
add_compile_definitions(TOML_HEADER_ONLY=1 SKINBOT_SOURCE_DIR="${SKINBOT_ROOT}")
link_libraries(Eigen3::Eigen nlohmann_json::nlohmann_json)

# The instrumented reader code, one object library per group.
add_library(fuzz_io OBJECT ${SKINBOT_SRC}/io/mesh_io.cpp ${SKINBOT_SRC}/io/atomic_file.cpp
            ${SKINBOT_SRC}/io/input_limits.cpp ${SKINBOT_SRC}/io/config.cpp)
add_library(fuzz_toml OBJECT ${SKINBOT_SRC}/design/robot_spec.cpp
            ${SKINBOT_SRC}/design/motor_override.cpp ${SKINBOT_SRC}/motion/motion_spec.cpp
            ${SKINBOT_SRC}/pipeline/scenario.cpp ${SKINBOT_SRC}/pipeline/joint_targets.cpp)

foreach(fmt obj stl ply off)
  add_executable(fuzz_${fmt} fuzz_${fmt}.cpp $<TARGET_OBJECTS:fuzz_io>)
endforeach()
add_executable(fuzz_targets_csv fuzz_targets_csv.cpp $<TARGET_OBJECTS:fuzz_io>
               ${SKINBOT_SRC}/pipeline/joint_targets.cpp)
add_executable(fuzz_png fuzz_png.cpp $<TARGET_OBJECTS:fuzz_io> ${SKINBOT_SRC}/report/image.cpp)
target_include_directories(fuzz_png SYSTEM PRIVATE ${OPENCV_INCLUDE_DIR})
target_link_libraries(fuzz_png PRIVATE ${OPENCV_CORE} ${OPENCV_IMGPROC} ${OPENCV_IMGCODECS})

# robot and scenario: the rest of the project from the gcc build's shared libraries.
set(gcc_libs)
foreach(layer pipeline scenes motion design report io physics mesh core)
  list(APPEND gcc_libs ${SKINBOT_GCC_BUILD}/src/libskinbot_${layer}.so)
endforeach()
foreach(t robot scenario)
  add_executable(fuzz_${t} fuzz_${t}.cpp $<TARGET_OBJECTS:fuzz_io> $<TARGET_OBJECTS:fuzz_toml>)
  target_link_libraries(fuzz_${t} PRIVATE ${gcc_libs})
  set_target_properties(fuzz_${t} PROPERTIES BUILD_RPATH ${SKINBOT_GCC_BUILD}/src)
endforeach()

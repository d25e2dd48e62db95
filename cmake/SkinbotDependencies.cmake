# Finds every dependency and fails early naming the Debian package to install.
# Run scripts/install_deps.sh (or `make deps`) to install them all.

function(skinbot_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR
      "skinbot: ${what} not found. Install the Debian package '${package}' "
      "(or run scripts/install_deps.sh, which installs every dependency).")
  endif()
endfunction()

find_package(PkgConfig)
skinbot_require(PKG_CONFIG_FOUND "pkg-config" "pkg-config")

find_package(Eigen3 3.3 QUIET NO_MODULE)
skinbot_require(Eigen3_FOUND "Eigen3" "libeigen3-dev")

pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
skinbot_require(IPOPT_FOUND "Ipopt" "coinor-libipopt-dev")

# SuiteSparse CHOLMOD (Debian 12 ships no CMake config for 5.x; find by hand).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSE_CONFIG_LIBRARY)
  set(CHOLMOD_FOUND TRUE)
endif()
skinbot_require(CHOLMOD_FOUND "SuiteSparse CHOLMOD" "libsuitesparse-dev")
add_library(skinbot_cholmod INTERFACE)
target_include_directories(skinbot_cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(skinbot_cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})

pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
skinbot_require(OSMESA_FOUND "OSMesa" "libosmesa6-dev")

# OpenCV: Debian's per-module -dev packages ship no CMake config (only the big
# libopencv-dev meta package does), so find the four modules by hand.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
set(OpenCV_LIBS)
set(OpenCV_FOUND TRUE)
foreach(m core imgproc imgcodecs videoio)
  find_library(OPENCV_${m}_LIBRARY opencv_${m})
  if(NOT OPENCV_${m}_LIBRARY)
    set(OpenCV_FOUND FALSE)
  endif()
  list(APPEND OpenCV_LIBS ${OPENCV_${m}_LIBRARY})
endforeach()
if(NOT OPENCV_INCLUDE_DIR)
  set(OpenCV_FOUND FALSE)
endif()
skinbot_require(OpenCV_FOUND "OpenCV (core, imgproc, imgcodecs, videoio)"
  "libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev")
add_library(skinbot_opencv INTERFACE)
target_include_directories(skinbot_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
target_link_libraries(skinbot_opencv INTERFACE ${OpenCV_LIBS})

# libharu 2.3 has no CMake config or pkg-config file.
find_path(HPDF_INCLUDE_DIR hpdf.h)
find_library(HPDF_LIBRARY hpdf)
if(HPDF_INCLUDE_DIR AND HPDF_LIBRARY)
  set(HPDF_FOUND TRUE)
endif()
skinbot_require(HPDF_FOUND "libharu" "libhpdf-dev")
add_library(skinbot_hpdf INTERFACE)
target_include_directories(skinbot_hpdf INTERFACE ${HPDF_INCLUDE_DIR})
target_link_libraries(skinbot_hpdf INTERFACE ${HPDF_LIBRARY})

find_package(CGAL QUIET)
skinbot_require(CGAL_FOUND "CGAL" "libcgal-dev")

find_package(tomlplusplus QUIET)
if(NOT tomlplusplus_FOUND)
  find_path(TOMLPP_INCLUDE_DIR toml++/toml.h)
  if(TOMLPP_INCLUDE_DIR)
    set(tomlplusplus_FOUND TRUE)
    add_library(tomlplusplus::tomlplusplus INTERFACE IMPORTED)
    target_include_directories(tomlplusplus::tomlplusplus INTERFACE ${TOMLPP_INCLUDE_DIR})
  endif()
endif()
skinbot_require(tomlplusplus_FOUND "toml++" "libtomlplusplus-dev")

find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
skinbot_require(CLI11_INCLUDE_DIR "CLI11" "libcli11-dev")

find_path(MUSTACHE_INCLUDE_DIR mustache.hpp PATH_SUFFIXES kainjow)
skinbot_require(MUSTACHE_INCLUDE_DIR "kainjow mustache" "libkainjow-mustache-dev")

find_package(nlohmann_json 3 QUIET)
skinbot_require(nlohmann_json_FOUND "nlohmann-json" "nlohmann-json3-dev")

find_package(Threads REQUIRED)

# Fonts for PDF reports and plots.
find_file(SKINBOT_FONT_REGULAR DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu)
find_file(SKINBOT_FONT_BOLD DejaVuSans-Bold.ttf PATHS /usr/share/fonts/truetype/dejavu)
find_file(SKINBOT_FONT_MONO DejaVuSansMono.ttf PATHS /usr/share/fonts/truetype/dejavu)
skinbot_require(SKINBOT_FONT_REGULAR "DejaVu fonts" "fonts-dejavu-core")

# Independent checkers (tests only).
if(SKINBOT_BUILD_TESTS)
  find_package(GTest QUIET)
  skinbot_require(GTest_FOUND "GoogleTest" "libgtest-dev libgmock-dev")
  # MuJoCo 2.2's CMake config needs qhull's to load.
  find_package(Qhull QUIET)
  find_package(mujoco QUIET)
  if(NOT mujoco_FOUND)
    find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
    find_library(MUJOCO_LIBRARY mujoco)
    if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
      set(mujoco_FOUND TRUE)
      add_library(mujoco::mujoco INTERFACE IMPORTED)
      target_include_directories(mujoco::mujoco INTERFACE ${MUJOCO_INCLUDE_DIR})
      target_link_libraries(mujoco::mujoco INTERFACE ${MUJOCO_LIBRARY})
    endif()
  endif()
  skinbot_require(mujoco_FOUND "MuJoCo" "libmujoco-dev libqhull-dev")
  find_package(Bullet QUIET)
  skinbot_require(BULLET_FOUND "Bullet" "libbullet-dev")
endif()
if(SKINBOT_BUILD_BENCH)
  find_package(benchmark QUIET)
  skinbot_require(benchmark_FOUND "Google Benchmark" "libbenchmark-dev")
endif()

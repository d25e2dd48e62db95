# Extra definitions of the install tests (included per test executable; target ${exe}): the
# build tree to install from, the CMake and CPack it was configured with, the compiler for the
# consumer project, and urdfdom's check_urdf for the installed design's URDF.
find_program(SKINBOT_CHECK_URDF check_urdf)
if(NOT SKINBOT_CHECK_URDF)
  message(FATAL_ERROR "skinbot: check_urdf not found (the install test parses the URDF with it). "
                      "Install the Debian package 'liburdfdom-tools' (or run scripts/install_deps.sh).")
endif()
target_compile_definitions(${exe} PRIVATE
  SKINBOT_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SKINBOT_CMAKE="${CMAKE_COMMAND}"
  SKINBOT_CPACK="${CMAKE_CPACK_COMMAND}"
  SKINBOT_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
  SKINBOT_CHECK_URDF="${SKINBOT_CHECK_URDF}"
  SKINBOT_VERSION="${PROJECT_VERSION}")

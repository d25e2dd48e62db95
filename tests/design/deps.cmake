# Extra dependencies of the design tests (included per test executable; target ${exe}).
# The URDF with geometry (design/urdf_geometry) is checked by independent readers: MuJoCo 2.2
# loads it, urdfdom's check_urdf parses it.
if(TARGET mujoco::mujoco)
  target_link_libraries(${exe} PRIVATE mujoco::mujoco)
endif()
find_program(SKINBOT_CHECK_URDF check_urdf)
if(NOT SKINBOT_CHECK_URDF)
  message(FATAL_ERROR "skinbot: check_urdf not found (the design tests parse the URDF with it). "
                      "Install the Debian package 'liburdfdom-tools' (or run scripts/install_deps.sh).")
endif()
target_compile_definitions(${exe} PRIVATE SKINBOT_CHECK_URDF="${SKINBOT_CHECK_URDF}")

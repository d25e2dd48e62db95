# Extra link dependencies of the physics tests (included per test executable; target ${exe}).
# MuJoCo 2.2: independent rigid-body dynamics for the multibody cross-checks.
if(TARGET mujoco::mujoco)
  target_link_libraries(${exe} PRIVATE mujoco::mujoco)
endif()
# Expat: an independent XML parser to read back the URDF that io::toUrdf writes.
find_package(EXPAT QUIET)
if(NOT TARGET EXPAT::EXPAT)
  message(FATAL_ERROR "skinbot: Expat not found (physics tests read URDF back with it). "
                      "Install the Debian package 'libexpat1-dev' (or run scripts/install_deps.sh).")
endif()
target_link_libraries(${exe} PRIVATE EXPAT::EXPAT)
# The Bullet peer simulation (tests/peers).
if(TARGET skinbot_bullet_peer)
  target_link_libraries(${exe} PRIVATE skinbot_bullet_peer)
  target_compile_definitions(${exe} PRIVATE SKINBOT_HAVE_BULLET_PEER=1)
endif()

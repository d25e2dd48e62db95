# Extra link dependencies of the physics tests (included per test executable; target ${exe}).
# MuJoCo 2.2: independent rigid-body dynamics for the multibody cross-checks.
if(TARGET mujoco::mujoco)
  target_link_libraries(${exe} PRIVATE mujoco::mujoco)
endif()
# The Bullet peer simulation (tests/peers).
if(TARGET skinbot_bullet_peer)
  target_link_libraries(${exe} PRIVATE skinbot_bullet_peer)
  target_compile_definitions(${exe} PRIVATE SKINBOT_HAVE_BULLET_PEER=1)
endif()

# test_physics: the Bullet peer simulation (tests/peers), when Bullet is installed.
if(TARGET skinbot_bullet_peer)
  target_link_libraries(${exe} PRIVATE skinbot_bullet_peer)
  target_compile_definitions(${exe} PRIVATE SKINBOT_HAVE_BULLET_PEER=1)
endif()

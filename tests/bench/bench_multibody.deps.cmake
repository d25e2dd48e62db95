# MuJoCo 2.2 as the reference engine for the multibody timings.
if(TARGET mujoco::mujoco)
  target_link_libraries(${exe} PRIVATE mujoco::mujoco)
  target_compile_definitions(${exe} PRIVATE SKINBOT_BENCH_HAVE_MUJOCO=1)
endif()

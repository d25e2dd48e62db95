# skinbot_bullet_peer: an independent Bullet 3.24 simulation of a skinned skeleton, used only by
# tests (tests/physics) and benchmarks (tests/bench) to compare against skinbot's coupled step.
# It links the double-precision (-float64) Bullet build; Bullet headers stay in bullet_peer.cpp.
# Without Bullet (Debian package libbullet-dev) the target is simply not defined.
find_path(BULLET_PEER_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet)
set(BULLET_PEER_LIBS)
set(BULLET_PEER_FOUND TRUE)
foreach(lib BulletSoftBody BulletDynamics BulletCollision LinearMath)
  find_library(BULLET_PEER_${lib}_LIBRARY ${lib}-float64)
  if(NOT BULLET_PEER_${lib}_LIBRARY)
    set(BULLET_PEER_FOUND FALSE)
  endif()
  list(APPEND BULLET_PEER_LIBS ${BULLET_PEER_${lib}_LIBRARY})
endforeach()
if(NOT BULLET_PEER_INCLUDE_DIR)
  set(BULLET_PEER_FOUND FALSE)
endif()
if(NOT BULLET_PEER_FOUND)
  message(STATUS "skinbot: Bullet (-float64) not found (Debian package 'libbullet-dev'): "
                 "the Bullet peer tests and benchmarks are skipped")
  return()
endif()

add_library(skinbot_bullet_peer STATIC bullet_peer.cpp bullet_peer_inputs.cpp peer_meshes.cpp)
target_link_libraries(skinbot_bullet_peer PUBLIC skinbot_lib PRIVATE ${BULLET_PEER_LIBS})
# Tests include "peers/bullet_peer.h" relative to tests/.
target_include_directories(skinbot_bullet_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(skinbot_bullet_peer SYSTEM PRIVATE ${BULLET_PEER_INCLUDE_DIR})
target_compile_definitions(skinbot_bullet_peer PRIVATE BT_USE_DOUBLE_PRECISION)
# -Wno-maybe-uninitialized: Bullet's own TetraScratch copy in btSoftBody.h trips it.
target_compile_options(skinbot_bullet_peer PRIVATE -Wall -Wextra -Wno-unused-parameter
                       -Wno-maybe-uninitialized)

#pragma once
// A quadruped body made by the tests (issue 14): a smooth union of a torso, four legs, a neck
// and a head, remeshed to a closed triangle surface, for robot files written by the tests.
#include <string>

#include "mesh/implicit_shape.h"
#include "mesh/remesh_implicit.h"

namespace invariance {

using namespace skinbot;

/// A 1 m quadruped as a smooth union: torso, four legs ending at the ground in round ends
/// of radius `foot_radius_m` (legs `leg_radius_m` at the hip), a neck of `neck_length_m`
/// rising forward, and a head.
inline TriMesh quadruped(double leg_radius_m, double foot_radius_m, double neck_length_m) {
  mesh::ImplicitShape s;
  s.blend_radius_m = 0.03;
  mesh::Primitive torso;
  torso.name = "torso";
  torso.center = Vec3(0, 0, 0.55);
  torso.radii = Vec3(0.38, 0.16, 0.15);
  s.primitives.push_back(torso);
  for (int q = 0; q < 4; ++q) {
    mesh::Primitive leg;
    leg.type = mesh::Primitive::Type::kCapsule;
    leg.name = "leg" + std::to_string(q);
    const double x = q < 2 ? 0.26 : -0.26, y = q % 2 == 0 ? 0.1 : -0.1;
    leg.a = Vec3(x, y, 0.55);
    leg.b = Vec3(x, y, foot_radius_m);
    leg.radius_a = leg_radius_m;
    leg.radius_b = foot_radius_m;
    s.primitives.push_back(leg);
  }
  mesh::Primitive neck;
  neck.type = mesh::Primitive::Type::kCapsule;
  neck.name = "neck";
  neck.a = Vec3(0.3, 0, 0.6);
  neck.b = neck.a + neck_length_m * Vec3(0.6, 0, 0.8);
  neck.radius_a = 0.08;
  neck.radius_b = 0.05;
  s.primitives.push_back(neck);
  mesh::Primitive head;
  head.name = "head";
  head.center = neck.b + Vec3(0.06, 0, 0.02);
  head.radii = Vec3(0.1, 0.06, 0.06);
  s.primitives.push_back(head);
  mesh::RemeshOptions ro;
  ro.target_edge_length_m = 0.012;
  return mesh::remeshImplicit(s, ro);
}

}  // namespace invariance

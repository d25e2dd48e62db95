#include "pipeline/simulation_scene.h"

#include <algorithm>
#include <memory>

namespace skinbot::pipeline {
namespace rr = report::render;

rr::Scene simulationScene(const FrameSnapshot& f, const MatX3i& faces, double stress_max_pa,
                          double weight_n) {
  rr::Scene scene;
  auto m = std::make_shared<TriMesh>();
  m->V = f.outer;
  m->F = faces;
  rr::SceneMesh sm;
  sm.mesh = m;
  sm.vertex_scalar = f.stress_pa;
  sm.scalar_min = 0;
  sm.scalar_max = stress_max_pa;
  sm.color_map = rr::ColorMap::kInferno;
  sm.opacity = 0.75;
  scene.meshes.push_back(sm);
  for (const auto& [a, b] : f.links) {
    rr::Capsule c;
    c.p0_W = a;
    c.p1_W = b;
    c.radius_m = 0.008;
    scene.links.push_back(c);
  }
  for (const auto& j : f.joints) {
    rr::Sphere s;
    s.center_W = j;
    s.radius_m = 0.011;
    scene.joints.push_back(s);
  }
  for (const auto& [p, force] : f.forces) {
    if (force.norm() < 1e-6) continue;
    rr::Arrow a;
    a.start_W = p;
    a.vector = force;
    a.scale = 0.15 / std::max(weight_n / 20.0, 1e-3);
    a.radius_m = 0.002;
    scene.arrows.push_back(a);
  }
  if (f.support.size() >= 3) {
    rr::FilledPolygon poly;
    poly.points_W.resize(static_cast<int>(f.support.size()), 3);
    for (size_t i = 0; i < f.support.size(); ++i)
      poly.points_W.row(static_cast<int>(i)) << f.support[i].x(), f.support[i].y(), 0.0;
    poly.outline_radius_m = 0.002;
    scene.polygons.push_back(poly);
  }
  if (f.cop) {
    rr::Sphere s;
    s.center_W = *f.cop;
    s.radius_m = 0.01;
    s.color = Vec3(0.1, 0.45, 0.85);
    scene.points.push_back(s);
  }
  scene.color_bar.enabled = true;
  scene.color_bar.quantity = "skin von Mises stress";
  scene.color_bar.unit = "Pa";
  const Vec3 lo = f.outer.colwise().minCoeff().transpose(),
             hi = f.outer.colwise().maxCoeff().transpose();
  scene.ground.center_m = Vec2(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
  scene.ground.half_size_m = std::max(1.5 * (hi - lo).maxCoeff(), 0.5);
  scene.ground.spacing_m = 0.05;
  return scene;
}

}  // namespace skinbot::pipeline

#include "report/render/scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "core/error.h"

namespace skinbot::report::render {
namespace {

std::string item(const char* list, size_t i) {
  return std::string("scene.") + list + "[" + std::to_string(i) + "]";
}

void requireFinite(const Eigen::Ref<const MatX>& m, const std::string& what) {
  if (!m.allFinite()) throwBadInput(what + " has a non-finite (NaN or inf) value");
}

void requireRadius(double r, const std::string& what) {
  if (!(r > 0.0) || !std::isfinite(r))
    throwBadInput(what + ".radius_m must be a finite value > 0, got " + std::to_string(r));
}

void requireOpacity(double a, const std::string& what) {
  if (!(a >= 0.0 && a <= 1.0))
    throwBadInput(what + ".opacity must be in [0, 1], got " + std::to_string(a));
}

}  // namespace

std::optional<ColorBarLegend> colorBarLegend(const Scene& scene, int width, int height) {
  const ColorBar& bar = scene.color_bar;
  if (!bar.enabled) return std::nullopt;
  ColorBarLegend legend;
  legend.color_map = bar.color_map;
  legend.min = bar.min;
  legend.max = bar.max;
  legend.quantity = bar.quantity;
  legend.unit = bar.unit;
  if (bar.range_from_mesh) {
    for (const SceneMesh& m : scene.meshes) {
      if (m.vertex_scalar.size() == 0) continue;
      legend.color_map = m.color_map;
      legend.min = m.scalar_min;
      legend.max = m.scalar_max;
      break;
    }
  }
  legend.x0 = static_cast<int>(std::lround(bar.x_frac * width));
  legend.y0 = static_cast<int>(std::lround(bar.y_frac * height));
  legend.x1 = static_cast<int>(std::lround((bar.x_frac + bar.width_frac) * width));
  legend.y1 = static_cast<int>(std::lround((bar.y_frac + bar.height_frac) * height));
  legend.x0 = std::clamp(legend.x0, 0, width);
  legend.x1 = std::clamp(legend.x1, legend.x0, width);
  legend.y0 = std::clamp(legend.y0, 0, height);
  legend.y1 = std::clamp(legend.y1, legend.y0, height);
  return legend;
}

Box3 sceneBounds(const Scene& scene, bool include_ground) {
  Box3 box;
  for (const SceneMesh& m : scene.meshes) {
    if (!m.mesh) continue;
    const MatX3& V = m.mesh->V;
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      const Vec4 p = m.T_WM * Vec4(V(i, 0), V(i, 1), V(i, 2), 1.0);
      box.extend(Vec3(p.head<3>()));
    }
  }
  const auto sphere = [&box](const Vec3& c, double r) {
    box.extend(Vec3(c.array() - r));
    box.extend(Vec3(c.array() + r));
  };
  for (const Capsule& c : scene.links) {
    sphere(c.p0_W, c.radius_m);
    sphere(c.p1_W, c.radius_m);
  }
  for (const Sphere& s : scene.joints) sphere(s.center_W, s.radius_m);
  for (const Sphere& s : scene.points) sphere(s.center_W, s.radius_m);
  for (const Polyline& l : scene.polylines)
    for (Eigen::Index i = 0; i < l.points_W.rows(); ++i)
      sphere(l.points_W.row(i).transpose(), l.radius_m);
  for (const FilledPolygon& p : scene.polygons)
    for (Eigen::Index i = 0; i < p.points_W.rows(); ++i)
      sphere(p.points_W.row(i).transpose() + Vec3(0, 0, p.lift_m),
             std::max(p.outline_radius_m, 0.0));
  for (const Arrow& a : scene.arrows) {
    const Vec3 tip = a.start_W + a.scale * a.vector;
    sphere(a.start_W, 2.2 * a.radius_m);
    sphere(tip, 2.2 * a.radius_m);
  }
  if (include_ground && scene.ground.enabled) {
    const GroundGrid& g = scene.ground;
    box.extend(Vec3(g.center_m.x() - g.half_size_m, g.center_m.y() - g.half_size_m, 0.0));
    box.extend(Vec3(g.center_m.x() + g.half_size_m, g.center_m.y() + g.half_size_m, 0.0));
  }
  return box;
}

void validateScene(const Scene& scene) {
  const GroundGrid& g = scene.ground;
  if (g.enabled) {
    if (!(g.half_size_m > 0.0) || !(g.spacing_m > 0.0) || g.major_every < 1 ||
        !g.center_m.allFinite())
      throwBadInput(
          "scene.ground: half_size_m and spacing_m must be > 0, major_every >= 1 and center_m "
          "finite");
  }
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const SceneMesh& m = scene.meshes[i];
    const std::string name = item("meshes", i);
    if (!m.mesh) throwBadInput(name + ".mesh is null (expected a TriMesh)");
    const TriMesh& mesh = *m.mesh;
    requireFinite(mesh.V, name + ".mesh.V");
    requireFinite(m.T_WM, name + ".T_WM");
    requireOpacity(m.opacity, name);
    if (mesh.F.size() > 0 && (mesh.F.minCoeff() < 0 || mesh.F.maxCoeff() >= mesh.numVertices()))
      throwBadInput(name + ".mesh.F has a vertex index outside [0, " +
                    std::to_string(mesh.numVertices()) + ")");
    if (m.vertex_scalar.size() != 0) {
      if (m.vertex_scalar.size() != mesh.numVertices())
        throwBadInput(name + ".vertex_scalar has " + std::to_string(m.vertex_scalar.size()) +
                      " values, expected one per vertex (" + std::to_string(mesh.numVertices()) +
                      ")");
      if (!(m.scalar_min < m.scalar_max) || !std::isfinite(m.scalar_min) ||
          !std::isfinite(m.scalar_max))
        throwBadInput(name + ": scalar_min (" + std::to_string(m.scalar_min) +
                      ") must be finite and < scalar_max (" + std::to_string(m.scalar_max) + ")");
    }
  }
  for (size_t i = 0; i < scene.links.size(); ++i) {
    const Capsule& c = scene.links[i];
    requireRadius(c.radius_m, item("links", i));
    requireOpacity(c.opacity, item("links", i));
    if (!c.p0_W.allFinite() || !c.p1_W.allFinite())
      throwBadInput(item("links", i) + " has a non-finite end point");
  }
  const auto spheres = [](const std::vector<Sphere>& list, const char* what) {
    for (size_t i = 0; i < list.size(); ++i) {
      requireRadius(list[i].radius_m, item(what, i));
      requireOpacity(list[i].opacity, item(what, i));
      if (!list[i].center_W.allFinite()) throwBadInput(item(what, i) + ".center_W is not finite");
    }
  };
  spheres(scene.joints, "joints");
  spheres(scene.points, "points");
  for (size_t i = 0; i < scene.polylines.size(); ++i) {
    const Polyline& l = scene.polylines[i];
    requireRadius(l.radius_m, item("polylines", i));
    requireOpacity(l.opacity, item("polylines", i));
    requireFinite(l.points_W, item("polylines", i) + ".points_W");
  }
  for (size_t i = 0; i < scene.polygons.size(); ++i) {
    const FilledPolygon& p = scene.polygons[i];
    requireOpacity(p.opacity, item("polygons", i));
    requireFinite(p.points_W, item("polygons", i) + ".points_W");
    if (p.points_W.rows() < 3)
      throwBadInput(item("polygons", i) + ".points_W has " + std::to_string(p.points_W.rows()) +
                    " points, expected at least 3");
    if (p.outline_radius_m < 0.0 || !std::isfinite(p.lift_m))
      throwBadInput(item("polygons", i) + ": outline_radius_m must be >= 0 and lift_m finite");
  }
  for (size_t i = 0; i < scene.arrows.size(); ++i) {
    const Arrow& a = scene.arrows[i];
    requireRadius(a.radius_m, item("arrows", i));
    requireOpacity(a.opacity, item("arrows", i));
    if (!a.start_W.allFinite() || !a.vector.allFinite() || !std::isfinite(a.scale))
      throwBadInput(item("arrows", i) + " has a non-finite start, vector or scale");
  }
}

}  // namespace skinbot::report::render

#include "scenes/design_scenes.h"

#include <algorithm>
#include <array>

namespace skinbot::scenes {

namespace render = report::render;

namespace {

void groundFor(render::Scene& scene, const TriMesh& body) {
  const Vec3 lo = body.V.colwise().minCoeff(), hi = body.V.colwise().maxCoeff();
  const double size = (hi - lo).head<2>().maxCoeff();
  scene.ground.center_m = Vec2(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
  scene.ground.half_size_m = std::max(1.5 * size, 0.5);
  scene.ground.spacing_m = size < 0.6 ? 0.05 : 0.1;
}

render::SceneMesh translucent(std::shared_ptr<const TriMesh> m, double opacity) {
  render::SceneMesh s;
  s.mesh = std::move(m);
  s.color = Vec3(0.86, 0.70, 0.58);
  s.opacity = opacity;
  return s;
}

double robotSize(const TriMesh& body) {
  return (body.V.colwise().maxCoeff() - body.V.colwise().minCoeff()).maxCoeff();
}

void addLinkSegments(render::Scene& scene, const design::RobotSpec& robot, double radius) {
  for (const auto& l : robot.links) {
    render::Capsule c;
    c.p0_W = l.startW();
    c.p1_W = l.endW();
    c.radius_m = radius;
    c.color = Vec3(0.34, 0.40, 0.50);
    scene.links.push_back(c);
  }
}

}  // namespace

Vec3 categoryColour(int k) {
  // Okabe-Ito without yellow, then a few darker tones (RGB 0..1).
  static const std::array<Vec3, 10> kColours = {Vec3(0.90, 0.62, 0.00), Vec3(0.34, 0.71, 0.91),
                                                Vec3(0.00, 0.62, 0.45), Vec3(0.00, 0.45, 0.70),
                                                Vec3(0.84, 0.37, 0.00), Vec3(0.80, 0.47, 0.65),
                                                Vec3(0.30, 0.30, 0.30), Vec3(0.55, 0.35, 0.15),
                                                Vec3(0.45, 0.60, 0.15), Vec3(0.55, 0.20, 0.45)};
  return kColours[static_cast<size_t>(((k % 10) + 10) % 10)];
}

render::Scene skeletalLineScene(const design::RobotSpec& robot, std::shared_ptr<const TriMesh> body,
                                const design::SkeletalLine& line) {
  render::Scene scene;
  groundFor(scene, *body);
  const double size = robotSize(*body);
  std::vector<const design::SkeletalBranch*> branches = {&line.torso};
  for (const auto& l : line.limbs) branches.push_back(&l);
  if (line.head) branches.push_back(&*line.head);
  if (line.tail) branches.push_back(&*line.tail);
  for (size_t i = 0; i < branches.size(); ++i) {
    if (branches[i]->size() < 2) continue;
    render::Polyline p;
    p.points_W = branches[i]->points;
    p.radius_m = 0.006 * size;
    p.color = categoryColour(static_cast<int>(i));
    scene.polylines.push_back(p);
  }
  for (const auto& l : robot.links) {
    if (l.parent < 0) continue;
    render::Sphere s;
    s.center_W = l.p_WJ;
    s.radius_m = 0.012 * size;
    s.color = Vec3(0.20, 0.20, 0.20);
    scene.joints.push_back(s);
  }
  scene.meshes.push_back(translucent(std::move(body), 0.22));
  return scene;
}

render::Scene partsScene(const design::DesignedRobot& d, std::shared_ptr<const TriMesh> skin) {
  render::Scene scene;
  groundFor(scene, *skin);
  for (const auto& l : d.links) {
    render::SceneMesh m;
    m.mesh = std::make_shared<const TriMesh>(l.part.mesh_W);
    m.color = Vec3(0.55, 0.60, 0.68);
    scene.meshes.push_back(m);
    for (const auto& bay : l.part.bays) {
      render::SceneMesh s;
      s.mesh = std::make_shared<const TriMesh>(bay.servo.mesh());
      s.color = Vec3(0.93, 0.58, 0.24);
      scene.meshes.push_back(s);
    }
    if (l.bracing && l.bracing->mesh_W.numFaces() > 0) {
      render::SceneMesh b;
      b.mesh = std::make_shared<const TriMesh>(l.bracing->mesh_W);
      b.color = Vec3(0.35, 0.62, 0.45);
      scene.meshes.push_back(b);
    }
  }
  scene.meshes.push_back(translucent(std::move(skin), 0.25));
  return scene;
}

render::Scene glueScene(const design::DesignedRobot& d, std::shared_ptr<const TriMesh> skin) {
  render::Scene scene;
  groundFor(scene, *skin);
  const double size = robotSize(*skin);
  addLinkSegments(scene, d.robot, 0.008 * size);
  for (const auto& g : d.glue.vertices) {
    render::Sphere s;
    s.center_W = d.shell.tets.V.row(g.skin_vertex);
    s.radius_m = 0.007 * size;
    s.color = categoryColour(g.link);
    scene.points.push_back(s);
  }
  scene.meshes.push_back(translucent(std::move(skin), 0.30));
  return scene;
}

render::Scene solesScene(const design::DesignedRobot& d, std::shared_ptr<const TriMesh> skin) {
  render::Scene scene;
  scene.ground.enabled = false;
  const double size = robotSize(*skin);
  for (size_t k = 0; k < d.soles.size(); ++k)
    for (int v : d.soles[k].vertices) {
      render::Sphere s;
      s.center_W = d.outer_surface.V.row(v);
      s.center_W.z() -= 0.002 * size;
      s.radius_m = 0.004 * size;
      s.color = categoryColour(d.soles[k].patch);
      scene.points.push_back(s);
    }
  scene.meshes.push_back(translucent(std::move(skin), 0.55));
  return scene;
}

render::Camera bottomCamera(const render::Box3& b, double aspect) {
  render::Camera c;
  const Vec3 ctr = b.center();
  const Vec3 sz = b.size();
  c.orthographic = true;
  c.target_W = ctr;
  c.eye_W = ctr - Vec3(0, 0, 2.0 * sz.norm() + 1.0);
  c.up_W = Vec3::UnitY();  // robot's left up in the image; seen from below +x is to the left
  c.ortho_half_height_m = 0.55 * std::max(sz.y(), sz.x() / aspect);
  return c;
}

}  // namespace skinbot::scenes

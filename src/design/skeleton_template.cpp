// Reading skeleton template files (robots/templates/<name>.toml).
#include "design/skeleton_template.h"

#include "io/config.h"

namespace skinbot::design {
namespace fs = std::filesystem;
using io::ConfigSection;

SkeletonTemplate loadSkeletonTemplate(const fs::path& file) {
  const io::ConfigDoc doc = io::loadToml(file);
  const ConfigSection root(doc);
  const ConfigSection t = root.section("template");
  SkeletonTemplate out;
  out.name = t.string("name");
  out.title = t.string("title");
  out.spine_joints = t.integer("spine_joints", 0, 4);
  out.tail_joints = t.integer("tail_joints", 0, 8);
  out.neck_joints = t.integer("neck_joints", 0, 1);
  out.spine_axis = t.vec3("spine_axis", -1, 1, Vec3::UnitZ()).normalized();
  out.tail_axis = t.vec3("tail_axis", -1, 1, Vec3::UnitZ()).normalized();
  out.neck_axis = t.vec3("neck_axis", -1, 1, Vec3::UnitZ()).normalized();
  for (const ConfigSection& l : t.tables("leg_link")) {
    TemplateLegLink ll;
    ll.name = l.string("name");
    ll.joint = l.string("joint");
    ll.axis = l.vec3("axis", -1, 1);
    ll.direction = l.vec3("direction", -1, 1);
    ll.relative_length = l.number("relative_length", 1e-3, 1e3, 1.0);
    if (ll.axis.norm() < 1e-9) l.fail("axis", "must be a non-zero vector");
    if (ll.direction.norm() < 1e-9) l.fail("direction", "must be a non-zero vector");
    ll.axis.normalize();
    ll.direction.normalize();
    l.finish();
    out.leg.push_back(ll);
  }
  if (out.leg.empty()) t.fail("leg_link", "a template needs at least one leg link");
  t.finish();
  root.finish();
  return out;
}

}  // namespace skinbot::design

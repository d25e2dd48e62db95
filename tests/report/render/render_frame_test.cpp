// Per-frame derived data: clip range, light frustum, primitive instances, cache keys.
#include "report/render/render_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/error.h"
#include "render_test_util.h"

namespace skinbot::report::render {
namespace {

Scene sampleScene() {
  Scene s;
  SceneMesh m;
  m.mesh = testing::sphereMesh(Vec3(0, 0, 0.3), 0.2, 16, 8);
  s.meshes.push_back(m);
  s.links.push_back({Vec3(0, 0, 0), Vec3(0, 0, 0.5), 0.02});
  s.points.push_back({Vec3(0.4, 0, 0.1), 0.03, Vec3(1, 0, 0), 0.5});
  s.arrows.push_back({Vec3(0.2, 0.2, 0.0), Vec3(0, 0, 100.0), 0.002, 0.005});
  return s;
}

Vec3 ndc(const Mat4& VP, const Vec3& p) {
  const Vec4 c = VP * p.homogeneous();
  return c.head<3>() / c.w();
}

TEST(RenderFrame, ClipRangeAndLightFrustumContainTheScene) {
  const Scene scene = sampleScene();
  for (CameraPreset preset :
       {CameraPreset::kPerspective, CameraPreset::kTop, CameraPreset::kSide}) {
    const Camera cam = cameraPreset(preset, sceneBounds(scene), 16.0 / 9.0);
    const FrameView fv = frameView(scene, cam, 1280, 720, true, 2048);
    ASSERT_TRUE(fv.shadows);
    const Box3 objects = sceneBounds(scene), all = sceneBounds(scene, true);
    for (int k = 0; k < 8; ++k) {
      // Every object corner lies between the clip planes (in view, so also inside x/y).
      const Vec3 q = ndc(fv.view_proj, objects.corner(k));
      EXPECT_LE(q.cwiseAbs().maxCoeff(), 1.0) << "object corner " << k;
      // The light frustum holds the casters, and the ground in depth.
      EXPECT_LE(ndc(fv.light_view_proj, objects.corner(k)).cwiseAbs().maxCoeff(), 1.0);
      EXPECT_LE(std::abs(ndc(fv.light_view_proj, all.corner(k)).z()), 1.0);
    }
    EXPECT_NEAR(fv.key_dir_W.norm(), 1.0, 1e-12);
    EXPECT_GT(fv.key_dir_W.z(), 0.5);  // the key light is high
    EXPECT_GT(fv.shadow_texel_m, 0.0);
    EXPECT_LT(fv.shadow_texel_m, 1e-3);  // ~1 m scene on a 2048 map
  }
  Scene empty;
  EXPECT_FALSE(frameView(empty, Camera{}, 64, 64, true, 1024).shadows);
}

TEST(RenderFrame, UserClipRangeIsKeptAndChecked) {
  const Scene scene = sampleScene();
  Camera cam = cameraPreset(CameraPreset::kPerspective, sceneBounds(scene), 1.0);
  cam.near_m = 0.2;
  cam.far_m = 9.0;
  const FrameView fv = frameView(scene, cam, 100, 100, false, 1024);
  EXPECT_EQ(fv.near_m, 0.2);
  EXPECT_EQ(fv.far_m, 9.0);
  cam.near_m = 5.0;
  cam.far_m = 1.0;
  EXPECT_THROW(frameView(scene, cam, 100, 100, false, 1024), Error);
}

TEST(RenderFrame, PrimitivesBecomeInstances) {
  const Scene scene = sampleScene();
  const FrameGeometry fg = buildFrameGeometry(scene);
  // Capsule: one cylinder and two end spheres; arrow: shaft cylinder and cone head.
  EXPECT_EQ(fg.opaque[kCylinder].size(), 2u);
  EXPECT_EQ(fg.opaque[kSphere].size(), 2u);
  EXPECT_EQ(fg.opaque[kCone].size(), 1u);
  ASSERT_EQ(fg.translucent.size(), 1u);  // the half-transparent point
  EXPECT_EQ(fg.translucent[0].first, kSphere);
  EXPECT_FLOAT_EQ(fg.translucent[0].second.color[3], 0.5f);
  // The cone's apex is at start + scale * vector (0.2 m up).
  const Eigen::Map<const Eigen::Matrix4f> cone(fg.opaque[kCone][0].model.data());
  const Eigen::Vector4f apex = cone * Eigen::Vector4f(0, 0, 1, 1);
  EXPECT_NEAR(apex.x(), 0.2f, 1e-6);
  EXPECT_NEAR(apex.y(), 0.2f, 1e-6);
  EXPECT_NEAR(apex.z(), 0.2f, 1e-6);
}

TEST(RenderFrame, MeshKeyFollowsContentNotIdentity) {
  SceneMesh a;
  a.mesh = testing::sphereMesh(Vec3::Zero(), 1.0, 12, 6);
  SceneMesh b = a;
  b.mesh = std::make_shared<TriMesh>(*a.mesh);  // a copy: same content, another object
  EXPECT_EQ(meshContentKey(a), meshContentKey(b));
  auto moved = std::make_shared<TriMesh>(*a.mesh);
  moved->V(3, 1) += 1e-9;
  b.mesh = moved;
  EXPECT_NE(meshContentKey(a), meshContentKey(b));
  b.mesh = a.mesh;
  b.vertex_scalar = VecX::Zero(a.mesh->numVertices());
  EXPECT_NE(meshContentKey(a), meshContentKey(b));
}

}  // namespace
}  // namespace skinbot::report::render

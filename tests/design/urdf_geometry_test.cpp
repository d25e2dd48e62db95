// design::writeRobotUrdf (design/urdf_geometry.h): the beetle's URDF with its printed parts and
// servos as visual meshes and bounding boxes as collision shapes is accepted by urdfdom's
// check_urdf and loaded by MuJoCo 2.2 with the geometry: per body one mesh geom per visual and
// one box per collision, the meshes in the link frame, the total mass the model's.
#include "design/urdf_geometry.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/error.h"
#include "design/parts/link_part.h"
#include "io/mesh_io.h"

using namespace skinbot;
namespace fs = std::filesystem;

namespace {

const design::RobotSpec& urdfBeetle() {
  static const design::RobotSpec r =
      design::loadRobot(SKINBOT_SOURCE_DIR "/robots/beetle/robot.toml", false);
  return r;
}

const std::vector<design::LinkPart>& beetleParts() {
  static const std::vector<design::LinkPart> parts = design::buildLinkParts(urdfBeetle());
  return parts;
}

std::string shell(const std::string& cmd, int* code) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

fs::path freshDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("skinbot_urdf_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool insideBox(const io::UrdfBox& b, const Vec3& p_L, double tol) {
  const Vec3 local = b.R_LB.transpose() * (p_L - b.p_LB);
  return (local.cwiseAbs() - 0.5 * b.size_m).maxCoeff() <= tol;
}

}  // namespace

TEST(DesignUrdf, CollisionBoxesBoundEveryVisualMesh) {
  std::vector<design::UrdfMeshFile> files;
  const io::UrdfGeometry g =
      design::urdfGeometry(urdfBeetle(), beetleParts(), {}, "meshes", &files);
  ASSERT_EQ(g.visuals.size(), urdfBeetle().links.size());
  int servos = 0;
  for (const auto& f : files) {
    servos += f.relative_path.find("servo_") != std::string::npos;
    const auto& boxes = g.collisions[static_cast<size_t>(f.link)];
    int outside = 0;
    for (int v = 0; v < f.mesh_L.numVertices(); ++v) {
      bool in = false;
      for (const auto& b : boxes) in = in || insideBox(b, f.mesh_L.V.row(v).transpose(), 1e-9);
      outside += !in;
    }
    EXPECT_EQ(outside, 0) << f.relative_path << ": vertices outside every collision box";
  }
  EXPECT_EQ(servos, urdfBeetle().numMotorJoints());  // one servo mesh per driven joint
}

TEST(DesignUrdf, CheckUrdfAcceptsItAndMujocoLoadsTheGeometry) {
  const fs::path dir = freshDir("beetle");
  const fs::path urdf = dir / "beetle.urdf";
  design::writeRobotUrdf(urdfBeetle(), beetleParts(), {}, urdf);
  int code = 0;
  const std::string out = shell(std::string(SKINBOT_CHECK_URDF) + " " + urdf.string(), &code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("Successfully Parsed XML"), std::string::npos) << out;

  char err[1000] = "";
  std::unique_ptr<mjModel, void (*)(mjModel*)> m(
      mj_loadXML(urdf.c_str(), nullptr, err, sizeof(err)), mj_deleteModel);
  ASSERT_NE(m, nullptr) << "MuJoCo rejected " << urdf << ": " << err;
  std::vector<design::UrdfMeshFile> files;
  const io::UrdfGeometry g =
      design::urdfGeometry(urdfBeetle(), beetleParts(), {}, "meshes", &files);
  const auto model = design::toMultibodyModel(urdfBeetle());
  double mass = 0;
  for (const auto& l : model.links) mass += l.mass_kg;
  double mj_mass = 0;
  for (int b = 0; b < m->nbody; ++b) mj_mass += m->body_mass[b];
  EXPECT_NEAR(mj_mass, mass, 1e-9 * mass);
  std::printf("[urdf] beetle in MuJoCo: %d bodies, %d geoms, %d meshes, mass %.4f kg\n", m->nbody,
              m->ngeom, m->nmesh, mj_mass);

  for (size_t k = 0; k < urdfBeetle().links.size(); ++k) {
    const std::string& name = urdfBeetle().links[k].name;
    const int body = mj_name2id(m.get(), mjOBJ_BODY, name.c_str());
    ASSERT_GE(body, 0) << name;
    int meshes = 0, boxes = 0;
    for (int gi = 0; gi < m->ngeom; ++gi) {
      if (m->geom_bodyid[gi] != body) continue;
      meshes += m->geom_type[gi] == mjGEOM_MESH;
      boxes += m->geom_type[gi] == mjGEOM_BOX;
    }
    EXPECT_EQ(meshes, static_cast<int>(g.visuals[k].size())) << name;
    EXPECT_EQ(boxes, static_cast<int>(g.collisions[k].size())) << name;
    EXPECT_EQ(m->body_geomnum[body], meshes + boxes) << name;
  }

  // The meshes sit in their link frames: MuJoCo recentres each mesh, and its geom pose puts it
  // back; the bounding box in the body frame must be the STL's (float vertices: 1e-5 m).
  int checked = 0;
  for (const auto& f : files) {
    const int body = mj_name2id(m.get(), mjOBJ_BODY,
                                urdfBeetle().links[static_cast<size_t>(f.link)].name.c_str());
    const std::string stem = fs::path(f.relative_path).stem().string();
    const int mesh = mj_name2id(m.get(), mjOBJ_MESH, stem.c_str());
    ASSERT_GE(mesh, 0) << stem;
    int geom = -1;
    for (int gi = 0; gi < m->ngeom; ++gi)
      if (m->geom_bodyid[gi] == body && m->geom_type[gi] == mjGEOM_MESH &&
          m->geom_dataid[gi] == mesh)
        geom = gi;
    ASSERT_GE(geom, 0) << stem;
    const Eigen::Quaterniond q(m->geom_quat[4 * geom], m->geom_quat[4 * geom + 1],
                               m->geom_quat[4 * geom + 2], m->geom_quat[4 * geom + 3]);
    const Vec3 pos(m->geom_pos[3 * geom], m->geom_pos[3 * geom + 1], m->geom_pos[3 * geom + 2]);
    Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
    for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
      const float* x = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + v);
      const Vec3 p = pos + q * Vec3(x[0], x[1], x[2]);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    EXPECT_LT((lo - f.mesh_L.V.colwise().minCoeff().transpose()).cwiseAbs().maxCoeff(), 1e-5)
        << stem;
    EXPECT_LT((hi - f.mesh_L.V.colwise().maxCoeff().transpose()).cwiseAbs().maxCoeff(), 1e-5)
        << stem;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(files.size()));
  fs::remove_all(dir);
}

TEST(DesignUrdf, PartsOutOfLinkOrderAreRejected) {
  std::vector<design::LinkPart> parts = beetleParts();
  std::swap(parts[1], parts[2]);
  EXPECT_THROW(design::urdfGeometry(urdfBeetle(), parts, {}, "meshes", nullptr), Error);
  parts.pop_back();
  EXPECT_THROW(design::urdfGeometry(urdfBeetle(), parts, {}, "meshes", nullptr), Error);
}

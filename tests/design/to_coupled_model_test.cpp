// The one route from a design to the physics (design/to_coupled_model): the simulated robot
// is the designed robot — the parts' masses and inertias, the shell's skin mass, the declared
// weight, the design's glue vertices and sole patches.
#include "design/to_coupled_model.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include "design/design_robot.h"
#include "core/error.h"
#include "io/urdf_writer.h"
#include "physics/multibody/data.h"
#include "physics/multibody/forward_kinematics.h"

namespace {

using namespace skinbot;

const design::DesignedRobot& beetleDesign() {
  static const design::DesignedRobot d = [] {
    const design::RobotSpec r = design::loadRobot(std::filesystem::path(SKINBOT_SOURCE_DIR) /
                                                  "robots" / "beetle" / "robot.toml");
    design::DesignOptions o;
    o.skin_vertices = 1500;
    o.skeletal_line = false;
    o.fabrication = false;
    return design::designRobot(r, o);
  }();
  return d;
}

std::vector<double> urdfMasses(const std::string& urdf) {
  std::vector<double> m;
  const std::regex re("<mass value=\"([^\"]+)\"");
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), re); it != std::sregex_iterator();
       ++it)
    m.push_back(std::stod((*it)[1].str()));
  return m;
}

TEST(ToCoupledModel, SkeletonHasThePartsMassesAndInertias) {
  const design::DesignedRobot& d = beetleDesign();
  const auto m = design::toCoupledModel(d);
  ASSERT_EQ(m.skeleton.links.size(), d.robot.links.size());
  physics::multibody::Data mbd(m.skeleton);
  physics::multibody::forwardKinematics(m.skeleton, mbd, design::restConfiguration(d.robot));
  for (size_t i = 0; i < d.robot.links.size(); ++i) {
    const auto& l = m.skeleton.links[i];
    const auto& designed = d.robot.links[i];
    // The designed link is its parts (printed link, bracing unit, servos, screws); the torso
    // also carries the payload (controller, battery) that balances the declared weight.
    const double parts = d.links[i].mass.total.mass_kg;
    EXPECT_NEAR(l.mass_kg, parts + (i == 0 ? d.payload_kg : 0.0), 1e-12) << designed.name;
    EXPECT_NEAR(l.mass_kg, designed.mass_kg, 1e-12) << designed.name;
    const Vec3 p_WCom = mbd.p_WL[i] + mbd.R_WL[i] * l.p_LCom;
    EXPECT_LT((p_WCom - designed.p_WCom).norm(), 1e-9) << designed.name;
    const Mat3 I_W = mbd.R_WL[i] * l.I_Com_L * mbd.R_WL[i].transpose();
    // toMultibodyModel keeps every inertia positive definite by adding 1e-9 kg·m² x I.
    const Mat3 I_reg = designed.I_Com_W + 1e-9 * Mat3::Identity();
    EXPECT_LT((I_W - I_reg).norm(), 1e-9 * designed.I_Com_W.norm()) << designed.name;
    if (i > 0)  // the torso adds the payload box to its parts
      EXPECT_LT((I_W - d.links[i].mass.total.I_Com_W).norm(),
                1e-9 * designed.I_Com_W.norm() + 2e-9)
          << designed.name << ": the parts' inertia";
  }
  // The URDF the design writes carries the same masses.
  const std::vector<double> urdf =
      urdfMasses(io::toUrdf(design::toMultibodyModel(d.robot), d.robot.name));
  ASSERT_EQ(urdf.size(), m.skeleton.links.size());
  for (size_t i = 0; i < urdf.size(); ++i)
    EXPECT_NEAR(urdf[i], m.skeleton.links[i].mass_kg, 1e-6 * m.skeleton.links[i].mass_kg);
}

TEST(ToCoupledModel, TotalMassIsTheDeclaredWeightAndTheSkinIsTheShell) {
  const design::DesignedRobot& d = beetleDesign();
  const auto m = design::toCoupledModel(d);
  ASSERT_GT(d.payload_kg, 0.0) << "the beetle's parts and skin leave a payload";
  EXPECT_NEAR(m.skin.total_mass_kg, d.skin_mass_kg, 1e-9 * d.skin_mass_kg);
  EXPECT_NEAR(m.skin.total_mass_kg, d.shell.quality.mass_kg, 1e-9 * d.skin_mass_kg);
  EXPECT_NEAR(m.skeleton.totalMass() + m.skin.total_mass_kg, d.robot.total_mass_kg, 1e-9);
  EXPECT_NEAR(d.weight_kg, d.robot.total_mass_kg, 1e-9);
}

TEST(ToCoupledModel, GlueContactAndOptionsFollowTheDesign) {
  const design::DesignedRobot& d = beetleDesign();
  design::CoupledModelOptions o;
  o.youngs_modulus_pa = 2e6;
  o.gravity = false;
  o.friction_mu = 0.5;
  const auto m = design::toCoupledModel(d, o);
  ASSERT_EQ(m.glue.size(), d.glue.vertices.size());
  for (size_t k = 0; k < m.glue.size(); ++k) {
    EXPECT_EQ(m.glue[k].vertex, d.glue.vertices[k].skin_vertex);
    EXPECT_EQ(m.glue[k].link, d.glue.vertices[k].link);
  }
  EXPECT_DOUBLE_EQ(m.skin.materials[0].youngs_modulus_pa, 2e6);
  EXPECT_EQ(m.skin.gravity_W.norm(), 0.0);
  EXPECT_EQ(m.skeleton.gravity_W.norm(), 0.0);
  EXPECT_DOUBLE_EQ(m.contact.friction_mu, 0.5);
  // Every sole patch vertex is a contact candidate, none is glued.
  std::vector<char> candidate(static_cast<size_t>(m.skin.numVertices()), 0);
  for (int v : m.contact.candidates) candidate[static_cast<size_t>(v)] = 1;
  for (const auto& g : m.glue) EXPECT_FALSE(candidate[static_cast<size_t>(g.vertex)]);
  const auto groups = design::soleContactGroups(d, m.skin.vertex_mass_kg);
  ASSERT_EQ(groups.size(), d.soles.size());
  EXPECT_EQ(groups.size(), 20u) << "5 patches per foot";
  for (const auto& g : groups) {
    ASSERT_FALSE(g.vertices.empty());
    double w = 0;
    for (size_t k = 0; k < g.vertices.size(); ++k) {
      EXPECT_TRUE(candidate[static_cast<size_t>(g.vertices[k])]);
      w += g.weights[k];
    }
    EXPECT_NEAR(w, 1.0, 1e-12);
  }
}

TEST(ToCoupledModel, BadOptionsNameTheSetting) {
  const design::DesignedRobot& d = beetleDesign();
  design::CoupledModelOptions o;
  o.youngs_modulus_pa = -1.0;
  try {
    design::toCoupledModel(d, o);
    FAIL() << "a negative modulus must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Young's modulus"), std::string::npos) << e.what();
  }
  o = {};
  o.timestep_s = 0;
  EXPECT_THROW(design::toCoupledModel(d, o), Error);
}

}  // namespace

// io::toUrdf: the text parses as XML (expat, an independent parser), carries the model's links,
// joints and inertias exactly, and its roll-pitch-yaw angles reproduce R_PJ to 1e-12, also at
// and near gimbal lock. MuJoCo's acceptance of the file is checked in multibody_mujoco_test.
#include "io/urdf_writer.h"

#include <expat.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "physics/multibody/test_models.h"

using namespace skinbot;
using namespace skinbot::multibody_test;

namespace {

struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<Element> children;
  [[nodiscard]] const Element* child(const std::string& n) const {
    for (const auto& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
};

struct ParseState {
  std::vector<Element*> stack;
  Element root;
};

void XMLCALL onStart(void* user, const XML_Char* name, const XML_Char** atts) {
  auto* st = static_cast<ParseState*>(user);
  Element e;
  e.name = name;
  for (int i = 0; atts[i]; i += 2) e.attrs[atts[i]] = atts[i + 1];
  if (st->stack.empty()) {
    st->root = e;
    st->stack.push_back(&st->root);
  } else {
    st->stack.back()->children.push_back(e);
    st->stack.push_back(&st->stack.back()->children.back());
  }
}

void XMLCALL onEnd(void* user, const XML_Char*) {
  static_cast<ParseState*>(user)->stack.pop_back();
}

// Parses XML with expat; fails the test with expat's message on malformed input.
Element parseXml(const std::string& text) {
  ParseState st;
  XML_Parser p = XML_ParserCreate(nullptr);
  XML_SetUserData(p, &st);
  XML_SetElementHandler(p, onStart, onEnd);
  const auto status = XML_Parse(p, text.data(), static_cast<int>(text.size()), 1);
  EXPECT_EQ(status, XML_STATUS_OK)
      << XML_ErrorString(XML_GetErrorCode(p)) << " at line " << XML_GetCurrentLineNumber(p);
  XML_ParserFree(p);
  return st.root;
}

Vec3 parseVec(const std::string& s) {
  std::istringstream in(s);
  std::string a, b, c;
  in >> a >> b >> c;
  return Vec3(std::strtod(a.c_str(), nullptr), std::strtod(b.c_str(), nullptr),
              std::strtod(c.c_str(), nullptr));
}

double parseNum(const Element& e, const std::string& key) {
  EXPECT_TRUE(e.attrs.count(key)) << e.name << " lacks " << key;
  return std::strtod(e.attrs.at(key).c_str(), nullptr);
}

// URDF convention (REP 103 / urdfdom): R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 fromRpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

std::vector<const Element*> childrenNamed(const Element& e, const std::string& n) {
  std::vector<const Element*> out;
  for (const auto& c : e.children)
    if (c.name == n) out.push_back(&c);
  return out;
}

}  // namespace

TEST(MultibodyUrdf, ParsesWithTheModelsLinksJointsAndInertias) {
  std::mt19937 rng(200);
  for (bool floating : {true, false}) {
    Model m = makeQuadruped(rng, floating);
    m.links[3].torque_limit_nm = 0;  // passive joint: effort must still be positive
    m.links[4].damping_nms = 0.25;
    m.links[5].velocity_limit_rps = 3.5;
    const std::string urdf = io::toUrdf(m, "quad bot");
    const Element robot = parseXml(urdf);
    ASSERT_EQ(robot.name, "robot");
    EXPECT_EQ(robot.attrs.at("name"), "quad_bot");
    const auto links = childrenNamed(robot, "link");
    const auto joints = childrenNamed(robot, "joint");
    ASSERT_EQ(static_cast<int>(links.size()), m.numLinks());
    ASSERT_EQ(static_cast<int>(joints.size()), m.numJoints());
    // No joint has the root as child: the root is parentless (floating or world-fixed by loader).
    for (const Element* j : joints) EXPECT_NE(j->child("child")->attrs.at("link"), "torso");
    for (int k = 0; k < m.numLinks(); ++k) {
      const auto& l = m.links[k];
      const Element* link = links[k];
      EXPECT_EQ(link->attrs.at("name"), l.name);
      const Element* inertial = link->child("inertial");
      ASSERT_NE(inertial, nullptr);
      EXPECT_EQ(parseVec(inertial->child("origin")->attrs.at("xyz")), l.p_LCom);
      EXPECT_EQ(parseVec(inertial->child("origin")->attrs.at("rpy")), Vec3::Zero());
      EXPECT_EQ(parseNum(*inertial->child("mass"), "value"), l.mass_kg);
      const Element& I = *inertial->child("inertia");
      EXPECT_EQ(parseNum(I, "ixx"), l.I_Com_L(0, 0));
      EXPECT_EQ(parseNum(I, "iyy"), l.I_Com_L(1, 1));
      EXPECT_EQ(parseNum(I, "izz"), l.I_Com_L(2, 2));
      EXPECT_EQ(parseNum(I, "ixy"), l.I_Com_L(0, 1));
      EXPECT_EQ(parseNum(I, "ixz"), l.I_Com_L(0, 2));
      EXPECT_EQ(parseNum(I, "iyz"), l.I_Com_L(1, 2));
    }
    for (int k = 1; k < m.numLinks(); ++k) {
      const auto& l = m.links[k];
      const Element* j = joints[k - 1];
      EXPECT_EQ(j->attrs.at("name"), l.joint_name);
      EXPECT_EQ(j->attrs.at("type"), "revolute");
      EXPECT_EQ(j->child("parent")->attrs.at("link"), m.links[l.parent].name);
      EXPECT_EQ(j->child("child")->attrs.at("link"), l.name);
      EXPECT_EQ(parseVec(j->child("origin")->attrs.at("xyz")), l.p_PJ);
      const Mat3 R = fromRpy(parseVec(j->child("origin")->attrs.at("rpy")));
      EXPECT_LT((R - l.R_PJ).cwiseAbs().maxCoeff(), 1e-12) << l.name;
      EXPECT_EQ(parseVec(j->child("axis")->attrs.at("xyz")), l.axis_J);
      const Element& lim = *j->child("limit");
      EXPECT_EQ(parseNum(lim, "lower"), l.lower_rad);
      EXPECT_EQ(parseNum(lim, "upper"), l.upper_rad);
      EXPECT_EQ(parseNum(lim, "velocity"), l.velocity_limit_rps);
      const double effort = parseNum(lim, "effort");
      if (l.torque_limit_nm > 0) {
        EXPECT_EQ(effort, l.torque_limit_nm);
      } else {
        EXPECT_GT(effort, 0.0);
        EXPECT_LT(effort, 1e-3);
      }
      EXPECT_EQ(parseNum(*j->child("dynamics"), "damping"), l.damping_nms);
    }
  }
}

TEST(MultibodyUrdf, RollPitchYawRoundTripsIncludingGimbalLock) {
  std::mt19937 rng(201);
  std::vector<Mat3> rotations = {Mat3::Identity()};
  for (double pitch : {M_PI / 2, -M_PI / 2, M_PI / 2 - 1e-9, -M_PI / 2 + 1e-7, M_PI / 2 + 1e-12}) {
    for (int i = 0; i < 3; ++i) {
      rotations.push_back(
          fromRpy(Vec3(uniform(rng, -M_PI, M_PI), pitch, uniform(rng, -M_PI, M_PI))));
    }
  }
  for (const Vec3& axis : {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()}) {
    rotations.push_back(Eigen::AngleAxisd(M_PI, axis).toRotationMatrix());
  }
  for (int i = 0; i < 200; ++i) rotations.push_back(randomRotation(rng));

  Model m = makeChain(rng, static_cast<int>(rotations.size()) + 1, true);
  for (size_t i = 0; i < rotations.size(); ++i) m.links[i + 1].R_PJ = rotations[i];
  const Element robot = parseXml(io::toUrdf(m, "rpy"));
  const auto joints = childrenNamed(robot, "joint");
  ASSERT_EQ(joints.size(), rotations.size());
  double worst = 0;
  for (size_t i = 0; i < rotations.size(); ++i) {
    const Mat3 R = fromRpy(parseVec(joints[i]->child("origin")->attrs.at("rpy")));
    worst = std::max(worst, (R - rotations[i]).cwiseAbs().maxCoeff());
  }
  std::printf("[urdf] rpy round trip of %zu rotations: max |R - R_PJ| = %.2e\n", rotations.size(),
              worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(MultibodyUrdf, NamesAreSanitisedAndMustStayUnique) {
  std::mt19937 rng(202);
  Model m = makeChain(rng, 3, true);
  m.links[0].name = "base link<&>";
  m.links[1].name = "9th";
  m.links[1].joint_name = "";
  m.links[2].name = "";
  const Element robot = parseXml(io::toUrdf(m, "r"));
  const auto links = childrenNamed(robot, "link");
  const auto joints = childrenNamed(robot, "joint");
  EXPECT_EQ(links[0]->attrs.at("name"), "base_link___");
  EXPECT_EQ(links[1]->attrs.at("name"), "_9th");
  EXPECT_EQ(links[2]->attrs.at("name"), "link2");
  EXPECT_EQ(joints[0]->attrs.at("name"), "_9th_joint");
  EXPECT_EQ(joints[0]->child("parent")->attrs.at("link"), "base_link___");

  m.links[2].name = "_9th";
  try {
    io::toUrdf(m, "r");
    ADD_FAILURE() << "duplicate sanitised names accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("links 1 '9th' and 2 '_9th'"), std::string::npos)
        << e.what();
  }
}

TEST(MultibodyUrdf, InvalidModelIsRejectedNamingTheLink) {
  std::mt19937 rng(203);
  Model m = makeChain(rng, 3, false);
  m.links[2].mass_kg = -1;
  try {
    io::toUrdf(m, "r");
    ADD_FAILURE() << "negative mass accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    EXPECT_NE(std::string(e.what()).find("link 2 'link2'"), std::string::npos) << e.what();
  }
}

TEST(MultibodyUrdf, GeometryGivesVisualsCollisionBoxesAndTheMujocoExtension) {
  std::mt19937 rng(204);
  Model m = makeChain(rng, 3, true);
  io::UrdfGeometry g;
  g.materials = {{"printed", Vec3(0.9, 0.9, 0.9)}};
  g.visuals = {{{"meshes/a b&.stl", "printed"}}, {}, {{"meshes/c.stl", "printed"}}};
  const Mat3 R = randomRotation(rng);
  g.collisions = {{}, {{Vec3(0.1, -0.2, 0.3), R, Vec3(0.01, 0.02, 0.03)}}, {}};
  g.mujoco_meshdir = "meshes";
  const Element robot = parseXml(io::toUrdf(m, "g", g));
  ASSERT_EQ(childrenNamed(robot, "material").size(), 1u);
  const auto links = childrenNamed(robot, "link");
  EXPECT_EQ(childrenNamed(*links[0], "visual").size(), 1u);
  EXPECT_EQ(childrenNamed(*links[1], "visual").size(), 0u);
  EXPECT_EQ(childrenNamed(*links[2], "visual").size(), 1u);
  EXPECT_EQ(links[0]->child("visual")->child("geometry")->child("mesh")->attrs.at("filename"),
            "meshes/a b&.stl");  // escaped in the file, read back as written
  EXPECT_EQ(links[0]->child("visual")->child("material")->attrs.at("name"), "printed");
  const auto boxes = childrenNamed(*links[1], "collision");
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(parseVec(boxes[0]->child("origin")->attrs.at("xyz")), Vec3(0.1, -0.2, 0.3));
  EXPECT_LT(
      (fromRpy(parseVec(boxes[0]->child("origin")->attrs.at("rpy"))) - R).cwiseAbs().maxCoeff(),
      1e-12);
  EXPECT_EQ(parseVec(boxes[0]->child("geometry")->child("box")->attrs.at("size")),
            Vec3(0.01, 0.02, 0.03));
  const Element* mj = robot.child("mujoco");
  ASSERT_NE(mj, nullptr);
  EXPECT_EQ(mj->child("compiler")->attrs.at("discardvisual"), "false");
  EXPECT_EQ(mj->child("compiler")->attrs.at("meshdir"), "meshes");

  // Mismatched geometry is refused naming what is wrong.
  io::UrdfGeometry bad = g;
  bad.visuals.pop_back();
  EXPECT_THROW(io::toUrdf(m, "g", bad), Error);
  bad = g;
  bad.visuals[0][0].material = "steel";
  try {
    io::toUrdf(m, "g", bad);
    ADD_FAILURE() << "undeclared material accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'steel'"), std::string::npos) << e.what();
  }
  bad = g;
  bad.collisions[1][0].size_m.y() = 0;
  EXPECT_THROW(io::toUrdf(m, "g", bad), Error);
  // Without geometry: no visual, collision, material or extension (the skeleton alone).
  const Element plain = parseXml(io::toUrdf(m, "g"));
  EXPECT_EQ(plain.child("mujoco"), nullptr);
  EXPECT_EQ(plain.child("material"), nullptr);
}

// Checks the URDFs against docs/conventions.md and the paper's Tables 1 and 2 (and
// walker_identified.urdf against the values docs/reproduction.md fitted).
//
// Exact checks (tolerance 1e-9) are against the values written in the URDFs, which are the
// paper's numbers (Table 2) or the uniform-bar formulas (Table 1). Rounded table entries (the
// combined legs of Table 2, Table 1's printed inertias) are checked within their rounding.

#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <walker_ros_utils/angles.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace walker_description {
namespace {

constexpr double kExact = 1e-9;
using walker_angles::kPi;
constexpr double kSegmentLengthM = 0.40;
constexpr double kOuterLateralOffsetM = 0.12;
constexpr double kKneeDampingNmsPerRad = 0.15;
constexpr double kKneeUpperRad = 1.6;
constexpr double kHipLimitRad = 1.5;

std::string urdfPath(const std::string& file) {
  return std::string(WALKER_DESCRIPTION_DIR) + "/urdf/" + file;
}

// One leg segment as the URDF must carry it.
struct SegmentSpec {
  double mass_kg;
  double com_m;               // from the proximal joint, along -z
  double pitch_inertia_kgm2;  // ixx = iyy, about the centre of mass
  double section_a_m;         // bar section for izz = m (a^2 + b^2) / 12
  double section_b_m;
};

struct ModelSpec {
  std::string file;
  std::string robot_name;
  double knee_offset_rad;        // phi_off of the inner knee; its lower limit = -phi_off
  double outer_knee_offset_rad;  // the outer pair's
  double knee_damping_nms = kKneeDampingNmsPerRad;  // inner_knee and outer_knee
  double hip_damping_nms = 0.0;
  double hip_friction_nm = 0.0;
  std::map<std::string, SegmentSpec> segments;
};

// gtest prints the parameter of a failing test with this.
void PrintTo(const ModelSpec& spec, std::ostream* os) { *os << spec.file; }

// Table 2 after improvement; each outer leg carries half of the outer pair.
ModelSpec robotSpec() {
  ModelSpec s;
  s.file = "walker.urdf";
  s.robot_name = "walker";
  s.knee_offset_rad = 0.034906585;
  s.outer_knee_offset_rad = s.knee_offset_rad;
  s.segments = {
      {"inner_thigh", {3.88, 0.0784, 0.109, 0.04, 0.08}},
      {"inner_shank", {1.20, 0.192, 0.0251, 0.04, 0.08}},
      {"outer_left_thigh", {4.26 / 2, 0.080, 0.1411 / 2, 0.03, 0.08}},
      {"outer_right_thigh", {4.26 / 2, 0.080, 0.1411 / 2, 0.03, 0.08}},
      {"outer_left_shank", {1.29 / 2, 0.195, 0.0266 / 2, 0.03, 0.08}},
      {"outer_right_shank", {1.29 / 2, 0.195, 0.0266 / 2, 0.03, 0.08}},
  };
  return s;
}

// Table 1 uniform bars; the inner leg is one Table 1 leg, each outer leg half of one.
ModelSpec uniformSpec() {
  const double l = kSegmentLengthM;
  ModelSpec s;
  s.file = "walker_uniform.urdf";
  s.robot_name = "walker_uniform";
  s.knee_offset_rad = 0.0;
  s.outer_knee_offset_rad = 0.0;
  s.segments = {
      {"inner_thigh", {2.0, l / 2, 2.0 * l * l / 12, 0.04, 0.08}},
      {"inner_shank", {2.0, l / 2, 2.0 * l * l / 12, 0.04, 0.08}},
      {"outer_left_thigh", {1.0, l / 2, 1.0 * l * l / 12, 0.03, 0.08}},
      {"outer_right_thigh", {1.0, l / 2, 1.0 * l * l / 12, 0.03, 0.08}},
      {"outer_left_shank", {1.0, l / 2, 1.0 * l * l / 12, 0.03, 0.08}},
      {"outer_right_shank", {1.0, l / 2, 1.0 * l * l / 12, 0.03, 0.08}},
  };
  return s;
}

// walker.urdf with the values fitted to Section 5.3's experiment (docs/reproduction.md).
ModelSpec identifiedSpec() {
  ModelSpec s = robotSpec();
  s.file = "walker_identified.urdf";
  s.robot_name = "walker_identified";
  s.knee_offset_rad = 0.020559947;        // 1.178 deg
  s.outer_knee_offset_rad = 0.052359878;  // 3 deg
  s.knee_damping_nms = 0.114256;
  s.hip_damping_nms = 0.1;
  s.hip_friction_nm = 0.6;
  s.segments.at("inner_shank").mass_kg = 1.23937;
  s.segments.at("outer_left_shank").mass_kg = 1.161 / 2;
  s.segments.at("outer_right_shank").mass_kg = 1.161 / 2;
  return s;
}

urdf::ModelInterfaceSharedPtr load(const std::string& file) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdfPath(file));
  if (!model) {
    ADD_FAILURE() << "urdf::parseURDFFile failed for " << urdfPath(file);
  }
  return model;
}

// Eigenvalues of a symmetric 3x3 matrix (closed form).
std::array<double, 3> symmetricEigenvalues(double a11, double a22, double a33, double a12,
                                           double a13, double a23) {
  const double p1 = a12 * a12 + a13 * a13 + a23 * a23;
  if (p1 == 0.0) {
    std::array<double, 3> e = {a11, a22, a33};
    std::sort(e.begin(), e.end());
    return e;
  }
  const double q = (a11 + a22 + a33) / 3.0;
  const double p2 =
      (a11 - q) * (a11 - q) + (a22 - q) * (a22 - q) + (a33 - q) * (a33 - q) + 2.0 * p1;
  const double p = std::sqrt(p2 / 6.0);
  const double b11 = (a11 - q) / p, b22 = (a22 - q) / p, b33 = (a33 - q) / p;
  const double b12 = a12 / p, b13 = a13 / p, b23 = a23 / p;
  const double det_b =
      b11 * (b22 * b33 - b23 * b23) - b12 * (b12 * b33 - b23 * b13) + b13 * (b12 * b23 - b22 * b13);
  const double r = std::max(-1.0, std::min(1.0, det_b / 2.0));
  const double phi = std::acos(r) / 3.0;
  const double e1 = q + 2.0 * p * std::cos(phi);
  const double e3 = q + 2.0 * p * std::cos(phi + 2.0 * kPi / 3.0);
  const double e2 = 3.0 * q - e1 - e3;
  std::array<double, 3> e = {e1, e2, e3};
  std::sort(e.begin(), e.end());
  return e;
}

// A leg (thigh + shank) lumped into one body, measured from the hip along -z.
struct LumpedLeg {
  double mass_kg;
  double com_from_hip_m;
  double pitch_inertia_kgm2;  // about the lumped centre of mass
};

LumpedLeg lump(const urdf::ModelInterface& model, const std::vector<std::string>& thighs,
               const std::vector<std::string>& shanks, double thigh_length_m) {
  // (mass, depth below the hip, pitch inertia about own COM)
  std::vector<std::array<double, 3>> parts;
  for (const auto& name : thighs) {
    const auto& in = model.getLink(name)->inertial;
    parts.push_back({in->mass, -in->origin.position.z, in->iyy});
  }
  for (const auto& name : shanks) {
    const auto& in = model.getLink(name)->inertial;
    parts.push_back({in->mass, thigh_length_m - in->origin.position.z, in->iyy});
  }
  LumpedLeg leg{0.0, 0.0, 0.0};
  for (const auto& p : parts) {
    leg.mass_kg += p[0];
    leg.com_from_hip_m += p[0] * p[1];
  }
  leg.com_from_hip_m /= leg.mass_kg;
  for (const auto& p : parts) {
    const double d = p[1] - leg.com_from_hip_m;
    leg.pitch_inertia_kgm2 += p[2] + p[0] * d * d;
  }
  return leg;
}

double hueDeg(const urdf::Color& c) {
  const double mx = std::max({c.r, c.g, c.b});
  const double mn = std::min({c.r, c.g, c.b});
  const double d = mx - mn;
  if (d <= 0.0) return 0.0;
  double h;
  if (mx == c.r) {
    h = std::fmod((c.g - c.b) / d, 6.0);
  } else if (mx == c.g) {
    h = (c.b - c.r) / d + 2.0;
  } else {
    h = (c.r - c.g) / d + 4.0;
  }
  h *= 60.0;
  return h < 0.0 ? h + 360.0 : h;
}

double saturation(const urdf::Color& c) {
  const double mx = std::max({c.r, c.g, c.b});
  const double mn = std::min({c.r, c.g, c.b});
  return mx > 0.0 ? (mx - mn) / mx : 0.0;
}

class WalkerUrdfTest : public ::testing::TestWithParam<ModelSpec> {
 protected:
  void SetUp() override {
    model_ = load(GetParam().file);
    ASSERT_TRUE(model_);
  }

  urdf::JointConstSharedPtr joint(const std::string& name) const {
    auto j = model_->getJoint(name);
    EXPECT_TRUE(j) << "missing joint " << name;
    return j;
  }

  urdf::LinkConstSharedPtr link(const std::string& name) const {
    auto l = model_->getLink(name);
    EXPECT_TRUE(l) << "missing link " << name;
    return l;
  }

  void expectJoint(const std::string& name, int type, const std::string& parent,
                   const std::string& child, double x, double y, double z) const {
    auto j = joint(name);
    ASSERT_TRUE(j);
    EXPECT_EQ(j->type, type) << name;
    EXPECT_EQ(j->parent_link_name, parent) << name;
    EXPECT_EQ(j->child_link_name, child) << name;
    const auto& o = j->parent_to_joint_origin_transform;
    EXPECT_NEAR(o.position.x, x, kExact) << name;
    EXPECT_NEAR(o.position.y, y, kExact) << name;
    EXPECT_NEAR(o.position.z, z, kExact) << name;
    EXPECT_NEAR(o.rotation.w, 1.0, kExact) << name << ": joint frames are not rotated";
    if (type == urdf::Joint::REVOLUTE) {
      EXPECT_NEAR(j->axis.x, 0.0, kExact) << name;
      EXPECT_NEAR(j->axis.y, 1.0, kExact) << name << ": every revolute joint turns about +y";
      EXPECT_NEAR(j->axis.z, 0.0, kExact) << name;
    }
  }

  urdf::ModelInterfaceSharedPtr model_;
};

TEST_P(WalkerUrdfTest, NameAndTree) {
  EXPECT_EQ(model_->getName(), GetParam().robot_name);
  ASSERT_TRUE(model_->getRoot());
  EXPECT_EQ(model_->getRoot()->name, "base_link");
  EXPECT_FALSE(model_->getRoot()->inertial) << "base_link is massless";

  const double w = kOuterLateralOffsetM;
  const double l = kSegmentLengthM;
  using J = urdf::Joint;
  expectJoint("outer_left_hip_mount", J::FIXED, "base_link", "outer_left_thigh", 0, +w, 0);
  expectJoint("outer_right_hip_mount", J::FIXED, "base_link", "outer_right_thigh", 0, -w, 0);
  expectJoint("hip", J::REVOLUTE, "base_link", "inner_thigh", 0, 0, 0);
  expectJoint("outer_knee", J::REVOLUTE, "outer_left_thigh", "outer_left_shank", 0, 0, -l);
  expectJoint("outer_knee_right", J::REVOLUTE, "outer_right_thigh", "outer_right_shank", 0, 0, -l);
  expectJoint("inner_knee", J::REVOLUTE, "inner_thigh", "inner_shank", 0, 0, -l);
  expectJoint("outer_left_foot_mount", J::FIXED, "outer_left_shank", "outer_left_foot", 0, 0, -l);
  expectJoint("outer_right_foot_mount", J::FIXED, "outer_right_shank", "outer_right_foot", 0, 0,
              -l);
  expectJoint("inner_foot_mount", J::FIXED, "inner_shank", "inner_foot", 0, 0, -l);

  std::vector<urdf::LinkSharedPtr> links;
  model_->getLinks(links);
  EXPECT_EQ(links.size(), 10u) << "base_link + 3 thighs + 3 shanks + 3 feet";
  EXPECT_EQ(model_->joints_.size(), 9u);
}

TEST_P(WalkerUrdfTest, SegmentLengths) {
  // Thigh: hip to knee; shank: knee to the foot point.
  for (const char* knee : {"inner_knee", "outer_knee", "outer_knee_right"}) {
    auto j = joint(knee);
    ASSERT_TRUE(j);
    EXPECT_NEAR(-j->parent_to_joint_origin_transform.position.z, kSegmentLengthM, kExact) << knee;
  }
  for (const char* foot : {"inner_foot_mount", "outer_left_foot_mount", "outer_right_foot_mount"}) {
    auto j = joint(foot);
    ASSERT_TRUE(j);
    EXPECT_NEAR(-j->parent_to_joint_origin_transform.position.z, kSegmentLengthM, kExact) << foot;
  }
}

TEST_P(WalkerUrdfTest, SegmentInertialsMatchTable) {
  for (const auto& [name, spec] : GetParam().segments) {
    auto l = link(name);
    ASSERT_TRUE(l);
    ASSERT_TRUE(l->inertial) << name;
    const auto& in = *l->inertial;
    EXPECT_NEAR(in.mass, spec.mass_kg, kExact) << name;
    EXPECT_NEAR(in.origin.position.x, 0.0, kExact) << name;
    EXPECT_NEAR(in.origin.position.y, 0.0, kExact) << name;
    EXPECT_NEAR(in.origin.position.z, -spec.com_m, kExact) << name;
    EXPECT_NEAR(in.origin.rotation.w, 1.0, kExact) << name;
    EXPECT_NEAR(in.ixx, spec.pitch_inertia_kgm2, kExact) << name;
    EXPECT_NEAR(in.iyy, spec.pitch_inertia_kgm2, kExact) << name;
    const double a = spec.section_a_m, b = spec.section_b_m;
    EXPECT_NEAR(in.izz, spec.mass_kg * (a * a + b * b) / 12.0, kExact) << name;
    EXPECT_EQ(in.ixy, 0.0) << name;
    EXPECT_EQ(in.ixz, 0.0) << name;
    EXPECT_EQ(in.iyz, 0.0) << name;
  }
}

TEST_P(WalkerUrdfTest, InertialsArePhysicallyValid) {
  std::vector<urdf::LinkSharedPtr> links;
  model_->getLinks(links);
  int with_inertial = 0;
  for (const auto& l : links) {
    if (!l->inertial) continue;
    ++with_inertial;
    const auto& in = *l->inertial;
    EXPECT_GT(in.mass, 0.0) << l->name;
    const auto e = symmetricEigenvalues(in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz);
    EXPECT_GT(e[0], 0.0) << l->name << ": inertia must be positive definite";
    EXPECT_GE(e[0] + e[1], e[2]) << l->name << ": triangle inequality";
  }
  EXPECT_EQ(with_inertial, 6) << "three thighs and three shanks carry mass";
  for (const char* massless : {"base_link", "inner_foot", "outer_left_foot", "outer_right_foot"}) {
    auto l = link(massless);
    ASSERT_TRUE(l);
    EXPECT_FALSE(l->inertial) << massless;
  }
}

TEST_P(WalkerUrdfTest, OuterLegsAreMirrorHalves) {
  for (const char* seg : {"thigh", "shank"}) {
    auto left = link(std::string("outer_left_") + seg);
    auto right = link(std::string("outer_right_") + seg);
    ASSERT_TRUE(left && right && left->inertial && right->inertial);
    EXPECT_DOUBLE_EQ(left->inertial->mass, right->inertial->mass) << seg;
    EXPECT_DOUBLE_EQ(left->inertial->origin.position.z, right->inertial->origin.position.z);
    EXPECT_DOUBLE_EQ(left->inertial->iyy, right->inertial->iyy) << seg;
    EXPECT_DOUBLE_EQ(left->inertial->izz, right->inertial->izz) << seg;
  }
}

TEST_P(WalkerUrdfTest, JointLimitsDampingAndMimic) {
  for (const char* knee : {"inner_knee", "outer_knee", "outer_knee_right"}) {
    const double off = std::string(knee) == "inner_knee" ? GetParam().knee_offset_rad
                                                         : GetParam().outer_knee_offset_rad;
    auto j = joint(knee);
    ASSERT_TRUE(j && j->limits) << knee;
    EXPECT_NEAR(j->limits->lower, -off, kExact) << knee << ": the stopper is the lower limit";
    EXPECT_NEAR(j->limits->upper, kKneeUpperRad, kExact) << knee;
  }
  auto hip = joint("hip");
  ASSERT_TRUE(hip && hip->limits);
  EXPECT_NEAR(hip->limits->lower, -kHipLimitRad, kExact);
  EXPECT_NEAR(hip->limits->upper, kHipLimitRad, kExact);
  EXPECT_GT(hip->limits->effort, 0.0) << "the hip is driven by the motor";

  // Damping: per knee DOF (walker.urdf: 0.15 N m s/rad); the outer pair's one DOF carries it on
  // outer_knee. The hip's damping and friction are its gear train's.
  auto damping = [this](const char* name) {
    auto j = joint(name);
    return (j && j->dynamics) ? j->dynamics->damping : 0.0;
  };
  EXPECT_NEAR(damping("inner_knee"), GetParam().knee_damping_nms, kExact);
  EXPECT_NEAR(damping("outer_knee"), GetParam().knee_damping_nms, kExact);
  EXPECT_NEAR(damping("outer_knee_right"), 0.0, kExact);
  EXPECT_NEAR(damping("hip"), GetParam().hip_damping_nms, kExact);
  EXPECT_NEAR(hip->dynamics ? hip->dynamics->friction : 0.0, GetParam().hip_friction_nm, kExact);

  auto mimic = joint("outer_knee_right");
  ASSERT_TRUE(mimic);
  ASSERT_TRUE(mimic->mimic) << "outer_knee_right must mimic outer_knee";
  EXPECT_EQ(mimic->mimic->joint_name, "outer_knee");
  EXPECT_NEAR(mimic->mimic->multiplier, 1.0, kExact);
  EXPECT_NEAR(mimic->mimic->offset, 0.0, kExact);
  for (const char* name : {"hip", "inner_knee", "outer_knee"}) {
    auto j = joint(name);
    ASSERT_TRUE(j);
    EXPECT_FALSE(j->mimic) << name;
  }
}

TEST_P(WalkerUrdfTest, VisualsHaveDistinctLegColours) {
  auto colour = [this](const std::string& name) {
    auto l = link(name);
    EXPECT_TRUE(l && l->visual && l->visual->material) << name << " needs a visual with a colour";
    return (l && l->visual && l->visual->material) ? l->visual->material->color : urdf::Color();
  };
  const urdf::Color inner = colour("inner_thigh");
  const urdf::Color outer = colour("outer_left_thigh");
  for (const char* name : {"inner_thigh", "inner_shank"}) {
    const urdf::Color c = colour(name);
    EXPECT_TRUE(c.r == inner.r && c.g == inner.g && c.b == inner.b) << name;
  }
  for (const char* name :
       {"outer_left_thigh", "outer_left_shank", "outer_right_thigh", "outer_right_shank"}) {
    const urdf::Color c = colour(name);
    EXPECT_TRUE(c.r == outer.r && c.g == outer.g && c.b == outer.b) << name;
  }
  EXPECT_GT(saturation(inner), 0.9);
  EXPECT_GT(saturation(outer), 0.9);
  const double dh = std::fabs(hueDeg(inner) - hueDeg(outer));
  EXPECT_GT(std::min(dh, 360.0 - dh), 90.0) << "inner and outer legs must look different";
  for (const char* foot : {"inner_foot", "outer_left_foot", "outer_right_foot"}) {
    auto l = link(foot);
    ASSERT_TRUE(l && l->visual && l->visual->geometry) << foot;
    EXPECT_EQ(l->visual->geometry->type, urdf::Geometry::SPHERE) << foot;
  }
  auto base = link("base_link");
  ASSERT_TRUE(base && base->visual && base->visual->geometry);
  EXPECT_EQ(base->visual->geometry->type, urdf::Geometry::CYLINDER) << "the hip shaft";
}

INSTANTIATE_TEST_SUITE_P(EveryModel, WalkerUrdfTest,
                         ::testing::Values(robotSpec(), uniformSpec(), identifiedSpec()),
                         [](const ::testing::TestParamInfo<ModelSpec>& info) {
                           return info.param.robot_name;
                         });

// ---- Table 2: the robot after improvement ----

TEST(RobotUrdf, KneeOffsetIsTwoDegrees) {
  auto model = load("walker.urdf");
  ASSERT_TRUE(model);
  for (const char* knee : {"inner_knee", "outer_knee", "outer_knee_right"}) {
    EXPECT_NEAR(model->getJoint(knee)->limits->lower, -2.0 * kPi / 180.0, kExact) << knee;
  }
}

TEST(RobotUrdf, OuterPairSumsToTable2) {
  auto model = load("walker.urdf");
  ASSERT_TRUE(model);
  struct Row {
    const char* seg;
    double mass_kg, com_m, inertia_kgm2;
  };
  for (const Row& row : {Row{"thigh", 4.26, 0.080, 0.1411}, Row{"shank", 1.29, 0.195, 0.0266}}) {
    const auto& l = model->getLink(std::string("outer_left_") + row.seg)->inertial;
    const auto& r = model->getLink(std::string("outer_right_") + row.seg)->inertial;
    const double m = l->mass + r->mass;
    EXPECT_NEAR(m, row.mass_kg, kExact) << row.seg;
    const double com = -(l->mass * l->origin.position.z + r->mass * r->origin.position.z) / m;
    EXPECT_NEAR(com, row.com_m, kExact) << row.seg;
    // Both halves' centres lie on the same pitch axis, so their pitch inertias add.
    EXPECT_NEAR(l->iyy + r->iyy, row.inertia_kgm2, kExact) << row.seg;
  }
}

TEST(RobotUrdf, InnerLegMatchesTable2) {
  auto model = load("walker.urdf");
  ASSERT_TRUE(model);
  const auto& t = model->getLink("inner_thigh")->inertial;
  const auto& s = model->getLink("inner_shank")->inertial;
  EXPECT_NEAR(t->mass, 3.88, kExact);
  EXPECT_NEAR(-t->origin.position.z, 0.0784, kExact);
  EXPECT_NEAR(t->iyy, 0.109, kExact);
  EXPECT_NEAR(s->mass, 1.20, kExact);
  EXPECT_NEAR(-s->origin.position.z, 0.192, kExact);
  EXPECT_NEAR(s->iyy, 0.0251, kExact);
}

// Table 2's "thigh and shank" rows are the lumped legs, printed rounded.
TEST(RobotUrdf, LumpedLegsMatchTable2WithinRounding) {
  auto model = load("walker.urdf");
  ASSERT_TRUE(model);
  const LumpedLeg inner = lump(*model, {"inner_thigh"}, {"inner_shank"}, kSegmentLengthM);
  EXPECT_NEAR(inner.mass_kg, 5.08, kExact);
  EXPECT_NEAR(inner.com_from_hip_m, 0.200, 0.0005);
  EXPECT_NEAR(inner.pitch_inertia_kgm2, 0.378, 0.01 * 0.378);

  const LumpedLeg outer = lump(*model, {"outer_left_thigh", "outer_right_thigh"},
                               {"outer_left_shank", "outer_right_shank"}, kSegmentLengthM);
  EXPECT_NEAR(outer.mass_kg, 5.55, kExact);
  EXPECT_NEAR(outer.com_from_hip_m, 0.200, 0.0005);
  EXPECT_NEAR(outer.pitch_inertia_kgm2, 0.4320, 0.01 * 0.4320);
}

// ---- Table 1: the uniform-bar analytical model ----

TEST(UniformUrdf, SegmentsAreTable1Links2And3) {
  auto model = load("walker_uniform.urdf");
  ASSERT_TRUE(model);
  for (const char* name : {"inner_thigh", "inner_shank"}) {
    const auto& in = model->getLink(name)->inertial;
    EXPECT_NEAR(in->mass, 2.0, kExact) << name;
    EXPECT_NEAR(-in->origin.position.z, 0.20, kExact) << name;
    EXPECT_NEAR(in->iyy, 2.0 * 0.4 * 0.4 / 12.0, kExact) << name;
    EXPECT_NEAR(in->iyy, 0.027, 0.0005) << name << ": Table 1 prints 0.027";
  }
}

TEST(UniformUrdf, OuterPairIsOneTable1Leg) {
  auto model = load("walker_uniform.urdf");
  ASSERT_TRUE(model);
  for (const char* seg : {"thigh", "shank"}) {
    const auto& l = model->getLink(std::string("outer_left_") + seg)->inertial;
    const auto& r = model->getLink(std::string("outer_right_") + seg)->inertial;
    EXPECT_NEAR(l->mass + r->mass, 2.0, kExact) << seg;
    EXPECT_NEAR(-l->origin.position.z, 0.20, kExact) << seg;
    EXPECT_NEAR(-r->origin.position.z, 0.20, kExact) << seg;
    EXPECT_NEAR(l->iyy + r->iyy, 2.0 * 0.4 * 0.4 / 12.0, kExact) << seg;
  }
}

// Table 1's link 1 (the support leg as one body): 4.0 kg, 0.80 m, offset 0.40 m from the
// foot, I1 = 0.21 (0.2133 rounded).
TEST(UniformUrdf, LumpedLegsAreTable1Link1) {
  auto model = load("walker_uniform.urdf");
  ASSERT_TRUE(model);
  const LumpedLeg inner = lump(*model, {"inner_thigh"}, {"inner_shank"}, kSegmentLengthM);
  const LumpedLeg outer = lump(*model, {"outer_left_thigh", "outer_right_thigh"},
                               {"outer_left_shank", "outer_right_shank"}, kSegmentLengthM);
  for (const LumpedLeg& leg : {inner, outer}) {
    EXPECT_NEAR(leg.mass_kg, 4.0, kExact);
    EXPECT_NEAR(2 * kSegmentLengthM - leg.com_from_hip_m, 0.40, kExact) << "offset from the foot";
    EXPECT_NEAR(leg.pitch_inertia_kgm2, 4.0 * 0.8 * 0.8 / 12.0, kExact);
    EXPECT_NEAR(leg.pitch_inertia_kgm2, 0.21, 0.005) << "Table 1 prints 0.21";
  }
}

}  // namespace
}  // namespace walker_description

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

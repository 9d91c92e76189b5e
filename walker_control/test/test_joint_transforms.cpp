// walker_state_publisher's transforms (walker_control/joint_transforms.h) are
// robot_state_publisher's: each moving joint's transform equals its KDL segment's pose at the same
// position (what robot_state_publisher publishes), for the three URDFs and positions across the
// joints' ranges, the mimic joint included; the fixed joints' transforms are their origins.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>
#include <kdl_parser/kdl_parser.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "walker_control/joint_transforms.h"

namespace walker_control {
namespace {

std::string readUrdf(const std::string& name) {
  std::ifstream in(std::string(WALKER_DESCRIPTION_DIR) + "/urdf/" + name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void expectMatchesKdl(const std::string& urdf_name, const std::map<std::string, double>& q) {
  const std::string urdf = readUrdf(urdf_name);
  const JointTransforms ours = JointTransforms::fromUrdf(urdf);
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(urdf, tree)) << urdf_name;
  std::map<std::string, const KDL::Segment*> by_child;
  for (const auto& e : tree.getSegments()) by_child[e.first] = &e.second.segment;
  const std::vector<LinkTransform> moving = ours.movingTransforms(q);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf);
  std::size_t expected_moving = 0;
  for (const auto& j : model->joints_)
    if (j.second->type != urdf::Joint::FIXED &&
        q.count(j.second->mimic ? j.second->mimic->joint_name : j.first))
      ++expected_moving;
  EXPECT_EQ(moving.size(), expected_moving) << urdf_name;
  for (const LinkTransform& t : moving) {
    const KDL::Segment& segment = *by_child.at(t.child);
    const urdf::JointConstSharedPtr joint = model->getJoint(segment.getJoint().getName());
    double position = q.at(joint->mimic ? joint->mimic->joint_name : joint->name);
    if (joint->mimic) position = joint->mimic->multiplier * position + joint->mimic->offset;
    const KDL::Frame f = segment.pose(position);
    double x, y, z, w;
    f.M.GetQuaternion(x, y, z, w);
    const double sign = (x * t.quaternion_xyzw[0] + y * t.quaternion_xyzw[1] +
                         z * t.quaternion_xyzw[2] + w * t.quaternion_xyzw[3]) < 0
                            ? -1.0
                            : 1.0;  // q and -q are one rotation
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t.xyz_m[i], f.p(i), 1e-12) << t.child;
    EXPECT_NEAR(sign * t.quaternion_xyzw[0], x, 1e-12) << t.child;
    EXPECT_NEAR(sign * t.quaternion_xyzw[1], y, 1e-12) << t.child;
    EXPECT_NEAR(sign * t.quaternion_xyzw[2], z, 1e-12) << t.child;
    EXPECT_NEAR(sign * t.quaternion_xyzw[3], w, 1e-12) << t.child;
  }
  for (const LinkTransform& t : ours.fixedTransforms()) {
    const KDL::Frame f = by_child.at(t.child)->pose(0.0);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t.xyz_m[i], f.p(i), 1e-12) << t.child;
  }
}

TEST(JointTransforms, EachMovingJointIsItsKdlSegmentsPose) {
  for (const char* urdf : {"walker.urdf", "walker_uniform.urdf", "walker_identified.urdf"})
    for (double hip : {-1.2, -0.3, 0.0, 0.45, 1.4})
      for (double knee : {-0.03, 0.0, 0.2, 1.1})
        expectMatchesKdl(urdf, {{"hip", hip}, {"inner_knee", knee}, {"outer_knee", 0.5 * knee}});
}

TEST(JointTransforms, AJointWithoutAFinitePositionIsLeftOut) {
  const JointTransforms t = JointTransforms::fromUrdf(readUrdf("walker.urdf"));
  EXPECT_EQ(t.movingTransforms({}).size(), 0u);
  // The mimic outer_knee_right follows outer_knee: both or neither.
  const auto outer = t.movingTransforms({{"outer_knee", 0.3}});
  EXPECT_EQ(outer.size(), 2u);
  EXPECT_EQ(t.movingTransforms({{"hip", std::nan("")}}).size(), 0u);
}

TEST(JointTransforms, ATextThatIsNoUrdfIsRefused) {
  EXPECT_THROW(JointTransforms::fromUrdf("<robot"), std::invalid_argument);
  EXPECT_THROW(JointTransforms::fromUrdf(std::string(100000, '<')), std::invalid_argument);
}

}  // namespace
}  // namespace walker_control

// The mass matrix and gravity terms agree with KDL's (composite-rigid-body and recursive
// Newton-Euler algorithms) on a chain built straight from the URDF's links and joints: from the
// stance foot up the stance leg, across the hip, down the swing leg.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include "test_support.h"

namespace walker_sim::test {
namespace {
KDL::RigidBodyInertia linkInertia(const urdf::ModelInterface& model, const std::string& name,
                                  const KDL::Vector& frame_offset) {
  const auto& in = model.getLink(name)->inertial;
  const KDL::Vector com(in->origin.position.x, in->origin.position.y, in->origin.position.z);
  const KDL::RotationalInertia about_com(in->ixx, in->iyy, in->izz, in->ixy, in->ixz, in->iyz);
  // RigidBodyInertia(m, c, Ic): Ic about the centre of mass, c in the segment frame.
  return KDL::RigidBodyInertia(in->mass, com - frame_offset, about_com);
}

double jointZ(const urdf::ModelInterface& model, const std::string& joint) {
  return model.getJoint(joint)->parent_to_joint_origin_transform.position.z;
}

// Links of one planar leg (the outer pair's two links summed by KDL).
struct LegLinks {
  std::vector<std::string> thighs, shanks;
  std::string knee;
};

KDL::RigidBodyInertia sum(const urdf::ModelInterface& model, const std::vector<std::string>& links,
                          const KDL::Vector& offset) {
  KDL::RigidBodyInertia total = KDL::RigidBodyInertia::Zero();
  for (const auto& l : links) total = total + linkInertia(model, l, offset);
  return total;
}

KDL::Chain chainFromStanceFoot(const urdf::ModelInterface& model, const LegLinks& stance,
                               const LegLinks& swing) {
  const double stance_thigh = -jointZ(model, stance.knee);
  const double swing_thigh = -jointZ(model, swing.knee);
  // Shank length from the fixed foot joint of the first shank.
  auto shankLength = [&](const std::string& shank) {
    for (const auto& j : model.getLink(shank)->child_joints)
      if (j->type == urdf::Joint::FIXED) return -j->parent_to_joint_origin_transform.position.z;
    ADD_FAILURE() << shank << " has no foot";
    return 0.0;
  };
  const double stance_shank = shankLength(stance.shanks.front());
  const double swing_shank = shankLength(swing.shanks.front());
  KDL::Chain chain;
  // A KDL segment's inertia is expressed in its tip frame.
  // Stance shank, reversed: joint at the foot, tip at its link frame (the knee), +l_shank up.
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotY),
                                KDL::Frame(KDL::Vector(0, 0, stance_shank)),
                                sum(model, stance.shanks, KDL::Vector::Zero())));
  // Stance thigh, reversed: joint at the knee, tip at its link frame (the hip).
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotY),
                                KDL::Frame(KDL::Vector(0, 0, stance_thigh)),
                                sum(model, stance.thighs, KDL::Vector::Zero())));
  // Swing thigh: joint at the hip (its link frame), tip at the knee.
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotY),
                                KDL::Frame(KDL::Vector(0, 0, -swing_thigh)),
                                sum(model, swing.thighs, KDL::Vector(0, 0, -swing_thigh))));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotY),
                                KDL::Frame(KDL::Vector(0, 0, -swing_shank)),
                                sum(model, swing.shanks, KDL::Vector(0, 0, -swing_shank))));
  return chain;
}

void compareWithKdl(const std::string& urdf_file) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdfPath(urdf_file));
  ASSERT_TRUE(urdf);
  const LegLinks inner{{"inner_thigh"}, {"inner_shank"}, "inner_knee"};
  const LegLinks outer{{"outer_left_thigh", "outer_right_thigh"},
                       {"outer_left_shank", "outer_right_shank"},
                       "outer_knee"};
  const WalkerModel model(loadWalkerFromUrdfFile(urdfPath(urdf_file)));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Leg stance : {Leg::kInner, Leg::kOuter}) {
    const KDL::Chain chain = stance == Leg::kInner ? chainFromStanceFoot(*urdf, inner, outer)
                                                   : chainFromStanceFoot(*urdf, outer, inner);
    KDL::ChainDynParam dynamics(chain, KDL::Vector(0, 0, -model.parameters().gravity_mps2));
    for (int trial = 0; trial < 20; ++trial) {
      const Vector3 theta(kPi + 0.5 * u(rng), 1.0 * u(rng), 1.5 * u(rng));
      const Vector4 phi = model.bodyAngles(stance, theta);
      // KDL's joints are relative: q = (phi0, phi1 - phi0, phi2 - phi1, phi3 - phi2).
      KDL::JntArray q(4);
      // The reversed stance segments point from foot to hip: a body at paper angle phi has its
      // link frame rotated by phi about +y; the reversed frame keeps that rotation.
      q(0) = phi[0];
      q(1) = phi[1] - phi[0];
      q(2) = phi[2] - phi[1];
      q(3) = phi[3] - phi[2];
      KDL::JntSpaceInertiaMatrix h(4);
      KDL::JntArray g(4);
      ASSERT_GE(dynamics.JntToMass(q, h), 0);
      ASSERT_GE(dynamics.JntToGravity(q, g), 0);
      Eigen::Matrix4d relative_to_body;
      relative_to_body << 1, 0, 0, 0, -1, 1, 0, 0, 0, -1, 1, 0, 0, 0, -1, 1;
      Eigen::Matrix<double, 4, 3> locked;  // body rates from the phase-1 coordinates' rates
      locked << 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
      const Eigen::Matrix<double, 4, 3> map = relative_to_body * locked;
      const Matrix3 kdl_mass = map.transpose() * h.data * map;
      const Vector3 kdl_gravity = map.transpose() * g.data;
      const Matrix3 mass = model.massMatrix(stance, theta);
      const Vector3 gravity = model.gravityForces(stance, theta);
      EXPECT_LT((mass - kdl_mass).norm(), 1e-12 * kdl_mass.norm()) << urdf_file << "\n"
                                                                   << mass << "\n\n"
                                                                   << kdl_mass;
      EXPECT_LT((gravity - kdl_gravity).norm(), 1e-12 * (1.0 + kdl_gravity.norm()))
          << urdf_file << " " << gravity.transpose() << " vs " << kdl_gravity.transpose();
    }
  }
}
}  // namespace

TEST(KdlDynamics, UniformModelMatches) { compareWithKdl("walker_uniform.urdf"); }
TEST(KdlDynamics, RobotModelMatches) { compareWithKdl("walker.urdf"); }
TEST(KdlDynamics, IdentifiedModelMatches) { compareWithKdl("walker_identified.urdf"); }

}  // namespace walker_sim::test

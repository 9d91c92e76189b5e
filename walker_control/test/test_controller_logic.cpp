// The controller node's logic without a master: malformed JointStates are rejected and counted,
// commands echo the state's stamp, ground truth pairs by stamp, the law and the phase estimator
// are the core's.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "walker_control/ros/controller_logic.h"

using walker_control::ControllerLogic;
using walker_control::ControllerOptions;
using walker_control::HipCommand;
using walker_control::JointStateError;

namespace {
sensor_msgs::JointState state(double hip, double inner, double outer, double t = 1.0) {
  sensor_msgs::JointState m;
  m.header.stamp = ros::Time(t);
  m.name = {"hip", "inner_knee", "outer_knee"};
  m.position = {hip, inner, outer};
  m.velocity = {0.0, 0.0, 0.0};
  m.effort = {0.0, 0.0, 0.0};
  return m;
}

ControllerOptions options(
    walker_control::Theta3Source source = walker_control::Theta3Source::kEstimate) {
  ControllerOptions o;
  o.law.gain_nm_per_rad = 6.0;
  o.law.max_torque_nm = 20.0;
  o.law.theta3_source = source;
  return o;
}
}  // namespace

TEST(ControllerLogic, AnswersWithTheStateStampAndTheLaw) {
  ControllerLogic logic(options());
  HipCommand c;
  std::string why;
  // Outer knee flexes first: the outer pair swings, its knee is free.
  ASSERT_TRUE(logic.onJointState(state(0.3, 0.0, 0.5, 2.5), &c, &why)) << why;
  EXPECT_EQ(c.stamp, ros::Time(2.5));
  EXPECT_EQ(c.swing, walker_control::SwingLeg::kOuter);
  EXPECT_TRUE(c.knee_free);
  // Outer swings: alpha = -hip, beta = outer knee; theta3 = -0.15 + 0.5 = 0.35; T2 = -2.1;
  // the hip motor sense is -T2 for the outer pair.
  EXPECT_NEAR(c.theta3_rad, 0.35, 1e-12);
  EXPECT_NEAR(c.torque_nm, 2.1, 1e-12);
  EXPECT_TRUE(why.empty());
}

TEST(ControllerLogic, LockedKneeMeansZeroTorque) {
  ControllerLogic logic(options());
  HipCommand c;
  std::string why;
  ASSERT_TRUE(logic.onJointState(state(0.3, 0.0, 0.0), &c, &why));
  EXPECT_FALSE(c.knee_free);
  EXPECT_EQ(c.torque_nm, 0.0);
}

TEST(ControllerLogic, RejectsAndCountsMalformedStates) {
  ControllerLogic logic(options());
  HipCommand c;
  std::string why;
  sensor_msgs::JointState m = state(0.1, 0.0, 0.2);
  m.name[1] = "left_knee";
  EXPECT_FALSE(logic.onJointState(m, &c, &why));
  EXPECT_NE(why.find("inner_knee"), std::string::npos) << why;

  m = state(0.1, 0.0, 0.2);
  m.position.pop_back();
  why.clear();
  EXPECT_FALSE(logic.onJointState(m, &c, &why));
  EXPECT_NE(why.find("sizes differ"), std::string::npos) << why;

  m = state(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.2);
  why.clear();
  EXPECT_FALSE(logic.onJointState(m, &c, &why));
  m = state(0.1, 0.0, 0.2);
  m.velocity[2] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(logic.onJointState(m, &c, &why));

  sensor_msgs::JointState empty;
  EXPECT_FALSE(logic.onJointState(empty, &c, &why));

  const auto& n = logic.counters();
  EXPECT_EQ(n.rejected[static_cast<int>(JointStateError::kMissingJoint)], 2u);  // renamed, empty
  EXPECT_EQ(n.rejected[static_cast<int>(JointStateError::kSizeMismatch)], 1u);
  EXPECT_EQ(n.rejected[static_cast<int>(JointStateError::kNonFinite)], 2u);
  EXPECT_EQ(n.rejectedTotal(), 5u);
  EXPECT_EQ(n.joint_states, 0u);
  EXPECT_EQ(n.commands, 0u);
  // And it still works afterwards.
  why.clear();
  EXPECT_TRUE(logic.onJointState(state(0.1, 0.0, 0.2), &c, &why)) << why;
}

TEST(ControllerLogic, MalformedAfterGoodNeverReadsStaleIndices) {
  // A good message fills the name cache; an empty one and partial ones must not use it.
  ControllerLogic logic(options());
  HipCommand c;
  std::string why;
  ASSERT_TRUE(logic.onJointState(state(0.1, 0.0, 0.2), &c, &why));
  sensor_msgs::JointState partial = state(0.1, 0.0, 0.2);
  partial.name.pop_back();
  partial.position.pop_back();
  partial.velocity.pop_back();
  partial.effort.pop_back();
  EXPECT_FALSE(logic.onJointState(partial, &c, &why));
  sensor_msgs::JointState empty;
  EXPECT_FALSE(logic.onJointState(empty, &c, &why));
  EXPECT_FALSE(logic.onJointState(empty, &c, &why));
  sensor_msgs::JointState single;
  single.name = {"hip"};
  single.position = {0.1};
  EXPECT_FALSE(logic.onJointState(single, &c, &why));
  EXPECT_EQ(logic.counters().rejectedTotal(), 4u);
  why.clear();
  EXPECT_TRUE(logic.onJointState(state(0.1, 0.0, 0.2), &c, &why)) << why;
}

TEST(ControllerLogic, ExtraJointsAndAnyOrderAreFine) {
  ControllerLogic logic(options());
  HipCommand c;
  std::string why;
  sensor_msgs::JointState m;
  m.header.stamp = ros::Time(3.0);
  m.name = {"outer_knee_right", "outer_knee", "hip", "inner_knee"};
  m.position = {0.5, 0.5, 0.3, 0.0};
  ASSERT_TRUE(logic.onJointState(m, &c, &why)) << why;
  EXPECT_NEAR(c.torque_nm, 2.1, 1e-12);
}

TEST(ControllerLogic, GroundTruthPairsByStampInEitherOrder) {
  ControllerLogic logic(options(walker_control::Theta3Source::kGroundTruth));
  HipCommand c;
  std::string why;
  walker_msgs::WalkerState truth;
  truth.header.stamp = ros::Time(1.0);
  truth.theta_rad[2] = 0.2;
  truth.slope_rad = 0.01;
  // JointState first: no command until the WalkerState of its stamp.
  EXPECT_FALSE(logic.onJointState(state(0.3, 0.0, 0.5, 1.0), &c, &why));
  ASSERT_TRUE(logic.onWalkerState(truth, &c, &why));
  EXPECT_EQ(c.stamp, ros::Time(1.0));
  EXPECT_NEAR(c.theta3_rad, 0.21, 1e-12);
  EXPECT_NEAR(c.torque_nm, 6.0 * 0.21, 1e-12);  // outer swings: hip torque = -T2 = k*theta3
  // WalkerState first.
  truth.header.stamp = ros::Time(1.001);
  EXPECT_FALSE(logic.onWalkerState(truth, &c, &why));
  ASSERT_TRUE(logic.onJointState(state(0.3, 0.0, 0.5, 1.001), &c, &why));
  EXPECT_EQ(c.stamp, ros::Time(1.001));
  // A WalkerState of another stamp does not answer.
  truth.header.stamp = ros::Time(1.003);
  EXPECT_FALSE(logic.onJointState(state(0.3, 0.0, 0.5, 1.002), &c, &why));
  EXPECT_FALSE(logic.onWalkerState(truth, &c, &why));
  EXPECT_EQ(logic.counters().commands, 2u);
}

TEST(ControllerLogic, GainAndSaturationChangeLive) {
  ControllerLogic logic(options());
  HipCommand c;
  std::string why;
  logic.setGain(10.0);
  ASSERT_TRUE(logic.onJointState(state(0.3, 0.0, 0.5), &c, &why));
  EXPECT_NEAR(c.torque_nm, 3.5, 1e-12);
  logic.setMaxTorque(1.0);
  ASSERT_TRUE(logic.onJointState(state(0.3, 0.0, 0.5), &c, &why));
  EXPECT_NEAR(c.torque_nm, 1.0, 1e-12);
}

TEST(KneeStoppers, FromTheUrdfLowerLimits) {
  const std::string urdf =
      R"(<robot name="w"><link name="base_link"/><link name="a"/><link name="b"/><link name="c"/>
    <joint name="hip" type="revolute"><parent link="base_link"/><child link="a"/><axis xyz="0 1 0"/>
      <limit lower="-1.5" upper="1.5" effort="10" velocity="10"/></joint>
    <joint name="inner_knee" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
      <limit lower="-0.0349" upper="1.6" effort="10" velocity="10"/></joint>
    <joint name="outer_knee" type="revolute"><parent link="base_link"/><child link="c"/><axis xyz="0 1 0"/>
      <limit lower="0" upper="1.6" effort="10" velocity="10"/></joint></robot>)";
  double inner = 1, outer = 1;
  EXPECT_EQ(walker_control::kneeStoppersFromUrdf(urdf, &inner, &outer), "");
  EXPECT_DOUBLE_EQ(inner, -0.0349);
  EXPECT_DOUBLE_EQ(outer, 0.0);
  std::string bad = urdf;
  bad.replace(bad.find("outer_knee"), 10, "outer_kne3");
  EXPECT_NE(walker_control::kneeStoppersFromUrdf(bad, &inner, &outer).find("outer_knee"),
            std::string::npos);
}

// The old reader took any stopper in (-0.5, 0] rad (-0.49: the knee locked 28 deg bent) and a
// lower limit of "nan" as 0; the model allows at most 20 deg, and numbers are checked as text.
TEST(KneeStoppers, RefusesImplausibleStoppersNamingTheJoint) {
  const std::string urdf =
      R"(<robot name="w"><link name="base_link"/><link name="a"/><link name="c"/>
    <joint name="inner_knee" type="revolute"><parent link="base_link"/><child link="a"/><axis xyz="0 1 0"/>
      <limit lower="-0.349" upper="1.6" effort="10" velocity="10"/></joint>
    <joint name="outer_knee" type="revolute"><parent link="base_link"/><child link="c"/><axis xyz="0 1 0"/>
      <limit lower="LOWER" upper="1.6" effort="10" velocity="10"/></joint></robot>)";
  const auto stoppers = [&urdf](const std::string& lower) {
    std::string text = urdf;
    text.replace(text.find("LOWER"), 5, lower);
    double inner = 1, outer = 1;
    return walker_control::kneeStoppersFromUrdf(text, &inner, &outer);
  };
  EXPECT_EQ(stoppers("-0.034906585"), "");
  EXPECT_EQ(stoppers("-0.49"),
            "joint 'outer_knee' has lower limit -0.49 rad; the knee stopper must be in "
            "[-0.349066, 0] rad (at most 20 deg bent)");
  EXPECT_NE(stoppers("0.1").find("joint 'outer_knee' has lower limit 0.1 rad"), std::string::npos);
  EXPECT_EQ(stoppers("nan"),
            "joint 'outer_knee': <limit lower=\"nan\">: 'nan' is not a decimal number (line 5)");
  EXPECT_NE(stoppers("-1e999").find("-1e999 is beyond the range of a double"), std::string::npos);
}

// A robot_description nested 100000 deep overflowed the stack in urdfdom's parser (the
// controller node crashed with SIGSEGV at start); now it is an error string, which the node
// reports as a bad /robot_description and refuses to start.
TEST(KneeStoppers, DeepNestingIsAnErrorNotACrash) {
  std::string deep = "<robot name=\"w\">";
  for (int i = 0; i < 100000; ++i) deep += "<a>";
  for (int i = 0; i < 100000; ++i) deep += "</a>";
  deep += "</robot>";
  double inner = 1, outer = 1;
  EXPECT_EQ(walker_control::kneeStoppersFromUrdf(deep, &inner, &outer),
            "XML nested 100001 deep (at most 64 allowed; level 65 at line 1)");
  EXPECT_EQ(inner, 1.0);
  EXPECT_EQ(outer, 1.0);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(ControllerLogic, JointStateStampedOutOfTheWindowIsRejectedAndCounted) {
  ControllerLogic logic(options());
  HipCommand c;
  std::string why;
  sensor_msgs::JointState far = state(0.3, 0.0, 0.5);
  far.header.stamp.sec = 4000000000U;  // beyond ros::Duration's range from any now
  EXPECT_FALSE(logic.onJointState(far, ros::Time(1.7e9), &c, &why));
  EXPECT_NE(why.find("ahead"), std::string::npos) << why;
  EXPECT_EQ(logic.counters().rejected[static_cast<int>(JointStateError::kStampOutOfRange)], 1U);
  EXPECT_FALSE(logic.haveState());
  // A state in the window is answered with its stamp.
  why.clear();
  ASSERT_TRUE(logic.onJointState(state(0.3, 0.0, 0.5, 1.7e9 - 0.001), ros::Time(1.7e9), &c, &why))
      << why;
  EXPECT_EQ(c.stamp, ros::Time(1.7e9 - 0.001));
}

TEST(ControllerLogic, TunablesMustBeFiniteAndInRange) {
  EXPECT_EQ(walker_control::checkTunables(6.0, 20.0), "");
  EXPECT_NE(walker_control::checkTunables(std::nan(""), 20.0), "");
  EXPECT_NE(walker_control::checkTunables(6.0, std::nan("")), "");
  EXPECT_NE(walker_control::checkTunables(std::numeric_limits<double>::infinity(), 20.0), "");
  EXPECT_NE(walker_control::checkTunables(-1.0, 20.0), "");
  EXPECT_NE(walker_control::checkTunables(16.0, 20.0), "");
  EXPECT_NE(walker_control::checkTunables(6.0, 0.0), "");
  EXPECT_NE(walker_control::checkTunables(6.0, 101.0), "");
  EXPECT_NE(walker_control::checkTunables(std::nan(""), 20.0).find("k = nan"), std::string::npos);
}

namespace {
// The test URDF of KneeStoppers.FromTheUrdfLowerLimits: hip [-1.5, 1.5] rad, 10 rad/s; the knees
// [-0.0349, 1.6] and [0, 1.6] rad, 20 rad/s.
std::string limitsUrdf(const std::string& inner_knee_limit =
                           R"(lower="-0.0349" upper="1.6" effort="10" velocity="20")") {
  return R"(<robot name="w"><link name="base_link"/><link name="a"/><link name="b"/><link name="c"/>
    <joint name="hip" type="revolute"><parent link="base_link"/><child link="a"/><axis xyz="0 1 0"/>
      <limit lower="-1.5" upper="1.5" effort="10" velocity="10"/></joint>
    <joint name="inner_knee" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
      <limit )" +
         inner_knee_limit + R"(/></joint>
    <joint name="outer_knee" type="revolute"><parent link="base_link"/><child link="c"/><axis xyz="0 1 0"/>
      <limit lower="0" upper="1.6" effort="10" velocity="20"/></joint></robot>)";
}

walker_control::JointPlausibility urdfPlausibility() {
  walker_control::WalkerJointLimits limits;
  EXPECT_EQ(walker_control::jointLimitsFromUrdf(limitsUrdf(), &limits), "");
  return walker_control::JointPlausibility(limits, walker_control::PlausibilityMargins{});
}
}  // namespace

TEST(JointLimits, RangesAndVelocitiesFromTheUrdf) {
  walker_control::WalkerJointLimits limits;
  ASSERT_EQ(walker_control::jointLimitsFromUrdf(limitsUrdf(), &limits), "");
  EXPECT_DOUBLE_EQ(limits[0].lower_rad, -1.5);
  EXPECT_DOUBLE_EQ(limits[0].upper_rad, 1.5);
  EXPECT_DOUBLE_EQ(limits[0].velocity_radps, 10.0);
  EXPECT_DOUBLE_EQ(limits[1].lower_rad, -0.0349);
  EXPECT_DOUBLE_EQ(limits[1].upper_rad, 1.6);
  EXPECT_DOUBLE_EQ(limits[2].lower_rad, 0.0);
  EXPECT_DOUBLE_EQ(limits[2].velocity_radps, 20.0);
  // What the checks cannot use is refused with the joint's name, and *limits is kept.
  const std::string zero_velocity = walker_control::jointLimitsFromUrdf(
      limitsUrdf(R"(lower="-0.0349" upper="1.6" effort="10" velocity="0")"), &limits);
  EXPECT_NE(zero_velocity.find("joint 'inner_knee'"), std::string::npos) << zero_velocity;
  EXPECT_NE(zero_velocity.find("velocity"), std::string::npos) << zero_velocity;
  const std::string empty_range = walker_control::jointLimitsFromUrdf(
      limitsUrdf(R"(lower="1.6" upper="1.6" effort="10" velocity="20")"), &limits);
  EXPECT_NE(empty_range.find("joint 'inner_knee' has the range [1.6, 1.6]"), std::string::npos)
      << empty_range;
  EXPECT_DOUBLE_EQ(limits[1].lower_rad, -0.0349);
}

// A JointState with an angle outside the URDF's range + joint_angle_margin, or a rate beyond its
// velocity limit x joint_velocity_factor, is rejected and counted (a broken encoder's 3.4e6 rad
// was accepted as finite), with the joint, the value and the bound in the explanation.
TEST(ControllerLogic, RejectsAndCountsImplausibleAnglesAndRates) {
  ControllerOptions o = options();
  o.plausibility = urdfPlausibility();
  ControllerLogic logic(o);
  HipCommand c;
  std::string why;
  EXPECT_FALSE(logic.onJointState(state(3.4e6, 0.0, 0.2), &c, &why));
  EXPECT_EQ(why,
            "hip angle 3.4e+06 rad is outside [-1.6, 1.6] rad (the URDF's range widened by "
            "joint_angle_margin)");
  EXPECT_FALSE(logic.onJointState(state(0.1, -0.14, 0.2), &c, &why));  // 0.1 rad below -0.0349
  EXPECT_NE(why.find("inner_knee angle -0.14 rad is outside [-0.1349, 1.7] rad"), std::string::npos)
      << why;
  sensor_msgs::JointState fast = state(0.1, 0.0, 0.2);
  fast.velocity[2] = -1.6e9;
  EXPECT_FALSE(logic.onJointState(fast, &c, &why));
  EXPECT_NE(why.find("outer_knee rate -1.6e+09 rad/s is beyond +-30 rad/s"), std::string::npos)
      << why;
  fast.velocity = {15.5, 0.0, 0.0};  // the hip's 10 rad/s x 1.5
  EXPECT_FALSE(logic.onJointState(fast, &c, &why));
  EXPECT_NE(why.find("hip rate 15.5"), std::string::npos) << why;
  const auto& n = logic.counters();
  EXPECT_EQ(n.rejected[static_cast<int>(JointStateError::kImplausible)], 4u);
  EXPECT_EQ(n.joint_states, 0u);
  EXPECT_EQ(n.commands, 0u);
  EXPECT_STREQ(walker_control::jointStateErrorName(JointStateError::kImplausible),
               "implausible angle or rate");
  // Inside the bounds (the margin included) it is answered.
  why.clear();
  fast.velocity = {14.9, -29.9, 29.9};
  fast.position = {1.59, -0.13, 1.69};
  EXPECT_TRUE(logic.onJointState(fast, &c, &why)) << why;
  EXPECT_TRUE(logic.onJointState(state(0.3, 0.0, 0.5), &c, &why)) << why;
  EXPECT_EQ(logic.counters().rejectedTotal(), 4u);
}

// Finite angles near 1.7e308 overflow eq. (10) to inf; k = 0 times inf is NaN, which the
// saturation passed through: the controller published torque_nm = NaN. Now such an answer is
// refused (no command) and counted; with k > 0 the saturated inf is refused too.
TEST(ControllerLogic, NeverCommandsANonFiniteTorque) {
  ControllerOptions o = options();
  o.law.gain_nm_per_rad = 0.0;
  ControllerLogic logic(o);  // no URDF limits: the output check alone
  HipCommand c;
  c.torque_nm = 123.0;
  std::string why;
  // The inner knee flexed: the inner leg swings, theta3 = hip / 2 + inner knee = inf.
  EXPECT_FALSE(logic.onJointState(state(1.7e308, 1.7e308, 0.0, 2.0), &c, &why));
  EXPECT_EQ(c.torque_nm, 123.0);
  EXPECT_NE(why.find("theta3 = inf rad, torque = "), std::string::npos) << why;
  EXPECT_NE(why.find("nan N m (k = 0 N m/rad"), std::string::npos) << why;
  logic.setGain(6.0);
  why.clear();
  EXPECT_FALSE(logic.onJointState(state(1.7e308, 1.7e308, 0.0, 2.001), &c, &why));
  EXPECT_NE(why.find("theta3 = inf rad"), std::string::npos) << why;
  EXPECT_EQ(logic.counters().non_finite_torques, 2u);
  EXPECT_EQ(logic.counters().commands, 0u);
  EXPECT_EQ(logic.lastAnsweredStamp(), ros::Time(0));
  // With the URDF's limits such a state does not get as far as the law.
  o.plausibility = urdfPlausibility();
  ControllerLogic bounded(o);
  EXPECT_FALSE(bounded.onJointState(state(1.7e308, 1.7e308, 0.0), &c, &why));
  EXPECT_EQ(bounded.counters().rejected[static_cast<int>(JointStateError::kImplausible)], 1u);
  EXPECT_EQ(bounded.counters().non_finite_torques, 0u);
  // A finite answer still goes out.
  why.clear();
  ASSERT_TRUE(logic.onJointState(state(0.3, 0.5, 0.0, 2.002), &c, &why)) << why;
  EXPECT_TRUE(std::isfinite(c.torque_nm));
  EXPECT_EQ(c.stamp, ros::Time(2.002));
}

// k = -0.0 (inside [0, 15]; dynparam accepts it) reads as 0: as a start parameter (the options)
// and through reconfigure (setGain).
TEST(ControllerLogic, AGainOfMinusZeroReadsZero) {
  ControllerOptions o = options();
  o.law.gain_nm_per_rad = -0.0;
  ControllerLogic logic(o);
  EXPECT_EQ(logic.law().config().gain_nm_per_rad, 0.0);
  EXPECT_FALSE(std::signbit(logic.law().config().gain_nm_per_rad));
  logic.setGain(6.0);
  logic.setGain(-0.0);
  EXPECT_FALSE(std::signbit(logic.law().config().gain_nm_per_rad));
  EXPECT_FALSE(std::signbit(walker_control::SelfExcitationLaw::unsignedZero(-0.0)));
  EXPECT_EQ(walker_control::SelfExcitationLaw::unsignedZero(-2.5), -2.5);
}

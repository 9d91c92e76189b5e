// The simulation node's mapping code without a master: the world frame and base_link agree with
// the URDF tree and the joint angles; the messages carry what they claim; the MODE_LIMIT_CYCLE
// reset's start states lie on the cycle.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "walker_sim/constants.h"
#include "walker_sim/gait/gait.h"
#include "walker_sim/ros/command_checks.h"
#include "walker_sim/ros/ros_messages.h"
#include "walker_sim/ros/sim_options.h"
#include "walker_sim/ros/world_geometry.h"
#include "walker_sim/state_checks.h"
#include "walker_sim/urdf_loader.h"

using namespace walker_sim;

namespace {
WalkerParameters uniform(double slope_rad = 0.0) {
  WalkerParameters p =
      loadWalkerFromUrdfFile(std::string(WALKER_URDF_DIR) + "/walker_uniform.urdf");
  p.slope_rad = slope_rad;
  return p;
}

Eigen::Vector3d down(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()) * Eigen::Vector3d(0, 0, -1);
}

// The feet through the URDF tree: base_link pose, fixed outer thighs, the joint angles.
void feetThroughUrdf(const WalkerModel& m, const WorldGeometry& w, const HybridState& s,
                     Eigen::Vector3d* inner, Eigen::Vector3d* outer) {
  const Eigen::Isometry3d base = w.basePose(s);
  const walker_control::JointAngles q = jointAngles(m, s.stance, s.theta_rad);
  const auto& in = m.parameters().leg(Leg::kInner);
  const auto& out = m.parameters().leg(Leg::kOuter);
  const double a = std::atan2(base.linear()(0, 2), base.linear()(2, 2));  // about +y
  *outer = base.translation() + out.thigh.length_m * down(a) +
           out.shank.length_m * down(a + q.outer_knee_rad);
  *inner = base.translation() + in.thigh.length_m * down(a + q.hip_rad) +
           in.shank.length_m * down(a + q.hip_rad + q.inner_knee_rad);
}
}  // namespace

TEST(WorldGeometry, FeetFromBaseLinkAndJointsMatchTheCore) {
  for (double slope : {0.0, 0.02, -0.03})
    for (Leg stance : {Leg::kInner, Leg::kOuter}) {
      const WalkerModel model(uniform(slope));
      const WorldGeometry world(model);
      HybridState s;
      s.stance = stance;
      s.theta_rad = Vector3(kPi - 0.12, 0.25, 0.55);  // swing knee bent
      s.stance_foot_m = 1.7;
      Eigen::Vector3d inner, outer;
      feetThroughUrdf(model, world, s, &inner, &outer);
      const Eigen::Vector3d stance_foot = stance == Leg::kInner ? inner : outer;
      const Eigen::Vector3d swing_tip = stance == Leg::kInner ? outer : inner;
      EXPECT_LT((stance_foot - world.stanceFoot(s)).norm(), 1e-12);
      EXPECT_LT((swing_tip - world.swingTip(s)).norm(), 1e-12);
      // The stance foot lies on the floor, which descends along +x on a positive slope.
      EXPECT_NEAR(world.stanceFoot(s).z(), -std::sin(slope) * 1.7, 1e-12);
      // The hip is above and (early in the step) behind the stance foot: x forward.
      EXPECT_GT(world.hip(s).z(), world.stanceFoot(s).z() + 0.7);
      EXPECT_LT(world.hip(s).x(), world.stanceFoot(s).x());
      // The swing leg is behind the hip.
      EXPECT_LT(world.swingTip(s).x(), world.hip(s).x());
    }
}

TEST(Messages, JointStateNamesUnitsAndEffort) {
  const WalkerModel model(uniform());
  HybridState s = paperInitialState(model, 0.22, Leg::kInner);
  sensor_msgs::JointState js;
  fillJointState(model, s, 1.25, &js);
  ASSERT_EQ(js.name, (std::vector<std::string>{"hip", "inner_knee", "outer_knee"}));
  const walker_control::JointAngles q = jointAngles(model, s.stance, s.theta_rad);
  EXPECT_DOUBLE_EQ(js.position[0], q.hip_rad);
  EXPECT_DOUBLE_EQ(js.position[2], q.outer_knee_rad);
  EXPECT_DOUBLE_EQ(js.effort[0], 1.25);
  EXPECT_DOUBLE_EQ(js.effort[1], 0.0);
  // Inner stance, theta1 = pi - theta0, theta2 = theta0: hip = stance thigh - swing thigh = -2
  // theta0.
  const double theta0 = std::asin(0.5 * 0.22 / 0.8);
  EXPECT_NEAR(js.position[0], -2.0 * theta0, 1e-6);
}

TEST(Messages, WalkerStateAndEvent) {
  const WalkerModel model(uniform(0.01));
  const WorldGeometry world(model);
  HybridState s = paperInitialState(model, 0.22, Leg::kOuter);
  SampleExtras x;
  x.hip_torque_nm = -0.5;
  walker_msgs::WalkerState ws;
  fillWalkerState(model, world, s, x, &ws);
  EXPECT_EQ(ws.stance_leg, walker_msgs::WalkerState::LEG_OUTER);
  EXPECT_EQ(ws.phase, walker_msgs::WalkerState::PHASE_KNEE_FREE);
  EXPECT_DOUBLE_EQ(ws.slope_rad, 0.01);
  EXPECT_DOUBLE_EQ(ws.hip_torque_nm, -0.5);
  EXPECT_NEAR(ws.hip_position_m.z, world.hip(s).z(), 1e-15);
  GaitEventRecord e{};
  e.type = EventType::kHeelStrike;
  e.step_length_m = 0.15;
  e.step_duration_s = 0.65;
  walker_msgs::GaitEvent ge;
  fillGaitEvent(e, &ge);
  EXPECT_EQ(ge.type, walker_msgs::GaitEvent::HEEL_STRIKE);
  EXPECT_DOUBLE_EQ(ge.step_length_m, 0.15);
  e.type = EventType::kSwingKneeReload;
  fillGaitEvent(e, &ge);
  EXPECT_EQ(ge.type, walker_msgs::GaitEvent::SWING_KNEE_RELOAD);
  EXPECT_EQ(ge.step_length_m, 0.0);
}

// The reset service's MODE_LIMIT_CYCLE starts: with either leg standing, one step returns to the
// other leg's start and two steps to the same state.
TEST(LimitCycle, StartsWithEitherLegStandingAreOnTheCycle) {
  for (const char* file : {"walker_uniform.urdf", "walker.urdf"}) {
    SCOPED_TRACE(file);
    walker_control::SelfExcitationConfig law;
    law.gain_nm_per_rad = 6.0;  // both walk at 6 on the level (the robot's map is two steps)
    law.theta3_source = walker_control::Theta3Source::kGroundTruth;
    analysis::GaitSystem system(loadWalkerFromUrdfFile(std::string(WALKER_URDF_DIR) + "/" + file),
                                law);
    const analysis::LimitCycle c = analysis::findLimitCycle(system, analysis::LimitCycleOptions());
    ASSERT_TRUE(c.found) << c.failure;
    for (Leg stance : {Leg::kInner, Leg::kOuter}) {
      HybridState start = c.startWith(stance);
      ASSERT_EQ(start.stance, stance);
      start.time_s = 0.0;
      const analysis::StepMapResult two = system.run(start, 2);
      ASSERT_TRUE(two.ok) << eventName(two.failure);
      const HybridState& after_one = two.steps[0].end_state;
      EXPECT_LT(
          (after_one.theta_rad - c.startWith(otherLeg(stance)).theta_rad).cwiseAbs().maxCoeff(),
          1e-6);
      EXPECT_LT((two.end.theta_rad - start.theta_rad).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_NEAR(two.end.time_s, c.period_s, 1e-6);
    }
  }
}

TEST(CommandChecks, EachRejectionHasItsVerdict) {
  CommandChecks checks;
  checks.reject_above_nm = 50.0;
  walker_ros_utils::CommandSourceGate gate({"/walker_control"});
  const ros::Time now(1.7e9);
  walker_msgs::HipTorque m;
  m.header.stamp = ros::Time(1.7e9 - 0.001);
  m.torque_nm = 3.0;
  EXPECT_EQ(checkCommand(m, "/walker_control", now, checks, &gate), CommandVerdict::kAccepted);
  EXPECT_EQ(checkCommand(m, "/intruder", now, checks, &gate), CommandVerdict::kForeignSource);
  EXPECT_EQ(gate.rejected(), 1U);
  m.header.stamp.sec = 4000000000U;  // the stamp that used to end the process
  EXPECT_EQ(checkCommand(m, "/walker_control", now, checks, &gate),
            CommandVerdict::kStampOutOfRange);
  m.header.stamp = ros::Time();  // unstamped: accepted
  EXPECT_EQ(checkCommand(m, "/walker_control", now, checks, &gate), CommandVerdict::kAccepted);
  m.torque_nm = std::nan("");
  EXPECT_EQ(checkCommand(m, "/walker_control", now, checks, &gate), CommandVerdict::kNonFinite);
  m.torque_nm = 51.0;
  EXPECT_EQ(checkCommand(m, "/walker_control", now, checks, &gate), CommandVerdict::kOutOfRange);
  // Lockstep matches stamps instead of computing with them: any well-formed stamp passes here.
  checks.check_stamp = false;
  m.torque_nm = 1.0;
  m.header.stamp.sec = 4000000000U;
  EXPECT_EQ(checkCommand(m, "/walker_control", ros::Time(), checks, &gate),
            CommandVerdict::kAccepted);
  m.header.stamp.nsec = 1000000000U;
  EXPECT_EQ(checkCommand(m, "/walker_control", ros::Time(), checks, &gate),
            CommandVerdict::kStampOutOfRange);
}

TEST(StateChecks, AGaitStateIsIntegrableAndAbsurdOnesAreNot) {
  const WalkerModel model(uniform());
  const HybridState start = paperInitialState(model, 0.22, Leg::kInner);
  EXPECT_EQ(whyNotIntegrable(model, start), "");
  HybridState s = start;
  s.omega_radps[1] = 1e150;
  EXPECT_NE(whyNotIntegrable(model, s).find("omega_radps[1]"), std::string::npos);
  s = start;
  s.theta_rad[2] = std::nan("");
  EXPECT_NE(whyNotIntegrable(model, s).find("non-finite"), std::string::npos);
  EXPECT_FALSE(isFinite(s));
  s = start;
  s.omega_radps = Vector3(40.0, -40.0, 40.0);  // each rate allowed, the energy not
  EXPECT_NE(whyNotIntegrable(model, s).find("kinetic energy"), std::string::npos);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// ~rotor_inertia is the rotor's at the motor: the model's hip sees hip_gear_ratio^2 (10^2) times
// it; ~hip_friction_rate_scale is the friction's tanh scale; the defaults change nothing.
TEST(SimOptions, TheModelGetsTheRotorAndTheFrictionRateScale) {
  const WalkerParameters urdf = uniform();
  WalkerParameters p = urdf;
  applyModelOptions(SimNodeOptions(), &p);
  EXPECT_EQ(p.reflectedRotorInertia(), 0.0);
  EXPECT_EQ(p.hip_friction_rate_scale_radps, urdf.hip_friction_rate_scale_radps);
  SimNodeOptions o;
  setParameter(&o.model, "rotor_inertia", 2e-5);
  setParameter(&o.model, "hip_friction_rate_scale", 0.05);
  setParameter(&o.model, "slope_deg", 0.8);
  applyModelOptions(o, &p);
  const WalkerModel model(p);
  EXPECT_DOUBLE_EQ(model.parameters().reflectedRotorInertia(), 10.0 * 10.0 * 2e-5);
  EXPECT_DOUBLE_EQ(model.parameters().hip_friction_rate_scale_radps, 0.05);
  EXPECT_DOUBLE_EQ(model.parameters().slope_rad, 0.8 * kPi / 180.0);
  // A relative hip rate of 1 rad/s (theta2' - theta1') stores 1/2 n^2 J_r in the rotor.
  EXPECT_DOUBLE_EQ(model.rotorKineticEnergy(Vector3(0.0, 1.0, 0.0)), 0.5 * 100.0 * 2e-5);
}

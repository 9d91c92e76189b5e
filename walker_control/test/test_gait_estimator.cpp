// The gait estimator on a synthetic walk (two knee flexions after kinks of the hip): the stream
// detector finds what the batch form (walker_analysis fit --bag's) finds, bit for bit; the logic
// refuses hostile joint states (NaN, missing joints, far-future and out-of-order stamps), counts
// them, and they change no event and no output.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "walker_control/gait_detection.h"
#include "walker_control/gait_estimator.h"
#include "walker_control/joint_names.h"
#include "walker_control/ros/gait_estimator_logic.h"
#include "walker_ros_utils/angles.h"

namespace walker_control {
namespace {
using walker_angles::kPi;
const HeelStrikeOptions kEncoders;

double quantized(double x, double count) { return std::round(x / count) * count; }

// Impacts at 1.0 s (the inner knee flexes after it) and 2.0 s (the outer knee), 1 kHz: the hip
// turns at each impact, the new swing knee flexes for 0.3 s.
const double kImpacts_s[2] = {1.0, 2.0};
JointSample syntheticSample(double t) {
  JointSample s;
  s.t_s = t;
  double hip = 0.3 - 0.1 * t;
  if (t > kImpacts_s[0]) hip -= 0.6 * (t - kImpacts_s[0]);
  if (t > kImpacts_s[1]) hip += 1.2 * (t - kImpacts_s[1]);
  auto flex = [](double since) {
    return since > 0.0 && since < 0.3 ? 0.4 * std::sin(kPi * since / 0.3) : 0.0;
  };
  s.hip_rad = quantized(hip, kEncoders.hip_resolution_rad);
  s.inner_knee_rad = quantized(flex(t - kImpacts_s[0]), kEncoders.knee_resolution_rad);
  s.outer_knee_rad = quantized(flex(t - kImpacts_s[1]), kEncoders.knee_resolution_rad);
  return s;
}

std::vector<JointSample> syntheticWalk() {
  std::vector<JointSample> v;
  for (int i = 0; i <= 3000; ++i) v.push_back(syntheticSample(1e-3 * i));
  return v;
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
const std::string kUrdf = WALKER_DESCRIPTION_DIR "/urdf/walker_uniform.urdf";

TEST(GaitDetection, TheStreamFindsWhatTheBatchFindsBitForBit) {
  const std::vector<JointSample> walk = syntheticWalk();
  const std::vector<DetectedHeelStrike> batch = locateHeelStrikes(walk, kEncoders);
  ASSERT_EQ(batch.size(), 2u);
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(batch[k].t_s, kImpacts_s[k], 1e-3);
  EXPECT_EQ(batch[0].new_swing, SwingLeg::kInner);
  EXPECT_EQ(batch[1].new_swing, SwingLeg::kOuter);

  // The stream with a bounded history, the stoppers known: the same impacts, each reported once
  // its fit window has passed, and a knee strike per flexion.
  GaitEventDetector stream(lockedReadings(walk), kEncoders, 0.5);
  std::vector<DetectedHeelStrike> heel;
  std::vector<DetectedKneeStrike> knee;
  for (const JointSample& s : walk) {
    const std::size_t before = heel.size();
    stream.add(s, &heel, &knee);
    if (heel.size() > before) {
      EXPECT_GE(s.t_s, walk[heel.back().first_flexed_sample].t_s + 0.08);
      EXPECT_LT(s.t_s, walk[heel.back().first_flexed_sample].t_s + 0.08 + 1.5e-3);
    }
    EXPECT_LE(stream.recent().size(), 600u);
  }
  ASSERT_EQ(heel.size(), batch.size());
  for (std::size_t k = 0; k < heel.size(); ++k) {
    EXPECT_EQ(heel[k].t_s, batch[k].t_s);  // bit for bit
    EXPECT_EQ(heel[k].new_swing, batch[k].new_swing);
  }
  ASSERT_EQ(knee.size(), 2u);
  EXPECT_NEAR(knee[0].t_s, kImpacts_s[0] + 0.3, 2e-3);
  EXPECT_EQ(knee[0].swing, SwingLeg::kInner);
  EXPECT_NEAR(knee[1].t_s, kImpacts_s[1] + 0.3, 2e-3);
}

TEST(GaitEstimator, StepLengthIsTheFeetsDistanceFromTheUrdf) {
  const FootPositions feet = FootPositions::fromUrdf(readFile(kUrdf));
  // walker_uniform.urdf: thighs and shanks 0.4 m, straight knees: 2 * 0.8 * sin(hip / 2).
  for (double hip : {0.0, 0.2, -0.35})
    EXPECT_NEAR(feet.footDistance({hip, 0.0, 0.0}), 1.6 * std::sin(std::abs(hip) / 2.0), 1e-12);
  EXPECT_THROW(FootPositions::fromUrdf("<robot name='x'><link name='base_link'/></robot>"),
               std::invalid_argument);
}

sensor_msgs::JointState message(const JointSample& s) {
  sensor_msgs::JointState m;
  m.header.stamp.fromSec(100.0 + s.t_s);
  m.name.assign(kWalkerJointNames.begin(), kWalkerJointNames.end());
  m.position = {s.hip_rad, s.inner_knee_rad, s.outer_knee_rad};
  m.velocity = {0.0, 0.0, 0.0};
  return m;
}

bool finite(const walker_msgs::WalkerState& s) {
  bool ok = std::isfinite(s.hip_torque_nm) && std::isfinite(s.input_power_mechanical_w) &&
            std::isfinite(s.input_power_paper_w);
  for (int k = 0; k < 3; ++k)
    ok = ok && std::isfinite(s.theta_rad[k]) && std::isfinite(s.omega_radps[k]);
  return ok;
}

TEST(GaitEstimatorLogic, HostileJointStatesAreRefusedCountedAndChangeNothing) {
  GaitEstimatorLogicOptions o;
  GaitEstimatorLogic clean(o, FootPositions::fromUrdf(readFile(kUrdf)));
  GaitEstimatorLogic hostile(o, FootPositions::fromUrdf(readFile(kUrdf)));
  const ros::Time now(103.5);
  std::vector<walker_msgs::GaitEvent> clean_events, hostile_events;
  std::uint64_t refused = 0;
  for (const JointSample& s : syntheticWalk()) {
    const sensor_msgs::JointState m = message(s);
    walker_msgs::WalkerState a, b;
    std::string why;
    using V = GaitEstimatorLogic::Verdict;
    const V due = clean.haveState() ? V::kUsed : V::kHeld;  // each state fed when the next comes
    ASSERT_EQ(clean.onJointState(m, now, &clean_events, &a, &why), due) << why;
    // Before each good state, one bad one of each kind.
    sensor_msgs::JointState nan = m, missing = m, future = m, old = m;
    nan.position[1] = std::nan("");
    missing.name[2] = "elbow";
    future.header.stamp = now + ros::Duration(3600.0);
    old.header.stamp = m.header.stamp - ros::Duration(0.0015);
    for (const sensor_msgs::JointState* bad : {&nan, &missing, &future}) {
      walker_msgs::WalkerState untouched;
      EXPECT_EQ(hostile.onJointState(*bad, now, &hostile_events, &untouched, &why), V::kRefused);
      EXPECT_FALSE(why.empty());
      ++refused;
    }
    if (hostile.haveState()) {
      EXPECT_EQ(hostile.onJointState(old, now, &hostile_events, &b, &why), V::kRefused);
      ++refused;
    }
    ASSERT_EQ(hostile.onJointState(m, now, &hostile_events, &b, &why), due) << why;
    EXPECT_TRUE(finite(b));
    EXPECT_EQ(a.theta_rad, b.theta_rad);
    EXPECT_EQ(a.phase, b.phase);
    EXPECT_EQ(a.stance_leg, b.stance_leg);
  }
  const GaitEstimatorCounters& c = hostile.counters();
  EXPECT_EQ(c.rejectedTotal(), refused);
  EXPECT_EQ(c.rejected[static_cast<int>(JointStateError::kNonFinite)], 3001u);
  EXPECT_EQ(c.rejected[static_cast<int>(JointStateError::kMissingJoint)], 3001u);
  EXPECT_EQ(c.rejected[static_cast<int>(JointStateError::kStampOutOfRange)], 3001u);
  EXPECT_EQ(c.rejected_out_of_order, 3000u);
  ASSERT_EQ(hostile_events.size(), clean_events.size());
  int heel_strikes = 0;
  for (std::size_t k = 0; k < clean_events.size(); ++k) {
    EXPECT_EQ(hostile_events[k].header.stamp, clean_events[k].header.stamp);
    EXPECT_EQ(hostile_events[k].step_length_m, clean_events[k].step_length_m);
    EXPECT_TRUE(std::isfinite(clean_events[k].step_length_m));
    heel_strikes += clean_events[k].type == walker_msgs::GaitEvent::HEEL_STRIKE;
  }
  EXPECT_EQ(heel_strikes, 2);
  EXPECT_EQ(clean_events.size(), 4u);  // and two knee strikes
  EXPECT_EQ(c.repeated_stamps, 0u);

  walker_msgs::HipTorque torque;
  torque.torque_nm = std::nan("");
  std::string why;
  EXPECT_FALSE(hostile.onHipTorque(torque, &why));
  EXPECT_EQ(hostile.counters().rejected_hip_torques, 1u);
}
// The driver stamps the frames of one read with the read's time: here every 2 samples share the
// later one's stamp. Only the newest of a stamp is fed (the one the stamp is true of): the same
// heel strikes from half the samples, within 1 ms, the same step lengths within 1 mm.
TEST(GaitEstimatorLogic, OfStatesStampedAlikeTheNewestIsFed) {
  GaitEstimatorLogicOptions o;
  GaitEstimatorLogic clean(o, FootPositions::fromUrdf(readFile(kUrdf)));
  GaitEstimatorLogic batched(o, FootPositions::fromUrdf(readFile(kUrdf)));
  const std::vector<JointSample> walk = syntheticWalk();
  const ros::Time now(103.5);
  std::vector<walker_msgs::GaitEvent> clean_events, batched_events;
  std::string why;
  for (std::size_t i = 0; i < walk.size(); ++i) {
    walker_msgs::WalkerState state;
    clean.onJointState(message(walk[i]), now, &clean_events, &state, &why);
    sensor_msgs::JointState late = message(walk[i]);
    late.header.stamp = message(walk[std::min(walk.size() - 1, i / 2 * 2 + 1)]).header.stamp;
    EXPECT_NE(batched.onJointState(late, now, &batched_events, &state, &why),
              GaitEstimatorLogic::Verdict::kRefused);
  }
  EXPECT_EQ(batched.counters().repeated_stamps, 1500u);
  ASSERT_EQ(clean_events.size(), 4u);
  ASSERT_EQ(batched_events.size(), clean_events.size());
  for (std::size_t k = 0; k < clean_events.size(); ++k) {
    EXPECT_NEAR((batched_events[k].header.stamp - clean_events[k].header.stamp).toSec(), 0.0, 1e-3);
    EXPECT_NEAR(batched_events[k].step_length_m, clean_events[k].step_length_m, 1e-3);
  }
}
}  // namespace
}  // namespace walker_control

// The gait estimator on a synthetic walk (two knee flexions after kinks of the hip): the stream
// detector finds what the batch form (walker_analysis fit --bag's) finds, bit for bit; the logic
// refuses hostile joint states (NaN, missing joints, far-future and out-of-order stamps), counts
// them, and they change no event and no output; an IMU's pitch replaces eq. (10)'s in the
// odometry without a jump (at its start and when it stops), and hostile IMU samples (NaN, non-unit
// or missing orientations, far-future, unstamped and backwards stamps, turns too fast) are refused,
// counted and change nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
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

// The largest move of the hip between two estimates, m, and whether every estimate is finite.
struct Path {
  double max_step_m = 0.0;
  bool finite = true;
  double last_x = std::nan(""), last_z = std::nan("");
  void add(const GaitEstimate& e) {
    finite = finite && std::isfinite(e.hip_x_m) && std::isfinite(e.hip_z_m) &&
             std::isfinite(e.pitch_rad) && std::isfinite(e.swing_foot_x_m) &&
             std::isfinite(e.stance_foot_x_m);
    if (std::isfinite(last_x))
      max_step_m = std::max(max_step_m, std::hypot(e.hip_x_m - last_x, e.hip_z_m - last_z));
    last_x = e.hip_x_m;
    last_z = e.hip_z_m;
  }
};

TEST(GaitEstimator, AnImuGivingEq10sPitchChangesNothing) {
  const FootPositions feet = FootPositions::fromUrdf(readFile(kUrdf));
  GaitEstimatorOptions o;
  o.locked = lockedReadings(syntheticWalk());
  GaitEstimator plain(o, feet), imu(o, feet);
  for (const JointSample& s : syntheticWalk()) {
    const JointAngles q{s.hip_rad, s.inner_knee_rad, s.outer_knee_rad};
    ASSERT_EQ(imu.addImuPitch(s.t_s, -0.5 * s.hip_rad), ImuPitchError::kNone);
    plain.add(s.t_s, q, JointAngles(), nullptr);
    imu.add(s.t_s, q, JointAngles(), nullptr);
    EXPECT_TRUE(imu.estimate().pitch_from_imu);
    EXPECT_FALSE(plain.estimate().pitch_from_imu);
    EXPECT_NEAR(imu.estimate().hip_x_m, plain.estimate().hip_x_m, 1e-12);
    EXPECT_NEAR(imu.estimate().hip_z_m, plain.estimate().hip_z_m, 1e-12);
  }
  EXPECT_EQ(imu.heelStrikes(), 2u);
  EXPECT_GT(plain.estimate().hip_x_m, 0.1);  // it walked forward
}

// The body leaning 0.1 rad forward of eq. (10)'s symmetry, from 0.5 s to 1.5 s only (then the IMU
// falls silent): the odometry takes the IMU's pitch while it is recent, and the hip never jumps,
// at the IMU's first sample, nor when it stops (the fallback after imu_timeout).
TEST(GaitEstimator, TheImusPitchIsUsedWhileRecentAndTheHipNeverJumps) {
  const FootPositions feet = FootPositions::fromUrdf(readFile(kUrdf));
  GaitEstimatorOptions o;
  o.locked = lockedReadings(syntheticWalk());
  GaitEstimator plain(o, feet), imu(o, feet);
  Path plain_path, imu_path;
  int with_imu = 0;
  double last_imu_pitch = std::nan("");
  for (const JointSample& s : syntheticWalk()) {
    const JointAngles q{s.hip_rad, s.inner_knee_rad, s.outer_knee_rad};
    if (s.t_s >= 0.5 && s.t_s <= 1.5) {
      last_imu_pitch = -0.5 * s.hip_rad + 0.1;
      ASSERT_EQ(imu.addImuPitch(s.t_s, last_imu_pitch), ImuPitchError::kNone);
    }
    plain.add(s.t_s, q, JointAngles(), nullptr);
    imu.add(s.t_s, q, JointAngles(), nullptr);
    plain_path.add(plain.estimate());
    imu_path.add(imu.estimate());
    if (std::abs(s.t_s - (1.5 + o.imu_timeout_s)) < 1e-6) continue;  // at the timeout: either
    const bool expected = s.t_s >= 0.5 && s.t_s <= 1.5 + o.imu_timeout_s;
    EXPECT_EQ(imu.estimate().pitch_from_imu, expected) << s.t_s;
    if (expected) {
      ++with_imu;
      EXPECT_EQ(imu.estimate().pitch_rad, last_imu_pitch);  // after 1.5 s: the last sample's
    } else {
      EXPECT_DOUBLE_EQ(imu.estimate().pitch_rad, -0.5 * s.hip_rad);
    }
  }
  EXPECT_GT(with_imu, 1000);
  EXPECT_TRUE(imu_path.finite);
  // 1 kHz: the hip moves well under 2 mm a sample; a jump at a change of source would be the foot's
  // 0.8 m times the 0.1 rad: 80 mm.
  EXPECT_LT(plain_path.max_step_m, 2e-3);
  EXPECT_LT(imu_path.max_step_m, 2e-3);
  EXPECT_EQ(imu.heelStrikes(), plain.heelStrikes());
}

TEST(GaitEstimator, ImuPitchesNotFiniteBackwardsOrTurningTooFastAreRefused) {
  const FootPositions feet = FootPositions::fromUrdf(readFile(kUrdf));
  GaitEstimatorOptions o;
  GaitEstimator e(o, feet);
  EXPECT_EQ(e.addImuPitch(1.0, std::nan("")), ImuPitchError::kNonFinite);
  EXPECT_EQ(e.addImuPitch(std::nan(""), 0.0), ImuPitchError::kNonFinite);
  EXPECT_EQ(e.addImuPitch(1.0, 0.1), ImuPitchError::kNone);
  EXPECT_EQ(e.addImuPitch(0.999, 0.1), ImuPitchError::kOutOfOrder);
  // 10 rad/s: 0.01 rad in 1 ms (plus 1 mrad) is allowed, 0.1 rad is not.
  EXPECT_EQ(e.addImuPitch(1.001, 0.2), ImuPitchError::kTooFast);
  EXPECT_EQ(e.addImuPitch(1.001, 0.11), ImuPitchError::kNone);
  EXPECT_EQ(e.addImuPitch(std::numeric_limits<double>::infinity(), 0.11),
            ImuPitchError::kNonFinite);
}

sensor_msgs::Imu imuMessage(double t_s, double pitch_rad) {
  sensor_msgs::Imu m;
  m.header.stamp.fromSec(100.0 + t_s);
  m.orientation.y = std::sin(0.5 * pitch_rad);
  m.orientation.w = std::cos(0.5 * pitch_rad);
  return m;
}

// The logic as the nodelet runs it, with ~imu_topic: before each good IMU sample one hostile one of
// each kind; the odometry the same as with the good ones alone, finite, never jumping.
TEST(GaitEstimatorLogic, HostileImuSamplesAreRefusedCountedAndChangeNothing) {
  GaitEstimatorLogicOptions o;
  GaitEstimatorLogic clean(o, FootPositions::fromUrdf(readFile(kUrdf)));
  GaitEstimatorLogic hostile(o, FootPositions::fromUrdf(readFile(kUrdf)));
  const ros::Time now(103.5);
  std::vector<walker_msgs::GaitEvent> clean_events, hostile_events;
  std::string why;
  Path path;
  std::uint64_t refused = 0;
  for (const JointSample& s : syntheticWalk()) {
    const sensor_msgs::Imu good = imuMessage(s.t_s, -0.5 * s.hip_rad + 0.05);
    EXPECT_TRUE(clean.onImu(good, now, &why)) << why;
    sensor_msgs::Imu nan = good, long_q = good, none = good, future = good, unstamped = good,
                     old = good, fast = good;
    nan.orientation.x = std::nan("");
    long_q.orientation.w *= 1.1;
    none.orientation_covariance[0] = -1.0;
    future.header.stamp = now + ros::Duration(3600.0);
    unstamped.header.stamp = ros::Time();
    old.header.stamp = good.header.stamp - ros::Duration(0.0015);
    fast = imuMessage(s.t_s, -0.5 * s.hip_rad + 0.05 + 0.5);
    std::vector<const sensor_msgs::Imu*> bad = {&nan, &long_q, &none, &future, &unstamped};
    if (s.t_s > 0.0) bad.push_back(&old);
    if (s.t_s > 0.0) bad.push_back(&fast);
    for (const sensor_msgs::Imu* b : bad) {
      why.clear();
      EXPECT_FALSE(hostile.onImu(*b, now, &why));
      EXPECT_FALSE(why.empty());
      ++refused;
    }
    EXPECT_TRUE(hostile.onImu(good, now, &why)) << why;
    walker_msgs::WalkerState a, b;
    clean.onJointState(message(s), now, &clean_events, &a, &why);
    const auto verdict = hostile.onJointState(message(s), now, &hostile_events, &b, &why);
    EXPECT_EQ(a.hip_position_m.x, b.hip_position_m.x);
    EXPECT_EQ(a.hip_position_m.z, b.hip_position_m.z);
    if (verdict == GaitEstimatorLogic::Verdict::kUsed) path.add(hostile.estimator().estimate());
  }
  const GaitEstimatorCounters& c = hostile.counters();
  EXPECT_EQ(c.rejectedImus(), refused);
  EXPECT_EQ(c.rejected_imu_orientations, 3u * 3001u);
  EXPECT_EQ(c.rejected_imu_stamps, 2u * 3001u);
  EXPECT_EQ(c.rejected_imu_out_of_order, 3000u);
  EXPECT_EQ(c.rejected_imu_too_fast, 3000u);
  EXPECT_EQ(c.imus, 3001u);
  EXPECT_EQ(c.rejectedTotal(), 0u);  // the joint states' count: none refused
  EXPECT_TRUE(hostile.estimator().estimate().pitch_from_imu);
  EXPECT_TRUE(path.finite);
  EXPECT_LT(path.max_step_m, 2e-3);
  EXPECT_EQ(hostile_events.size(), clean_events.size());
  EXPECT_EQ(hostile_events.size(), 4u);
}
}  // namespace
}  // namespace walker_control

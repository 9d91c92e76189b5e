#include "walker_control/ros/gait_estimator_logic.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace walker_control {
namespace {
std::uint8_t legOf(SwingLeg leg) {
  return leg == SwingLeg::kInner ? walker_msgs::WalkerState::LEG_INNER
                                 : walker_msgs::WalkerState::LEG_OUTER;
}
}  // namespace

GaitEstimatorLogic::GaitEstimatorLogic(const GaitEstimatorLogicOptions& options,
                                       const FootPositions& feet)
    : options_(options), estimator_(options.estimator, feet), reader_(options.plausibility) {}

GaitEstimatorLogic::Verdict GaitEstimatorLogic::onJointState(
    const sensor_msgs::JointState& msg, const ros::Time& now,
    std::vector<walker_msgs::GaitEvent>* events, walker_msgs::WalkerState* state,
    std::string* why) {
  const walker_ros_utils::StampVerdict verdict =
      walker_ros_utils::checkStamp(msg.header.stamp, now, options_.stamp_window);
  // A gait needs times: an unstamped state is refused too.
  if (!walker_ros_utils::stampAccepted(verdict) ||
      verdict == walker_ros_utils::StampVerdict::kUnstamped) {
    ++counters_.rejected[static_cast<int>(JointStateError::kStampOutOfRange)];
    if (why)
      *why = "JointState " +
             walker_ros_utils::describeStamp(msg.header.stamp, now, options_.stamp_window, verdict);
    return Verdict::kRefused;
  }
  if (have_state_ && msg.header.stamp < last_stamp_) {
    ++counters_.rejected_out_of_order;
    if (why) {
      std::ostringstream s;
      s << "JointState stamped " << msg.header.stamp << " s, before the last one accepted ("
        << last_stamp_ << " s)";
      *why = s.str();
    }
    return Verdict::kRefused;
  }
  JointStateReading reading;
  const JointStateError error = reader_.read(msg, &reading, why);
  if (error != JointStateError::kNone) {
    ++counters_.rejected[static_cast<int>(error)];
    return Verdict::kRefused;
  }
  ++counters_.joint_states;
  if (have_state_ && msg.header.stamp == last_stamp_) {
    ++counters_.repeated_stamps;
    held_.push_back(reading);
    return Verdict::kHeld;
  }
  // A later stamp: the last of the states held is fed, at its stamp.
  const bool first = !have_state_;
  const JointStateReading feed = first ? reading : held_.back();
  const ros::Time feed_stamp = held_stamp_;
  held_ = {reading};
  held_stamp_ = msg.header.stamp;
  last_stamp_ = msg.header.stamp;
  have_state_ = true;
  if (first) return Verdict::kHeld;
  buffer_.clear();
  estimator_.add(feed_stamp.toSec(), feed.position, feed.velocity, &buffer_);

  for (const EstimatedGaitEvent& e : buffer_) {
    walker_msgs::GaitEvent m;
    m.header.stamp.fromSec(e.t_s);
    m.type = e.kind == GaitEventKind::kHeelStrike ? walker_msgs::GaitEvent::HEEL_STRIKE
                                                  : walker_msgs::GaitEvent::KNEE_STRIKE;
    m.stance_leg = legOf(e.stance_before);
    m.step_index = e.step_index;
    m.step_length_m = e.step_length_m;
    m.step_duration_s = e.step_duration_s;
    for (int k = 0; k < 3; ++k) m.theta_rad[k] = e.theta_rad[k];
    m.description = "estimated from the encoders";
    if (e.kind == GaitEventKind::kHeelStrike)
      ++counters_.heel_strikes;
    else
      ++counters_.knee_strikes;
    if (events) events->push_back(m);
  }
  if (state) {
    const GaitEstimate& g = estimator_.estimate();
    state->header.stamp = feed_stamp;
    state->header.frame_id = options_.odom_frame;
    state->hip_position_m.x = g.hip_x_m;
    state->hip_position_m.y = 0.0;
    state->hip_position_m.z = g.hip_z_m;
    state->phase = g.swing_knee_free ? walker_msgs::WalkerState::PHASE_KNEE_FREE
                                     : walker_msgs::WalkerState::PHASE_KNEE_LOCKED;
    state->stance_leg = legOf(g.stance);
    state->step_index = g.step_index;
    for (int k = 0; k < 3; ++k) {
      state->theta_rad[k] = g.theta_rad[k];
      state->omega_radps[k] = g.omega_radps[k];
    }
    // The torque commanded now, in phase 1 only (the controller commands 0 in phase 2).
    const double torque = g.swing_knee_free ? hip_torque_nm_ : 0.0;
    const SwingLeg swing = g.stance == SwingLeg::kInner ? SwingLeg::kOuter : SwingLeg::kInner;
    const double t2 = SelfExcitationLaw::swingTorqueFromHipMotorTorque(torque, swing);
    state->hip_torque_nm = torque;
    state->input_power_paper_w = std::abs(g.omega_radps[1] * t2);
    state->input_power_mechanical_w = t2 * (g.omega_radps[1] - g.omega_radps[0]);
  }
  return Verdict::kUsed;
}

bool GaitEstimatorLogic::onImu(const sensor_msgs::Imu& msg, const ros::Time& now,
                               std::string* why) {
  const walker_ros_utils::StampVerdict verdict =
      walker_ros_utils::checkStamp(msg.header.stamp, now, options_.stamp_window);
  if (!walker_ros_utils::stampAccepted(verdict) ||
      verdict == walker_ros_utils::StampVerdict::kUnstamped) {
    ++counters_.rejected_imu_stamps;
    if (why)
      *why = "Imu " +
             walker_ros_utils::describeStamp(msg.header.stamp, now, options_.stamp_window, verdict);
    return false;
  }
  const auto& q = msg.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  // sensor_msgs/Imu: orientation_covariance[0] = -1 says there is no orientation.
  if (msg.orientation_covariance[0] == -1.0 || !std::isfinite(norm) ||
      std::abs(norm - 1.0) > 1e-3) {
    ++counters_.rejected_imu_orientations;
    if (why) {
      std::ostringstream s;
      s << "Imu orientation (" << q.x << ", " << q.y << ", " << q.z << ", " << q.w << ")"
        << (msg.orientation_covariance[0] == -1.0 ? " not given (covariance[0] = -1)"
                                                  : " is not a unit quaternion");
      *why = s.str();
    }
    return false;
  }
  // base_link's rotation about +y: the pitch of the Z-Y-X (yaw, pitch, roll) angles.
  const double sin_pitch = 2.0 * (q.w * q.y - q.z * q.x) / (norm * norm);
  const double pitch = std::asin(std::max(-1.0, std::min(1.0, sin_pitch)));
  const ImuPitchError error = estimator_.addImuPitch(msg.header.stamp.toSec(), pitch);
  if (error == ImuPitchError::kNone) {
    ++counters_.imus;
    last_imu_stamp_ = msg.header.stamp;
    return true;
  }
  std::ostringstream s;
  if (error == ImuPitchError::kNonFinite) {
    ++counters_.rejected_imu_orientations;
    s << "Imu pitch " << pitch << " rad at " << msg.header.stamp << " s is not finite";
  } else if (error == ImuPitchError::kOutOfOrder) {
    ++counters_.rejected_imu_out_of_order;
    s << "Imu stamped " << msg.header.stamp << " s, before the last one accepted ("
      << last_imu_stamp_ << " s)";
  } else {
    ++counters_.rejected_imu_too_fast;
    s << "Imu pitch " << pitch << " rad at " << msg.header.stamp
      << " s turns faster than imu_max_pitch_rate ("
      << estimator_.options().imu_max_pitch_rate_radps << " rad/s) since the last one ("
      << estimator_.estimate().pitch_rad << " rad used now, last IMU at " << last_imu_stamp_
      << " s)";
  }
  if (why) *why = s.str();
  return false;
}

bool GaitEstimatorLogic::onHipTorque(const walker_msgs::HipTorque& msg, std::string* why) {
  if (!std::isfinite(msg.torque_nm)) {
    ++counters_.rejected_hip_torques;
    if (why) *why = "HipTorque torque_nm = " + std::to_string(msg.torque_nm);
    return false;
  }
  hip_torque_nm_ = msg.torque_nm;
  return true;
}

}  // namespace walker_control

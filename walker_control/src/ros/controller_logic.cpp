#include "walker_control/ros/controller_logic.h"

#include <cmath>
#include <sstream>

namespace walker_control {
std::string checkTunables(double k_nm_per_rad, double max_torque_nm) {
  std::ostringstream s;
  if (!(std::isfinite(k_nm_per_rad) && k_nm_per_rad >= kMinGainNmPerRad &&
        k_nm_per_rad <= kMaxGainNmPerRad))
    s << "k = " << k_nm_per_rad << " is out of range: allowed [" << kMinGainNmPerRad << ", "
      << kMaxGainNmPerRad << "] N m/rad";
  if (!(std::isfinite(max_torque_nm) && max_torque_nm > kMinMaxTorqueNm &&
        max_torque_nm <= kMaxMaxTorqueNm))
    s << (s.tellp() > 0 ? "; " : "") << "max_torque = " << max_torque_nm
      << " is out of range: allowed (" << kMinMaxTorqueNm << ", " << kMaxMaxTorqueNm << "] N m";
  return s.str();
}

ControllerLogic::ControllerLogic(const ControllerOptions& options)
    : options_(options),
      law_(options.law),
      estimator_(options.phase),
      reader_(options.plausibility) {}

void ControllerLogic::setMaxTorque(double max_torque_nm) {
  SelfExcitationConfig config = law_.config();
  config.max_torque_nm = max_torque_nm;
  law_ = SelfExcitationLaw(config);
}

bool ControllerLogic::compute(double true_theta3_rad, HipCommand* command, std::string* why) {
  const JointAngles& q = pending_reading_.position;
  const SwingLeg swing = estimator_.swingLeg();
  const bool free = estimator_.swingKneeFree();
  const double theta3 = law_.config().theta3_source == Theta3Source::kGroundTruth
                            ? true_theta3_rad
                            : SelfExcitationLaw::estimateTheta3(q, swing);
  const double torque = law_.hipMotorTorque(q, swing, free, true_theta3_rad);
  pending_ = false;
  // Finite angles can overflow eq. (10) to inf, and k = 0 times inf is NaN, which the
  // saturation passes through: such an answer is no torque to command.
  if (!std::isfinite(theta3) || !std::isfinite(torque)) {
    ++counters_.non_finite_torques;
    if (why) {
      std::ostringstream s;
      s << "no command for the JointState stamped " << last_stamp_
        << " s: the law gave theta3 = " << theta3 << " rad, torque = " << torque
        << " N m (k = " << law_.config().gain_nm_per_rad << " N m/rad; joints hip " << q.hip_rad
        << ", inner_knee " << q.inner_knee_rad << ", outer_knee " << q.outer_knee_rad << " rad)";
      *why = s.str();
    }
    return false;
  }
  command->stamp = last_stamp_;
  command->swing = swing;
  command->knee_free = free;
  command->theta3_rad = theta3;
  command->torque_nm = torque;
  answered_stamp_ = last_stamp_;
  ++counters_.commands;
  return true;
}

bool ControllerLogic::onJointState(const sensor_msgs::JointState& msg, const ros::Time& now,
                                   HipCommand* command, std::string* why) {
  const walker_ros_utils::StampVerdict verdict =
      walker_ros_utils::checkStamp(msg.header.stamp, now, options_.stamp_window);
  if (!walker_ros_utils::stampAccepted(verdict)) {
    ++counters_.rejected[static_cast<int>(JointStateError::kStampOutOfRange)];
    if (why)
      *why = "JointState " +
             walker_ros_utils::describeStamp(msg.header.stamp, now, options_.stamp_window, verdict);
    return false;
  }
  return onJointState(msg, command, why);
}

bool ControllerLogic::onJointState(const sensor_msgs::JointState& msg, HipCommand* command,
                                   std::string* why) {
  JointStateReading reading;
  const JointStateError error = reader_.read(msg, &reading, why);
  if (error != JointStateError::kNone) {
    ++counters_.rejected[static_cast<int>(error)];
    return false;
  }
  if (pending_ && law_.config().theta3_source == Theta3Source::kGroundTruth)
    ++counters_.unpaired;  // the previous one never got its WalkerState
  ++counters_.joint_states;
  estimator_.update(reading.position);
  pending_reading_ = reading;
  pending_ = true;
  last_stamp_ = msg.header.stamp;
  have_state_ = true;
  if (law_.config().theta3_source == Theta3Source::kEstimate) return compute(0.0, command, why);
  if (have_truth_ && truth_stamp_ == last_stamp_) return compute(truth_theta3_rad_, command, why);
  return false;
}

bool ControllerLogic::onWalkerState(const walker_msgs::WalkerState& msg, HipCommand* command,
                                    std::string* why) {
  // The true absolute shank angle, from the true vertical (the floor's normal tilts by the slope).
  const double theta3 = msg.theta_rad[2] + msg.slope_rad;
  if (!std::isfinite(theta3)) {
    ++counters_.rejected_walker_states;
    if (why) {
      std::ostringstream s;
      s << "WalkerState theta_rad[2] = " << msg.theta_rad[2] << ", slope_rad = " << msg.slope_rad;
      *why = s.str();
    }
    return false;
  }
  ++counters_.walker_states;
  truth_stamp_ = msg.header.stamp;
  truth_theta3_rad_ = theta3;
  have_truth_ = true;
  if (law_.config().theta3_source == Theta3Source::kGroundTruth && pending_ &&
      truth_stamp_ == last_stamp_)
    return compute(theta3, command, why);
  return false;
}

}  // namespace walker_control

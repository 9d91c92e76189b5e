// walker_gait_estimator's logic without node handles (unit-testable): each JointState checked as
// the controller checks it (walker_control/ros/joint_state_reader.h: names, sizes, non-finite and
// implausible values; its stamp against the clock's window) and, beyond that, stamped after the
// last one accepted (not before it). The driver stamps the frames of one read alike, with the
// read's time: of states stamped alike only the last (the newest frame, the one the stamp is
// true of) is fed, once a later stamp comes, so a late read (a busy host, or an emulator catching
// up) does not move the heel strikes to its time. The accepted ones fed to the GaitEstimator
// (walker_control/gait_estimator.h), its events and state turned into walker_msgs/GaitEvent and
// walker_msgs/WalkerState. A refused message is counted and changes nothing. The hip torque
// commanded (walker/hip_torque) gives the state's hip_torque_nm and input powers. An IMU
// (sensor_msgs/Imu, optional) gives the body pitch instead of eq. (10)'s: its orientation checked
// (given, finite, a unit quaternion), its stamp against the clock's window and after the last one
// accepted, its turn rate bounded (GaitEstimator::addImuPitch); a refused one is counted.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/HipTorque.h>
#include <walker_msgs/WalkerState.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "walker_control/gait_estimator.h"
#include "walker_control/ros/joint_state_reader.h"
#include "walker_ros_utils/stamp_checks.h"

namespace walker_control {
struct GaitEstimatorLogicOptions {
  GaitEstimatorOptions estimator;
  walker_ros_utils::StampWindow stamp_window;
  JointPlausibility plausibility;   // the URDF's limits with the margins
  std::string odom_frame = "odom";  // the estimated state's frame (hip_position_m)
};

struct GaitEstimatorCounters {
  std::uint64_t joint_states = 0;  // accepted
  std::array<std::uint64_t, static_cast<int>(JointStateError::kCount)> rejected{};
  std::uint64_t rejected_out_of_order = 0;  // stamped before the last one accepted
  std::uint64_t repeated_stamps = 0;        // the last one's stamp: only the newest is fed
  std::uint64_t rejected_hip_torques = 0;   // non-finite
  std::uint64_t heel_strikes = 0, knee_strikes = 0;
  std::uint64_t imus = 0;                       // accepted
  std::uint64_t rejected_imu_stamps = 0;        // unstamped, too far ahead of the clock
  std::uint64_t rejected_imu_orientations = 0;  // none given, non-finite, not a unit quaternion
  std::uint64_t rejected_imu_out_of_order = 0;  // stamped before the last one accepted
  std::uint64_t rejected_imu_too_fast = 0;      // turning faster than imu_max_pitch_rate
  std::uint64_t rejectedImus() const {
    return rejected_imu_stamps + rejected_imu_orientations + rejected_imu_out_of_order +
           rejected_imu_too_fast;
  }
  std::uint64_t rejectedTotal() const {
    std::uint64_t n = rejected_out_of_order;
    for (auto r : rejected) n += r;
    return n;
  }
};

class GaitEstimatorLogic {
 public:
  GaitEstimatorLogic(const GaitEstimatorLogicOptions& options, const FootPositions& feet);

  enum class Verdict : std::uint8_t { kUsed, kHeld, kRefused };
  // kUsed: the last state held before it was fed to the estimator (this one is held until a
  // later stamp comes): *events gets the events it completes, *state the estimate at its stamp.
  // kHeld: accepted, nothing to publish yet (the first state, or one stamped as the last).
  // kRefused: why in *why; nothing changes.
  Verdict onJointState(const sensor_msgs::JointState& msg, const ros::Time& now,
                       std::vector<walker_msgs::GaitEvent>* events, walker_msgs::WalkerState* state,
                       std::string* why);
  bool onHipTorque(const walker_msgs::HipTorque& msg, std::string* why);
  // The IMU's orientation (mounted as base_link): its pitch for the odometry. false: refused (why).
  bool onImu(const sensor_msgs::Imu& msg, const ros::Time& now, std::string* why);

  const GaitEstimatorCounters& counters() const { return counters_; }
  const GaitEstimator& estimator() const { return estimator_; }
  bool haveState() const { return have_state_; }
  const ros::Time& lastStamp() const { return last_stamp_; }

 private:
  GaitEstimatorLogicOptions options_;
  GaitEstimator estimator_;
  JointStateReader reader_;
  GaitEstimatorCounters counters_;
  ros::Time last_stamp_;
  ros::Time last_imu_stamp_;
  bool have_state_ = false;
  double hip_torque_nm_ = 0.0;
  std::vector<EstimatedGaitEvent> buffer_;
  // The states of the last stamp, not yet fed.
  std::vector<JointStateReading> held_;
  ros::Time held_stamp_;
};

}  // namespace walker_control

// The controller node's logic without node handles (unit-testable): validates each JointState
// (its form, its stamp, and the plausibility of its angles and rates against the URDF's limits),
// feeds the GaitPhaseEstimator, takes theta3 from the estimate (eq. 10) or, with
// theta3_source = ground_truth, from the WalkerState of the same stamp, and computes the hip
// motor torque with SelfExcitationLaw; a non-finite theta3 or torque is never commanded. The ROS
// wiring is ControllerNodelet.
#pragma once

#include <ros/time.h>
#include <sensor_msgs/JointState.h>
#include <walker_msgs/WalkerState.h>

#include <array>
#include <cstdint>
#include <string>

#include "walker_control/knee_stoppers.h"
#include "walker_control/ros/joint_state_reader.h"
#include "walker_control/self_excitation_law.h"
#include "walker_ros_utils/stamp_checks.h"

namespace walker_control {
struct ControllerOptions {
  SelfExcitationConfig law;
  PhaseEstimatorConfig phase;
  // A JointState whose stamp lies outside this window around the controller's clock is
  // rejected (its stamp would be echoed in the command).
  walker_ros_utils::StampWindow stamp_window;
  // The URDF's joint limits with the margins (joint_angle_margin, joint_velocity_factor); the
  // default has none (only non-finite values are refused).
  JointPlausibility plausibility;
};

// The live-tunable values (dynamic_reconfigure) and the start parameters share these ranges.
constexpr double kMinGainNmPerRad = 0.0, kMaxGainNmPerRad = 15.0;
constexpr double kMinMaxTorqueNm = 0.0, kMaxMaxTorqueNm = 100.0;  // (min, max]
// Empty when k and max_torque may be applied (finite, in range), else why not.
std::string checkTunables(double k_nm_per_rad, double max_torque_nm);

struct ControllerCounters {
  std::uint64_t joint_states = 0;   // accepted
  std::uint64_t walker_states = 0;  // accepted (ground_truth only)
  std::uint64_t commands = 0;
  std::array<std::uint64_t, static_cast<int>(JointStateError::kCount)> rejected{};
  std::uint64_t rejected_walker_states = 0;  // non-finite ground truth
  std::uint64_t unpaired = 0;  // ground_truth: a JointState whose WalkerState never came
  // Answers refused: the law gave a non-finite theta3 or torque (eq. (10) overflowed, k = 0
  // times an infinite theta3); no command was sent.
  std::uint64_t non_finite_torques = 0;
  std::uint64_t rejectedTotal() const {
    std::uint64_t n = rejected_walker_states;
    for (auto r : rejected) n += r;
    return n;
  }
};

struct HipCommand {
  ros::Time stamp;  // the stamp of the JointState answered
  double torque_nm = 0.0;
  double theta3_rad = 0.0;  // what the law used
  SwingLeg swing = SwingLeg::kInner;
  bool knee_free = false;
};

// kneeStoppersFromUrdf (the phase estimator's stoppers): walker_control/knee_stoppers.h.

class ControllerLogic {
 public:
  explicit ControllerLogic(const ControllerOptions& options);

  // Both return true when a command is due (filled in *command). On a rejected message, or an
  // answer refused for a non-finite theta3 or torque (counters().non_finite_torques), they
  // return false and explain in *why (left untouched otherwise).
  bool onJointState(const sensor_msgs::JointState& msg, HipCommand* command, std::string* why);
  // The same, with the stamp judged against now first (options().stamp_window).
  bool onJointState(const sensor_msgs::JointState& msg, const ros::Time& now, HipCommand* command,
                    std::string* why);
  bool onWalkerState(const walker_msgs::WalkerState& msg, HipCommand* command, std::string* why);

  void setGain(double k_nm_per_rad) { law_.setGain(k_nm_per_rad); }
  void setMaxTorque(double max_torque_nm);
  const SelfExcitationLaw& law() const { return law_; }
  const GaitPhaseEstimator& phase() const { return estimator_; }
  const ControllerCounters& counters() const { return counters_; }
  const ControllerOptions& options() const { return options_; }
  // The stamp of the last accepted JointState (zero before the first).
  const ros::Time& lastStamp() const { return last_stamp_; }
  bool haveState() const { return have_state_; }
  // The stamp of the last state answered (zero before the first answer).
  const ros::Time& lastAnsweredStamp() const { return answered_stamp_; }

 private:
  bool compute(double true_theta3_rad, HipCommand* command, std::string* why);

  ControllerOptions options_;
  SelfExcitationLaw law_;
  GaitPhaseEstimator estimator_;
  JointStateReader reader_;
  ControllerCounters counters_;
  ros::Time last_stamp_;
  ros::Time answered_stamp_;
  bool have_state_ = false;

  // The latest accepted JointState, waiting for its WalkerState (ground_truth) or answered.
  JointStateReading pending_reading_;
  bool pending_ = false;
  // The latest WalkerState's stamp and true theta3 (ground_truth).
  ros::Time truth_stamp_;
  double truth_theta3_rad_ = 0.0;
  bool have_truth_ = false;
};

}  // namespace walker_control

// The gait as the robot's encoders show it (ROS-free; library walker_control_gait): the heel and
// knee strikes of walker_control/gait_detection.h on a stream of joint states, each heel strike's
// step length from the leg geometry (the URDF's links, the joint angles at the located impact) and
// its duration, and the state now: the phase and stance leg from the knees, the paper's angles as
// eq. (10) estimates them (the stance thigh and the swing thigh symmetric about the vertical), and
// the leg odometry (REP 105's odom -> base_link): the stance foot fixed on the floor, the hip
// placed from it through the encoders with base_link's pitch from the same symmetry; at each new
// stance leg (its knee's flexion onset) the new stance foot is placed where the hip puts it, so the
// hip's path never jumps. An IMU may give the pitch instead (addImuPitch: its samples refused
// when not finite, older than the last or turning faster than a bound); while its last sample is
// recent the odometry takes its pitch, else eq. (10)'s, and at each change of source the hip stays
// where it is and the stance foot is placed anew from it, so the path never jumps then either.
// The ROS wiring: walker_control::GaitEstimatorNodelet
// (walker_gait_estimator).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "walker_control/gait_detection.h"
#include "walker_control/joint_transforms.h"
#include "walker_control/self_excitation_law.h"

namespace walker_control {
// The feet in base_link (the hip axis) for given joint angles, from the URDF's chain of links.
class FootPositions {
 public:
  // Throws std::invalid_argument naming what is missing (a foot link, a joint of its chain).
  static FootPositions fromUrdf(const std::string& urdf_xml);
  // The feet's distance in the sagittal (x-z) plane, m: the step length when both are on the floor.
  double footDistance(const JointAngles& joints) const;
  // The foot of `leg` in base_link, m: {x, z}.
  std::array<double, 2> foot(const JointAngles& joints, SwingLeg leg) const;  // NaN: no chain

 private:
  JointTransforms transforms_;
};

struct GaitEstimatorOptions {
  HeelStrikeOptions detection;
  // The knees' locked readings: the URDF's stoppers (the driver reports the knees on their
  // stoppers as the URDF's lower limits).
  KneeLockedReadings locked;
  double history_s = 2.0;  // how long a flexion's samples are kept (gait_detection.h)
  // The IMU's pitch is used while its last sample is at most this far from the joint state's
  // time, s; a sample that turns faster than imu_max_pitch_rate_radps since the last one
  // accepted (plus 1 mrad) is refused.
  double imu_timeout_s = 0.1;
  double imu_max_pitch_rate_radps = 10.0;
};

enum class ImuPitchError : std::uint8_t { kNone, kNonFinite, kOutOfOrder, kTooFast };

enum class GaitEventKind : std::uint8_t { kKneeStrike, kHeelStrike };

struct EstimatedGaitEvent {
  GaitEventKind kind = GaitEventKind::kHeelStrike;
  double t_s = 0.0;  // heel strike: the located impact; knee strike: the sample back on the stopper
  SwingLeg stance_before = SwingLeg::kInner;  // the leg standing before the event
  std::uint32_t step_index = 0;               // heel strikes located before this event
  double step_length_m = 0.0;                 // heel strike: the feet's distance at the impact
  double step_duration_s = 0.0;               // heel strike: since the previous one (the first: 0)
  std::array<double, 3> theta_rad{};          // eq. (10)'s estimate at the event, before it
};

struct GaitEstimate {
  double t_s = 0.0;
  bool swing_knee_free = false;
  SwingLeg stance = SwingLeg::kOuter;
  std::uint32_t step_index = 0;  // knee flexions seen (each follows a heel strike)
  // [theta1, theta2, theta3] and their rates as eq. (10) estimates them: theta2 = alpha/2,
  // theta1 = pi - alpha/2, theta3 = alpha/2 + beta (alpha = swing thigh - stance thigh).
  std::array<double, 3> theta_rad{}, omega_radps{};
  double last_step_length_m = 0.0, last_step_duration_s = 0.0;  // the last heel strike's
  // The odometry in odom (x forward along the floor, z up; the first stance foot at the origin):
  // the hip (base_link's origin) and base_link's rotation about +y (-hip / 2: the thighs
  // symmetric about the vertical; or the IMU's, pitch_from_imu), the stance foot and the swing
  // foot (the swing leg's foot link).
  double hip_x_m = 0.0, hip_z_m = 0.0, pitch_rad = 0.0;
  bool pitch_from_imu = false;
  double stance_foot_x_m = 0.0, stance_foot_z_m = 0.0;
  double swing_foot_x_m = 0.0, swing_foot_z_m = 0.0;
};

class GaitEstimator {
 public:
  GaitEstimator(const GaitEstimatorOptions& options, const FootPositions& feet);

  // One joint state (finite, stamped after the last one: the caller checks; GaitEstimatorLogic
  // does). Appends the events it completes to *events (a heel strike a fit window after it).
  void add(double t_s, const JointAngles& position, const JointAngles& velocity,
           std::vector<EstimatedGaitEvent>* events);

  // An IMU's body pitch at t_s (base_link's rotation about +y, rad), used by the next add()s while
  // recent (options' imu_timeout_s). Refused (nothing changes): non-finite, stamped before the last
  // one accepted, or turning faster than imu_max_pitch_rate_radps since it.
  ImuPitchError addImuPitch(double t_s, double pitch_rad);

  const GaitEstimate& estimate() const { return estimate_; }
  std::uint64_t heelStrikes() const { return heel_strikes_; }
  std::uint64_t kneeStrikes() const { return knee_strikes_; }
  const GaitEstimatorOptions& options() const { return options_; }

 private:
  GaitEstimatorOptions options_;
  FootPositions feet_;
  GaitEventDetector detector_;
  GaitEstimate estimate_;
  std::uint64_t heel_strikes_ = 0, knee_strikes_ = 0;
  bool have_heel_strike_ = false;
  double last_heel_strike_s_ = 0.0;
  std::vector<DetectedHeelStrike> heel_buffer_;
  std::vector<DetectedKneeStrike> knee_buffer_;
  bool have_imu_ = false;
  double imu_t_s_ = 0.0, imu_pitch_rad_ = 0.0;
};

// Eq. (10)'s angles and rates for the joints, `swing` swinging.
void estimateAngles(const JointAngles& position, const JointAngles& velocity, SwingLeg swing,
                    std::array<double, 3>* theta_rad, std::array<double, 3>* omega_radps);

}  // namespace walker_control

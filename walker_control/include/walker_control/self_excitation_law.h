// The self-excitation law of Ono, Takahashi and Shimada (IJRR 2001): T2 = -k * theta3, applied
// while the swing knee is free. ROS-free; shared by the controller node, the simulator's tools
// and the tests. Signs and joint senses: docs/conventions.md.
#pragma once

#include <cstdint>
#include <string>

namespace walker_control {
enum class SwingLeg : std::uint8_t {
  kInner = 0,
  kOuter = 1,
};

enum class Theta3Source : std::uint8_t {
  kGroundTruth = 0,  // the true absolute shank angle (simulation only)
  kEstimate = 1,     // eq. (10): alpha/2 + beta from the relative joint angles
};

// Relative joint angles, as the robot's encoders give them (URDF joint angles).
struct JointAngles {
  double hip_rad = 0.0;         // inner thigh - outer thigh
  double inner_knee_rad = 0.0;  // inner shank - inner thigh
  double outer_knee_rad = 0.0;  // outer shank - outer thigh
};

struct SelfExcitationConfig {
  double gain_nm_per_rad = 6.0;  // k
  double max_torque_nm = 20.0;   // |T2| limit (motor torque after the gear), > 0
  Theta3Source theta3_source = Theta3Source::kEstimate;
};

class SelfExcitationLaw {
 public:
  explicit SelfExcitationLaw(const SelfExcitationConfig& config = SelfExcitationConfig());

  // Empty when valid, else a message naming the bad field and its allowed range.
  static std::string validate(const SelfExcitationConfig& config);

  const SelfExcitationConfig& config() const { return config_; }
  // k = -0.0 is read as 0 (here and in the constructor): a gain has no sign of zero to show.
  void setGain(double gain_nm_per_rad) { config_.gain_nm_per_rad = unsignedZero(gain_nm_per_rad); }
  // x, with -0.0 as +0.0.
  static double unsignedZero(double x) { return x == 0.0 ? 0.0 : x; }

  // T2 = -k * theta3, saturated at +-max_torque. theta3 is the swing shank's absolute angle.
  double swingThighTorque(double theta3_rad) const;

  // Eq. (10). alpha = swing thigh - stance thigh, beta = swing knee angle.
  static double estimateTheta3(const JointAngles& joints, SwingLeg swing);

  // T2 acts on the swing thigh; the hip motor's torque acts on the inner leg (walker_sim's
  // WalkerModel::swingTorque is held to this map by static_assert, closed_loop.cpp).
  static constexpr double hipMotorTorqueFromSwingTorque(double t2_nm, SwingLeg swing) {
    return swing == SwingLeg::kInner ? t2_nm : -t2_nm;
  }
  static constexpr double swingTorqueFromHipMotorTorque(double hip_torque_nm, SwingLeg swing) {
    return swing == SwingLeg::kInner ? hip_torque_nm : -hip_torque_nm;
  }

  // The whole law: the hip motor torque (URDF `hip` sense) for the given measurements.
  // Zero while the swing knee is locked. true_theta3_rad is used only with kGroundTruth.
  double hipMotorTorque(const JointAngles& joints, SwingLeg swing, bool swing_knee_free,
                        double true_theta3_rad) const;

 private:
  SelfExcitationConfig config_;
};

// Infers the swing leg and whether its knee is free from the two knee angles alone, with
// hysteresis, as the robot must (it has no contact sensors).
//  - The swing knee is "free" once its angle exceeds the stopper by free_above_rad and "locked"
//    again once it comes back within locked_below_rad of the stopper.
//  - The swing leg changes at heel strike, which the knee angles show only indirectly: after the
//    swing knee has locked, the next knee to flex beyond free_above_rad is the new swing leg.
struct PhaseEstimatorConfig {
  double inner_stopper_rad = 0.0;  // the knee joint's lower limit (-phi_off)
  double outer_stopper_rad = 0.0;
  double free_above_rad = 0.02;
  double locked_below_rad = 0.005;
};

class GaitPhaseEstimator {
 public:
  explicit GaitPhaseEstimator(const PhaseEstimatorConfig& config = PhaseEstimatorConfig(),
                              SwingLeg initial_swing = SwingLeg::kInner);

  void reset(SwingLeg swing);
  // Feed one measurement; returns true when the swing leg or the knee state changed.
  bool update(const JointAngles& joints);

  SwingLeg swingLeg() const { return swing_; }
  bool swingKneeFree() const { return knee_free_; }

 private:
  PhaseEstimatorConfig config_;
  SwingLeg swing_;
  bool knee_free_ = false;
};

}  // namespace walker_control

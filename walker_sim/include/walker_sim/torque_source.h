// The hip torque is an input: the simulator asks a TorqueSource at every evaluation of the
// equations of motion. Torques are hip-motor torques in the URDF `hip` sense (on the inner leg).
#pragma once

#include <walker_control/self_excitation_law.h>

#include "walker_sim/hybrid_state.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
struct TorqueQuery {
  double time_s;
  Phase phase;
  Leg stance;
  const Vector3& theta_rad;
  const Vector3& omega_radps;
};

class TorqueSource {
 public:
  virtual ~TorqueSource() = default;
  virtual double hipTorqueNm(const TorqueQuery& query) = 0;
};

// A commanded torque, held until changed (the ROS node's source).
class HeldTorque : public TorqueSource {
 public:
  void set(double hip_torque_nm) { torque_nm_ = hip_torque_nm; }
  double get() const { return torque_nm_; }
  double hipTorqueNm(const TorqueQuery&) override { return torque_nm_; }

 private:
  double torque_nm_ = 0.0;
};

// The relative joint angles and rates the robot's encoders would read in this state.
walker_control::JointAngles jointAngles(const WalkerModel& model, Leg stance, const Vector3& theta);
walker_control::JointAngles jointRates(Leg stance, const Vector3& omega);

inline walker_control::SwingLeg swingLegOf(Leg stance) {
  return stance == Leg::kInner ? walker_control::SwingLeg::kOuter
                               : walker_control::SwingLeg::kInner;
}

// The paper's law on the model's true phase: T2 = -k*theta3 in phase 1, with theta3 either the
// true absolute shank angle or the eq.-(10) estimate from the joint angles.
class SelfExcitationTorque : public TorqueSource {
 public:
  SelfExcitationTorque(const WalkerModel& model, const walker_control::SelfExcitationConfig& config)
      : model_(model), law_(config) {}
  double hipTorqueNm(const TorqueQuery& query) override;
  walker_control::SelfExcitationLaw& law() { return law_; }

 private:
  const WalkerModel& model_;
  walker_control::SelfExcitationLaw law_;
};

}  // namespace walker_sim

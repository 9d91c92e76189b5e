// The closed loop: walker_sim's plant with walker_control's law. The core takes the hip torque
// as an input (torque_source.h) and knows no controller; the analysis, the simulation node and
// the emulator close the loop here (library walker_sim_closed_loop).
#pragma once

#include <walker_control/self_excitation_law.h>

#include "walker_sim/hybrid_state.h"
#include "walker_sim/torque_source.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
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

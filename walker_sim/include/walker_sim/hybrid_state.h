// The hybrid state of the walker: which phase, which leg stands, and the paper's coordinates.
#pragma once

#include <Eigen/Core>

#include "walker_sim/parameters.h"

namespace walker_sim {
enum class Phase : int {
  kKneeFree = 1,    // phase 1: swing knee free, 3 DOF, the self-excitation torque acts
  kKneeLocked = 2,  // phase 2: swing knee on its stopper, 2 DOF
};

using Vector3 = Eigen::Vector3d;

struct HybridState {
  double time_s = 0.0;
  Phase phase = Phase::kKneeFree;
  Leg stance = Leg::kInner;
  // theta1 (stance thigh + pi), theta2 (swing thigh), theta3 (swing shank); absolute, from the
  // floor's downward normal. In phase 2, theta3 = theta2 - phi_off of the swing leg.
  Vector3 theta_rad = Vector3::Zero();
  Vector3 omega_radps = Vector3::Zero();
  // Stance foot along the floor, in the walking direction (the paper's -x), from the start.
  double stance_foot_m = 0.0;
  int step_index = 0;

  Leg swing() const { return otherLeg(stance); }
};

}  // namespace walker_sim

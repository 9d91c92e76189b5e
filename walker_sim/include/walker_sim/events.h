// The walker's events, each defined once: a guard, a function of the state whose zero crossing
// in a given direction is the event; when the guard is watched; and, for the impacts, the reset
// map. The Simulator locates them on its dense output; the variational code (gait/variational.cpp)
// builds its saltation matrices from the same guards and resets.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "walker_sim/event_type.h"
#include "walker_sim/hybrid_state.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
enum class Crossing { kFalling, kRising, kEither };

inline bool crosses(double g0, double g1, Crossing direction) {
  const bool falling = g0 > 0.0 && g1 <= 0.0;
  const bool rising = g0 < 0.0 && g1 >= 0.0;
  switch (direction) {
    case Crossing::kFalling:
      return falling;
    case Crossing::kRising:
      return rising;
    case Crossing::kEither:
      return falling || rising;
  }
  return false;
}

// A guard that starts a phase at zero (the knee on its stopper, the foot on the floor) is armed
// once it has moved past this.
constexpr double kGuardArmThreshold = 1e-9;

enum EventGuard {
  kKneeGuard,        // swing knee angle past its stopper; falls to 0: knee strike
  kTipGuard,         // swing tip height; falls to 0: heel strike (phase 2) or scuff
  kTipRateGuard,     // swing tip vertical rate; rises through 0: a clearance minimum
  kFallGuard,        // hip height above the fall line; falls to 0: fall
  kTimeoutGuard,     // time in the step past the limit; rises to 0: stall
  kStanceKneeGuard,  // stance knee torque; through 0: unload (> 0) or reload
  kSwingKneeGuard,   // locked swing knee torque (phase 2); through 0: unload or reload
  kGuardCount
};
using GuardValues = Eigen::Matrix<double, kGuardCount, 1>;

// When a guard is watched in phase 1 (phase 2 has its own column).
enum class Watch { kNever, kAlways, kKneeArmed, kTipArmed, kTipArmedAndScuff };

struct GuardSpec {
  const char* name;
  Crossing direction;
  bool terminal;  // ends the continuous phase (an impact or a failure)
  Watch knee_free;
  bool knee_locked;
};

// Indexed by EventGuard.
constexpr GuardSpec kGuards[kGuardCount] = {
    {"knee", Crossing::kFalling, true, Watch::kKneeArmed, false},
    {"tip height", Crossing::kFalling, true, Watch::kTipArmedAndScuff, true},
    {"tip rate", Crossing::kRising, false, Watch::kTipArmed, true},
    {"fall", Crossing::kFalling, true, Watch::kAlways, true},
    {"timeout", Crossing::kRising, true, Watch::kAlways, true},
    {"stance knee torque", Crossing::kEither, false, Watch::kAlways, true},
    {"swing knee torque", Crossing::kEither, false, Watch::kNever, true},
};

// The guard an event type is the crossing of (kGuardCount: a foot that does not lift is checked
// once, at the start of phase 1; an integration failure is the session's check, no guard).
inline EventGuard guardOf(EventType type) {
  switch (type) {
    case EventType::kKneeStrike:
      return kKneeGuard;
    case EventType::kHeelStrike:
    case EventType::kScuff:
      return kTipGuard;
    case EventType::kFallForward:
    case EventType::kFallBackward:
      return kFallGuard;
    case EventType::kStepTimeout:
      return kTimeoutGuard;
    case EventType::kStanceKneeUnload:
    case EventType::kStanceKneeReload:
      return kStanceKneeGuard;
    case EventType::kSwingKneeUnload:
    case EventType::kSwingKneeReload:
      return kSwingKneeGuard;
    case EventType::kFootDidNotLift:
    case EventType::kIntegrationFailed:
      break;
  }
  return kGuardCount;
}

struct GuardArming {
  bool knee = false;  // the knee has flexed since the step began
  bool tip = false;   // the swing foot has lifted
  bool detect_scuff = true;
};

inline bool watched(EventGuard guard, Phase phase, const GuardArming& arming) {
  const GuardSpec& spec = kGuards[guard];
  if (phase == Phase::kKneeLocked) return spec.knee_locked;
  switch (spec.knee_free) {
    case Watch::kNever:
      return false;
    case Watch::kAlways:
      return true;
    case Watch::kKneeArmed:
      return arming.knee;
    case Watch::kTipArmed:
      return arming.tip;
    case Watch::kTipArmedAndScuff:
      return arming.tip && arming.detect_scuff;
  }
  return false;
}

// ---- the guards
inline double kneeGuard(const WalkerModel& model, Leg stance, const Vector3& theta) {
  return theta[2] - theta[1] + model.parameters().leg(otherLeg(stance)).knee_offset_rad;
}
inline double tipGuard(const WalkerModel& model, Leg stance, const Vector3& theta) {
  return model.swingTipPosition(stance, theta).y();
}

struct GuardContext {
  Leg stance = Leg::kInner;
  Phase phase = Phase::kKneeFree;
  double step_start_s = 0.0;
  double fall_hip_height_ratio = 0.7;
  double max_step_duration_s = 5.0;
};

// Every guard at one state, from the kinematics and knee torques of that state.
inline void guardValues(const WalkerModel& model, const GuardContext& c, double t,
                        const Vector3& theta, const WalkerModel::EventKinematics& k,
                        const KneeTorques& knees, GuardValues* g) {
  const bool free_knee = c.phase == Phase::kKneeFree;
  (*g)[kKneeGuard] = free_knee ? kneeGuard(model, c.stance, theta) : 1.0;
  (*g)[kTipGuard] = k.tip.y();
  (*g)[kTipRateGuard] = k.tip_velocity.y();
  (*g)[kFallGuard] =
      k.hip.y() - c.fall_hip_height_ratio * model.parameters().leg(c.stance).length_m();
  (*g)[kTimeoutGuard] = (t - c.step_start_s) - c.max_step_duration_s;
  (*g)[kStanceKneeGuard] = knees.stance_nm;
  (*g)[kSwingKneeGuard] = free_knee ? -1.0 : knees.swing_nm;
}

// ---- what a terminal crossing is
// The swing foot is ahead of the stance foot (the tip guard's zero there is a heel strike).
inline bool footAhead(const WalkerModel& model, Leg stance, const Vector3& theta) {
  return model.swingTipPosition(stance, theta).x() < 0.0;
}
inline EventType fallType(const WalkerModel& model, Leg stance, const Vector3& theta) {
  return model.hipPosition(stance, theta).x() < 0.0 ? EventType::kFallForward
                                                    : EventType::kFallBackward;
}

// ---- the reset maps
struct ResetState {
  Vector3 theta_rad, omega_radps;
};
// Knee strike: the swing knee set on its stopper, the rates from the plastic impact.
inline ResetState kneeStrikeReset(const WalkerModel& model, Leg stance, const Vector3& theta,
                                  const Vector3& omega) {
  Vector3 straight = theta;
  straight[2] = straight[1] - model.parameters().leg(otherLeg(stance)).knee_offset_rad;
  return ResetState{straight, model.kneeStrikeRates(stance, straight, omega)};
}
// Heel strike: the legs exchange roles (the model's impact map, in the new coordinates).
inline HeelStrikeResult heelStrikeReset(const WalkerModel& model, Leg stance, const Vector3& theta,
                                        const Vector3& omega) {
  return model.heelStrike(stance, theta, omega);
}

// Moves theta2 (and theta3 with it, keeping the knee) until the swing foot is on the floor: the
// tip guard's zero (Newton's method, forward differences).
inline Vector3 footOnFloor(const WalkerModel& model, Leg stance, Vector3 theta) {
  for (int i = 0; i < 50; ++i) {
    const double h = tipGuard(model, stance, theta);
    if (std::abs(h) < 1e-15) break;
    const double eps = 1e-7;
    Vector3 shifted = theta;
    shifted[1] += eps;
    shifted[2] += eps;
    const double slope = (tipGuard(model, stance, shifted) - h) / eps;
    theta[1] -= h / slope;
    theta[2] -= h / slope;
  }
  return theta;
}

}  // namespace walker_sim

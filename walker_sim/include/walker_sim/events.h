// The walker's hybrid automaton, each piece defined once: the guards (functions of the state
// whose zero crossing in a given direction is an event), and per phase (kModes) which guards are
// watched and how they are armed, what a crossing means (an impact, a stop, a monitor), the
// impacts' resets and next phases, and the checks a phase makes of the state it starts with.
// The executor's span (locateCrossings, terminalEvent, entryEvent) runs it for any state type
// and interpolant, by a locating policy: ExactLocating (root finding on the dense output) or
// PaperLocating (the paper's thresholds at the grid points). The Simulator runs it for all its
// integrator kinds; the variational equations (gait/variational.cpp) run the same graph with the
// exact policy, their saltation matrices from its resets and its guards' gradients (guardGradient).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <utility>

#include "walker_sim/integrator.h"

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

struct GuardSpec {
  const char* name;
  Crossing direction;
  bool terminal;  // ends the continuous phase (an impact or a failure) where it is watched
};

// Indexed by EventGuard.
constexpr GuardSpec kGuards[kGuardCount] = {
    {"knee", Crossing::kFalling, true},
    {"tip height", Crossing::kFalling, true},
    {"tip rate", Crossing::kRising, false},
    {"fall", Crossing::kFalling, true},
    {"timeout", Crossing::kRising, true},
    {"stance knee torque", Crossing::kEither, false},
    {"swing knee torque", Crossing::kEither, false},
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

// What a guard's crossing means in a phase (its outcome).
enum class Outcome {
  kNone,
  kKneeStrike,      // impact: kneeStrikeReset; the next phase is the knee-locked one
  kFootContact,     // foot ahead: heel strike (heelStrikeReset, the legs exchange, next phase 1);
                    // behind and at the floor: scuff (stop), unless scuffs are not detected
  kScuff,           // stop
  kFall,            // stop: forward or backward by where the hip is (fallType)
  kTimeout,         // stop
  kClearance,       // monitor: records a local minimum of the swing tip height
  kStanceKneeLoad,  // monitor: reports unload (torque > 0 after) or reload
  kSwingKneeLoad,   // monitor: reports unload or reload
};

constexpr bool isTerminal(Outcome outcome) {
  return outcome == Outcome::kKneeStrike || outcome == Outcome::kFootContact ||
         outcome == Outcome::kScuff || outcome == Outcome::kFall || outcome == Outcome::kTimeout;
}

// When a guard is watched in a phase: never, always, or once a guard (its own or another) is
// armed; the last also only when scuffs are detected (SimulatorOptions::detect_scuff).
enum class When { kNever, kAlways, kArmed, kArmedAndScuff };
// How a guard is armed in a phase: never, once its value has moved past the locating policy's
// arming threshold, or from the phase's entry on.
enum class Arm { kNever, kPastThreshold, kAtEntry };

struct GuardRole {
  When when;
  EventGuard armed_by;  // for When::kArmed*
  Arm arm;              // how this guard is armed in the phase
  Outcome outcome;
};

// What a phase checks of the state it starts with (after a reset or an impact).
enum class EntryCheck {
  kNone,
  kFootLifts,          // a swing foot on the floor must move up: else kFootDidNotLift (stop)
  kKneeOpens,          // a knee on its stopper that closes at once stays locked: a knee strike
  kStraightLegClears,  // the straight swing leg must clear the floor: else it lands (foot ahead:
                       // heel strike) or scuffs (stop)
};

// One phase of the hybrid automaton: its guards' roles (indexed by EventGuard) and its entry
// checks. The impacts' next phases are in kImpacts.
struct ModeSpec {
  Phase phase;
  const char* name;
  GuardRole roles[kGuardCount];
  EntryCheck entry[2];
};

constexpr ModeSpec kModes[2] = {
    {Phase::kKneeFree,
     "phase 1: swing knee free",
     {
         {When::kArmed, kKneeGuard, Arm::kPastThreshold, Outcome::kKneeStrike},
         {When::kArmedAndScuff, kTipGuard, Arm::kPastThreshold, Outcome::kScuff},
         {When::kArmed, kTipGuard, Arm::kNever, Outcome::kClearance},
         {When::kAlways, kFallGuard, Arm::kNever, Outcome::kFall},
         {When::kAlways, kTimeoutGuard, Arm::kNever, Outcome::kTimeout},
         {When::kAlways, kStanceKneeGuard, Arm::kNever, Outcome::kStanceKneeLoad},
         {When::kNever, kSwingKneeGuard, Arm::kNever, Outcome::kNone},
     },
     {EntryCheck::kFootLifts, EntryCheck::kKneeOpens}},
    {Phase::kKneeLocked,
     "phase 2: swing knee locked",
     {
         {When::kNever, kKneeGuard, Arm::kNever, Outcome::kNone},
         {When::kAlways, kTipGuard, Arm::kAtEntry, Outcome::kFootContact},
         {When::kArmed, kTipGuard, Arm::kNever, Outcome::kClearance},
         {When::kAlways, kFallGuard, Arm::kNever, Outcome::kFall},
         {When::kAlways, kTimeoutGuard, Arm::kNever, Outcome::kTimeout},
         {When::kAlways, kStanceKneeGuard, Arm::kNever, Outcome::kStanceKneeLoad},
         {When::kAlways, kSwingKneeGuard, Arm::kNever, Outcome::kSwingKneeLoad},
     },
     {EntryCheck::kStraightLegClears, EntryCheck::kNone}},
};

// The table agrees with itself: a guard ends a phase where its outcome is an impact or a stop.
constexpr bool rolesMatchGuards() {
  for (const ModeSpec& mode : kModes)
    for (int g = 0; g < kGuardCount; ++g)
      if (mode.roles[g].outcome != Outcome::kNone &&
          isTerminal(mode.roles[g].outcome) != kGuards[g].terminal)
        return false;
  return true;
}
static_assert(rolesMatchGuards(), "events.h: a guard's outcome disagrees with kGuards[].terminal");

inline const ModeSpec& modeOf(Phase phase) { return kModes[phase == Phase::kKneeFree ? 0 : 1]; }

// The impacts: the event, the phase after it, and whether the legs exchange roles.
struct ImpactSpec {
  EventType event;
  Phase next;
  bool legs_exchange;
};
constexpr ImpactSpec kKneeStrikeImpact{EventType::kKneeStrike, Phase::kKneeLocked, false};
constexpr ImpactSpec kHeelStrikeImpact{EventType::kHeelStrike, Phase::kKneeFree, true};

// Guards that cross at the same instant are taken in this order: the monitors that report
// before anything ends the phase, the stops, the impacts, and the clearance (kept only by a
// phase that goes on).
constexpr EventGuard kSimultaneousOrder[kGuardCount] = {
    kStanceKneeGuard, kSwingKneeGuard, kFallGuard,   kTimeoutGuard,
    kTipGuard,        kKneeGuard,      kTipRateGuard};

// Which guards are armed (indexed by EventGuard).
struct GuardArming {
  bool armed[kGuardCount] = {};
};

// The arming a phase starts with after an impact: its Arm::kAtEntry guards.
inline GuardArming armingAfterImpact(const ModeSpec& mode) {
  GuardArming a;
  for (int g = 0; g < kGuardCount; ++g) a.armed[g] = mode.roles[g].arm == Arm::kAtEntry;
  return a;
}
// Moves the arming on with the guards' values at an accepted state.
inline void updateArming(const ModeSpec& mode, const GuardValues& g, double knee_threshold,
                         double tip_threshold, GuardArming* a) {
  for (int i = 0; i < kGuardCount; ++i) {
    if (mode.roles[i].arm != Arm::kPastThreshold) continue;
    const double threshold = i == kKneeGuard ? knee_threshold : tip_threshold;
    a->armed[i] = a->armed[i] || g[i] > threshold;
  }
}
// The arming at a reset (a state from outside, not an impact): the phase's entry arming, and
// the guards already past the threshold.
inline GuardArming armingAtReset(const ModeSpec& mode, const GuardValues& g) {
  GuardArming a = armingAfterImpact(mode);
  updateArming(mode, g, kGuardArmThreshold, kGuardArmThreshold, &a);
  return a;
}

inline bool watched(const ModeSpec& mode, EventGuard guard, const GuardArming& arming,
                    bool detect_scuff) {
  const GuardRole& role = mode.roles[guard];
  switch (role.when) {
    case When::kNever:
      return false;
    case When::kAlways:
      return true;
    case When::kArmed:
      return arming.armed[role.armed_by];
    case When::kArmedAndScuff:
      return arming.armed[role.armed_by] && detect_scuff;
  }
  return false;
}

// ---- the phase-2 constraint
// The locked swing knee: theta3 = theta2 - phi_off of the swing leg, theta3' = theta2'.
inline double lockedSwingShank(const WalkerModel& model, Leg stance, const Vector3& theta) {
  return theta[1] - model.parameters().leg(otherLeg(stance)).knee_offset_rad;
}
inline void lockSwingKnee(const WalkerModel& model, Leg stance, Vector3* theta, Vector3* omega) {
  (*theta)[2] = lockedSwingShank(model, stance, *theta);
  (*omega)[2] = (*omega)[1];
}

// ---- the guards
inline double kneeGuard(const WalkerModel& model, Leg stance, const Vector3& theta) {
  return theta[2] - theta[1] + model.parameters().leg(otherLeg(stance)).knee_offset_rad;
}
inline double tipGuard(const WalkerModel& model, Leg stance, const Vector3& theta) {
  return model.swingTipPosition(stance, theta).y();
}

// The rate along the flow of a guard of the angles alone (the knee's, the tip height's): its
// gradient in the angles dotted with the rates. At omega = e_j it is the gradient's entry j.
inline double guardRate(const WalkerModel& model, Leg stance, EventGuard guard,
                        const Vector3& theta, const Vector3& omega) {
  if (guard == kKneeGuard) return omega[2] - omega[1];
  return model.swingTipVelocity(stance, theta, omega).y();  // kTipGuard
}
// The gradient of the knee or tip guard in the state (angles, rates), from its rate.
inline Eigen::Matrix<double, 6, 1> guardGradient(const WalkerModel& model, Leg stance,
                                                 EventGuard guard, const Vector3& theta) {
  Eigen::Matrix<double, 6, 1> grad = Eigen::Matrix<double, 6, 1>::Zero();
  for (int j = 0; j < 3; ++j) grad[j] = guardRate(model, stance, guard, theta, Vector3::Unit(j));
  return grad;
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
  straight[2] = lockedSwingShank(model, stance, straight);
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

// ---- the entry checks
// The event a phase's entry checks call for at the state it starts with (none: the phase goes
// on from it).
struct EntryVerdict {
  bool any = false;
  EventType type = EventType::kHeelStrike;
};
inline EntryVerdict entryEvent(const WalkerModel& model, const ModeSpec& mode, Leg stance,
                               const Vector3& theta, const Vector3& omega, bool detect_scuff) {
  for (EntryCheck check : mode.entry) {
    switch (check) {
      case EntryCheck::kNone:
        break;
      case EntryCheck::kFootLifts:
        if (tipGuard(model, stance, theta) <= kGuardArmThreshold &&
            !(guardRate(model, stance, kTipGuard, theta, omega) > 0.0))
          return {true, EventType::kFootDidNotLift};
        break;
      case EntryCheck::kKneeOpens:
        if (kneeGuard(model, stance, theta) <= kGuardArmThreshold &&
            guardRate(model, stance, kKneeGuard, theta, omega) < 0.0)
          return {true, EventType::kKneeStrike};
        break;
      case EntryCheck::kStraightLegClears:
        if (tipGuard(model, stance, theta) <= 0.0) {
          if (footAhead(model, stance, theta)) return {true, EventType::kHeelStrike};
          if (detect_scuff) return {true, EventType::kScuff};
          return {};
        }
        break;
    }
  }
  return {};
}

// ---- the executor's span: locating the crossings and what the first terminal one means
struct LocatedCrossing {
  double time_s;
  int slot;  // EventGuard
};

// The exact policy: a watched guard's sign change in its direction, located by root finding
// on the span's interpolant (the adaptive integrator's dense output, RK4 partial steps).
struct ExactLocating {
  static constexpr bool kAtGridPoint = false;
  static constexpr bool kArmsBeforeLocating = false;  // the arming moves on after a span
  double knee_arm_threshold = kGuardArmThreshold;
  double tip_arm_threshold = kGuardArmThreshold;
  static constexpr double kTimeTolerance_s = 1e-13;
  static constexpr int kIterations = 100;

  template <typename GuardAt>
  bool locate(const GuardRole&, int slot, double t0, double g0, double t1, double g1,
              GuardAt guard_at, double* t) const {
    if (!crosses(g0, g1, kGuards[slot].direction)) return false;
    *t = findCrossing(guard_at, t0, g0, t1, g1, kTimeTolerance_s, kIterations);
    return true;
  }
};

// The paper's scheme (Section 4): the events decided at the grid points, an impact when the
// guard is within a threshold of its zero (the heel below paper_heel_height_m, the knee angle
// below paper_knee_angle_rad); the same thresholds arm the guards.
struct PaperLocating {
  static constexpr bool kAtGridPoint = true;
  static constexpr bool kArmsBeforeLocating = true;  // the grid point's values arm first
  double knee_arm_threshold;                         // = the knee's threshold
  double tip_arm_threshold;                          // = the heel's threshold

  template <typename GuardAt>
  bool locate(const GuardRole& role, int slot, double t0, double g0, double t1, double g1, GuardAt,
              double* t) const {
    *t = t1;
    switch (role.outcome) {
      case Outcome::kKneeStrike:
        return g1 < knee_arm_threshold;
      case Outcome::kFootContact:
        return g1 < tip_arm_threshold;
      case Outcome::kScuff:
        return g1 < 0.0;
      case Outcome::kFall:
        return g1 <= 0.0;
      case Outcome::kTimeout:
        return g1 >= 0.0;
      case Outcome::kStanceKneeLoad:
      case Outcome::kSwingKneeLoad:
        return g1 * g0 < 0.0;
      case Outcome::kClearance:
        return crosses(g0, g1, kGuards[slot].direction);
      case Outcome::kNone:
        break;
    }
    (void)t0;
    return false;
  }
};

// The watched guards' crossings in [t0, t1], in time order (at one instant, in
// kSimultaneousOrder); returns their count. guard_at(slot, t): the guard's value at t.
template <typename Locating, typename GuardAt>
int locateCrossings(const ModeSpec& mode, const GuardArming& arming, bool detect_scuff,
                    const Locating& locating, double t0, const GuardValues& g0, double t1,
                    const GuardValues& g1, GuardAt guard_at, LocatedCrossing* found) {
  int count = 0;
#pragma GCC unroll 8  // the table's entries become constants: this runs every step
  for (int i = 0; i < kGuardCount; ++i) {
    const int slot = kSimultaneousOrder[i];
    const double a = g0[slot], b = g1[slot];
    // No sign change is the usual case; the paper's thresholds look at every grid point.
    if (!Locating::kAtGridPoint && !((a > 0.0 && b <= 0.0) || (a < 0.0 && b >= 0.0))) continue;
    if (!watched(mode, static_cast<EventGuard>(slot), arming, detect_scuff)) continue;
    double t;
    if (!locating.locate(
            mode.roles[slot], slot, t0, a, t1, b, [&](double s) { return guard_at(slot, s); }, &t))
      continue;
    found[count++] = LocatedCrossing{t, slot};
  }
  for (int i = 1; i < count; ++i)  // in time order (at most kGuardCount entries)
    for (int j = i; j > 0 && found[j].time_s < found[j - 1].time_s; --j)
      std::swap(found[j], found[j - 1]);
  return count;
}

// What a located crossing means at the state where it was located: an event that ends the
// phase, or none (a monitor, or a swing foot passing behind the stance foot when scuffs are not
// detected). below_floor: the tip is at or below the floor there (at an exact crossing, it is).
struct TerminalVerdict {
  bool terminal = false;
  EventType type = EventType::kHeelStrike;
};
inline TerminalVerdict terminalEvent(const WalkerModel& model, const ModeSpec& mode, Leg stance,
                                     int slot, const Vector3& theta, bool below_floor,
                                     bool detect_scuff) {
  switch (mode.roles[slot].outcome) {
    case Outcome::kKneeStrike:
      return {true, EventType::kKneeStrike};
    case Outcome::kFootContact:
      if (footAhead(model, stance, theta)) return {true, EventType::kHeelStrike};
      if (below_floor && detect_scuff) return {true, EventType::kScuff};
      return {};
    case Outcome::kScuff:
      return {true, EventType::kScuff};
    case Outcome::kFall:
      return {true, fallType(model, stance, theta)};
    case Outcome::kTimeout:
      return {true, EventType::kStepTimeout};
    default:
      return {};
  }
}

}  // namespace walker_sim

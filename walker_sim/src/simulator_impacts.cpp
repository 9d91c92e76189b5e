// The Simulator's discrete side: resets, the impacts and failures, the step records, and the
// paper's initial state. The continuous phases and the event location are in simulator.cpp.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "walker_sim/constants.h"
#include "walker_sim/simulator.h"

namespace walker_sim {
namespace {
GaitEventRecord impactRecord(EventType type, double t, Leg stance, int step_index,
                             const Vector3& theta, const Vector3& before, const Vector3& after,
                             double lost) {
  GaitEventRecord e;
  e.type = type;
  e.time_s = t;
  e.stance = stance;
  e.step_index = step_index;
  e.theta_rad = theta;
  e.omega_before_radps = before;
  e.omega_after_radps = after;
  e.energy_lost_j = lost;
  return e;
}
}  // namespace

const char* eventName(EventType type) {
  switch (type) {
    case EventType::kKneeStrike:
      return "knee strike";
    case EventType::kHeelStrike:
      return "heel strike";
    case EventType::kScuff:
      return "scuff";
    case EventType::kFallForward:
      return "fall forward";
    case EventType::kFallBackward:
      return "fall backward";
    case EventType::kStanceKneeUnload:
      return "stance knee unload";
    case EventType::kStanceKneeReload:
      return "stance knee reload";
    case EventType::kSwingKneeUnload:
      return "swing knee unload";
    case EventType::kFootDidNotLift:
      return "foot did not lift";
    case EventType::kStepTimeout:
      return "step timeout";
    case EventType::kSwingKneeReload:
      return "swing knee reload";
    case EventType::kIntegrationFailed:
      return "integration failed";
  }
  return "unknown";
}

void Simulator::reset(const HybridState& state) {
  if (!state.theta_rad.allFinite() || !state.omega_radps.allFinite() ||
      !std::isfinite(state.time_s))
    throw std::invalid_argument("reset: state has non-finite entries");
  state_ = state;
  trig_cache_.clear();
  input_energy_paper_j_ = 0.0;
  work_mechanical_j_ = 0.0;
  stopped_ = false;
  stop_reason_ = EventType::kHeelStrike;
  integration_failure_.clear();
  dopri_.restartStepSize();
  heel_strikes_ = 0;
  have_derivative_ = false;
  have_events_ = false;
  sample_origin_s_ = next_sample_s_ = state_.time_s;
  samples_emitted_ = 0;
  grid_origin_s_ = state_.time_s;
  beginStep();
  const ModeSpec& mode = modeOf(state_.phase);
  if (state_.phase == Phase::kKneeLocked) {
    lockSwingKnee(model_, state_.stance, &state_.theta_rad, &state_.omega_radps);
    arming_ = armingAfterImpact(mode);
  } else {
    GuardValues g = GuardValues::Zero();
    g[kKneeGuard] = kneeGuard(model_, state_.stance, state_.theta_rad);
    g[kTipGuard] = tipGuard(model_, state_.stance, state_.theta_rad);
    if (options_.events && g[kKneeGuard] < -1e-9)
      throw std::invalid_argument("reset: the swing knee is bent past its stopper");
    arming_ = armingAtReset(mode, g);
    if (options_.events) enterPhase();
  }
}

void Simulator::beginStep() {
  step_ = StepRecord();
  step_.step_index = state_.step_index;
  step_.stance = state_.stance;
  step_.start_time_s = state_.time_s;
  step_.start_state = state_;
  step_energy_paper_start_j_ = input_energy_paper_j_;
  step_work_start_j_ = work_mechanical_j_;
}

void Simulator::enterPhase() {
  // Called with the swing knee on its stopper and (after heel strike) the swing foot on the floor.
  const EntryVerdict entry =
      entryEvent(model_, modeOf(state_.phase), state_.stance, state_.theta_rad, state_.omega_radps,
                 options_.detect_scuff);
  if (!entry.any) return;
  const Vector8 y = packState();
  switch (entry.type) {
    case EventType::kKneeStrike:  // the knee closes against its stopper at once: it stays locked
      kneeStrike(state_.time_s, y);
      break;
    case EventType::kHeelStrike:  // the straight swing leg lands in front
      heelStrike(state_.time_s, y);
      break;
    default:
      fail(entry.type, state_.time_s, y);
      break;
  }
}

void Simulator::emit(EventType type, double t, const Vector8& y) {
  if (!on_event_) return;
  const Vector3 omega = y.segment<3>(3);
  on_event_(
      impactRecord(type, t, state_.stance, state_.step_index, y.head<3>(), omega, omega, 0.0));
}

void Simulator::fail(EventType type, double t, const Vector8& y) {
  unpackState(t, y);
  stopped_ = true;
  stop_reason_ = type;
  have_derivative_ = false;
  have_events_ = false;
  emit(type, t, y);
}

bool Simulator::failIfNotIntegrable() {
  if (!options_.check_integrable || integrability_.integrable(state_)) return false;
  std::string why = whyNotIntegrable(model_, state_, options_.state_limits);
  if (why.empty()) return false;
  integration_failure_ = std::move(why);
  fail(EventType::kIntegrationFailed, state_.time_s, packState());
  return true;
}

void Simulator::kneeStrike(double t, const Vector8& y) {
  unpackState(t, y);
  const Leg stance = state_.stance;
  const Vector3 theta_at_event = state_.theta_rad;
  const Vector3 before = state_.omega_radps;
  const ResetState reset = kneeStrikeReset(model_, stance, theta_at_event, before);
  const Vector3& theta = reset.theta_rad;
  const Vector3& after = reset.omega_radps;
  const double lost =
      model_.kineticEnergy(stance, theta, before) - model_.kineticEnergy(stance, theta, after);
  state_.theta_rad = theta;
  state_.omega_radps = after;
  state_.phase = kKneeStrikeImpact.next;
  step_.knee_strike_time_s = t - step_.start_time_s;
  step_.knee_strike_omega_before_radps = before;
  step_.knee_strike_omega_after_radps = after;
  step_.knee_strike_energy_lost_j = lost;
  have_derivative_ = false;
  have_events_ = false;
  arming_ = armingAfterImpact(modeOf(state_.phase));
  if (on_event_)
    on_event_(impactRecord(EventType::kKneeStrike, t, stance, state_.step_index, theta_at_event,
                           before, after, lost));
  enterPhase();
}

void Simulator::heelStrike(double t, const Vector8& y) {
  unpackState(t, y);
  const Leg stance = state_.stance;
  const Vector3 theta = state_.theta_rad;
  const Vector3 before = state_.omega_radps;
  const HeelStrikeResult r = heelStrikeReset(model_, stance, theta, before);
  const Leg new_stance = kHeelStrikeImpact.legs_exchange ? otherLeg(stance) : stance;
  const double lost = model_.kineticEnergy(stance, theta, before) -
                      model_.kineticEnergy(new_stance, r.theta_rad, r.omega_radps);
  const double length = -r.step_vector_x_m;

  step_.duration_s = t - step_.start_time_s;
  step_.length_m = length;
  step_.mean_velocity_mps = step_.duration_s > 0.0 ? length / step_.duration_s : 0.0;
  step_.input_energy_paper_j = input_energy_paper_j_ - step_energy_paper_start_j_;
  step_.work_mechanical_j = work_mechanical_j_ - step_work_start_j_;
  step_.heel_strike_energy_lost_j = lost;
  step_.heel_strike_omega_before_radps = before;

  state_.stance = new_stance;
  state_.phase = kHeelStrikeImpact.next;
  state_.theta_rad = r.theta_rad;
  state_.omega_radps = r.omega_radps;
  state_.stance_foot_m += length;
  state_.step_index += 1;
  step_.end_state = state_;
  ++heel_strikes_;
  have_derivative_ = false;
  have_events_ = false;

  if (on_event_) {
    GaitEventRecord e = impactRecord(EventType::kHeelStrike, t, stance, step_.step_index, theta,
                                     before, r.omega_radps, lost);
    e.step_length_m = length;
    e.step_duration_s = step_.duration_s;
    on_event_(e);
  }
  if (on_step_) on_step_(step_);
  beginStep();
  arming_ = armingAfterImpact(modeOf(state_.phase));
  enterPhase();
}

void Simulator::accumulateMonitors(const EventValues& g) {
  step_.stance_knee_torque_min_nm = std::min(step_.stance_knee_torque_min_nm, g[kStanceKneeGuard]);
  step_.stance_knee_torque_max_nm = std::max(step_.stance_knee_torque_max_nm, g[kStanceKneeGuard]);
  if (state_.phase == Phase::kKneeLocked)
    step_.swing_knee_torque_max_nm = std::max(step_.swing_knee_torque_max_nm, g[kSwingKneeGuard]);
}

HybridState paperInitialState(const WalkerModel& model, double step_length_m, Leg stance,
                              double omega_ratio) {
  const WalkerParameters& p = model.parameters();
  // Each locked leg's chord (hip to foot) and its angle to the thigh.
  auto chord = [](const LegParameters& leg, double* thigh_to_chord_rad) {
    const double lt = leg.thigh.length_m, ls = leg.shank.length_m, off = leg.knee_offset_rad;
    *thigh_to_chord_rad = std::atan2(ls * std::sin(off), lt + ls * std::cos(off));
    return std::sqrt(lt * lt + ls * ls + 2.0 * lt * ls * std::cos(off));
  };
  double stance_delta = 0.0, swing_delta = 0.0;
  const double stance_chord = chord(p.leg(stance), &stance_delta);
  chord(p.leg(otherLeg(stance)), &swing_delta);
  if (!(step_length_m > 0.0 && step_length_m < 1.5 * stance_chord))
    throw std::invalid_argument("step_length_m must be in (0, 1.5 * leg length)");
  // Symmetric chords at +-theta0 about the vertical: the stance foot ahead, the swing foot behind.
  const double theta0 = std::asin(0.5 * step_length_m / stance_chord);
  const double swing_offset = p.leg(otherLeg(stance)).knee_offset_rad;
  HybridState s;
  s.stance = stance;
  s.phase = Phase::kKneeFree;
  const double swing_thigh = theta0 + swing_delta;
  s.theta_rad = Vector3(kPi - theta0 + stance_delta, swing_thigh, swing_thigh - swing_offset);
  // Legs of unequal shape: put the swing foot on the floor.
  s.theta_rad = footOnFloor(model, stance, s.theta_rad);
  s.omega_radps = Vector3(omega_ratio * theta0, 0.0, 0.0);
  return s;
}

}  // namespace walker_sim

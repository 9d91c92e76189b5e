// The Simulator's continuous side: the integrators, the guards on their dense output, and the
// event location (the impacts and resets are in simulator_impacts.cpp).
#include "walker_sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walker_sim {
Simulator::Simulator(const WalkerModel& model, const SimulatorOptions& options)
    : model_(model), options_(options), integrability_(model, options.state_limits) {
  const IntegratorOptions& i = options_.integrator;
  if (!(i.tolerance > 0.0 && i.tolerance < 1e-2))
    throw std::invalid_argument("integrator.tolerance must be in (0, 0.01)");
  if (!(i.fixed_step_s > 0.0 && i.fixed_step_s <= 0.05))
    throw std::invalid_argument("integrator.fixed_step_s must be in (0, 0.05] s");
  if (!(i.max_step_s > 0.0)) throw std::invalid_argument("integrator.max_step_s must be > 0");
  if (!(options_.fall_hip_height_ratio > 0.0 && options_.fall_hip_height_ratio < 1.0))
    throw std::invalid_argument("fall_hip_height_ratio must be in (0, 1)");
  if (!(options_.max_step_duration_s > 0.0))
    throw std::invalid_argument("max_step_duration_s must be > 0");
  Dopri5Options dopri;
  dopri.tolerance = i.tolerance;
  dopri.max_step_s = i.max_step_s;
  dopri.error_components = 6;  // the angles and rates, not the energy integrals
  dopri_ = Dopri5<8>(dopri);
  reset(paperInitialState(model_, 0.18));
}

void Simulator::onSample(double sample_period_s, SampleCallback callback) {
  sample_period_s_ = sample_period_s;
  on_sample_ = std::move(callback);
  sample_origin_s_ = next_sample_s_ = state_.time_s;
  samples_emitted_ = 0;
}

Simulator::Vector8 Simulator::packState() const {
  Vector8 y;
  y << state_.theta_rad, state_.omega_radps, input_energy_paper_j_, work_mechanical_j_;
  return y;
}

void Simulator::unpackState(double t, const Vector8& y) {
  state_.time_s = t;
  state_.theta_rad = y.head<3>();
  state_.omega_radps = y.segment<3>(3);
  // Exact by construction; reasserted against rounding in interpolation.
  if (state_.phase == Phase::kKneeLocked)
    lockSwingKnee(model_, state_.stance, &state_.theta_rad, &state_.omega_radps);
  input_energy_paper_j_ = y[6];
  work_mechanical_j_ = y[7];
}

double Simulator::torqueAt(double t, const Vector3& theta, const Vector3& omega) {
  if (!source_) return 0.0;
  const TorqueQuery query{t, state_.phase, state_.stance, theta, omega};
  return source_->hipTorqueNm(query);
}

void Simulator::rhs(double t, const Vector8& y, Vector8* dy, KneeTorques* knees,
                    WalkerModel::EventKinematics* kinematics) {
  ++rhs_evaluations_;
  const Vector3 theta = y.head<3>();
  const Vector3 omega = y.segment<3>(3);
  const double tau = torqueAt(t, theta, omega);
  const Vector3 accel = model_.accelerations(state_.stance, state_.phase, theta, omega, tau, knees,
                                             kinematics, &trig_cache_);
  const double t2 = WalkerModel::swingTorque(state_.stance, tau);
  dy->head<3>() = omega;
  dy->segment<3>(3) = accel;
  (*dy)[6] = std::abs(omega[1] * t2);
  (*dy)[7] = t2 * (omega[1] - omega[0]);
}

void Simulator::eventValues(double t, const Vector8& y, EventValues* g, const KneeTorques* known,
                            const WalkerModel::EventKinematics* known_kinematics) {
  const Vector3 theta = y.head<3>();
  const Vector3 omega = y.segment<3>(3);
  const Leg stance = state_.stance;
  const WalkerModel::EventKinematics k =
      known_kinematics ? *known_kinematics : model_.eventKinematics(stance, theta, omega);
  const KneeTorques knees =
      known ? *known
            : model_.kneeTorques(stance, state_.phase, theta, omega, torqueAt(t, theta, omega));
  const GuardContext context{stance, state_.phase, step_.start_time_s,
                             options_.fall_hip_height_ratio, options_.max_step_duration_s};
  guardValues(model_, context, t, theta, k, knees, g);
}

SampleExtras Simulator::extras() {
  SampleExtras x;
  const Vector3& theta = state_.theta_rad;
  const Vector3& omega = state_.omega_radps;
  x.hip_torque_nm = torqueAt(state_.time_s, theta, omega);
  const double t2 = WalkerModel::swingTorque(state_.stance, x.hip_torque_nm);
  x.input_power_paper_w = std::abs(omega[1] * t2);
  x.input_power_mechanical_w = t2 * (omega[1] - omega[0]);
  x.knee_torques = model_.kneeTorques(state_.stance, state_.phase, theta, omega, x.hip_torque_nm);
  return x;
}

double Simulator::hipTorqueNm() {
  return torqueAt(state_.time_s, state_.theta_rad, state_.omega_radps);
}

template <typename Interpolate>
void Simulator::emitSamples(double t0, double t1, Interpolate interpolate) {
  if (!on_sample_ || !(sample_period_s_ > 0.0)) return;
  while (next_sample_s_ <= t1 + 1e-12) {
    if (next_sample_s_ >= t0) {
      const HybridState saved = state_;
      const double saved_e = input_energy_paper_j_, saved_w = work_mechanical_j_;
      unpackState(next_sample_s_, interpolate(next_sample_s_));
      on_sample_(state_, extras());
      state_ = saved;
      input_energy_paper_j_ = saved_e;
      work_mechanical_j_ = saved_w;
    }
    ++samples_emitted_;
    next_sample_s_ = sample_origin_s_ + static_cast<double>(samples_emitted_) * sample_period_s_;
  }
}

template <typename Locating, typename Interpolate>
void Simulator::reportMonitors(const LocatedCrossing* found, int n, const EventValues& g1,
                               Interpolate interpolate) {
  const ModeSpec& mode = modeOf(state_.phase);
  for (int i = 0; i < n; ++i) {
    const double t = found[i].time_s;
    const int slot = found[i].slot;
    const Vector8 y = interpolate(t);
    switch (mode.roles[slot].outcome) {
      case Outcome::kClearance: {
        const double height = Locating::kAtGridPoint
                                  ? g1[kTipGuard]
                                  : model_.swingTipPosition(state_.stance, y.head<3>()).y();
        if (height > 0.0 && !(height >= step_.min_clearance_m)) step_.min_clearance_m = height;
        break;
      }
      case Outcome::kStanceKneeLoad:
        emit(g1[slot] > 0.0 ? EventType::kStanceKneeUnload : EventType::kStanceKneeReload, t, y);
        break;
      case Outcome::kSwingKneeLoad:
        emit(g1[slot] > 0.0 ? EventType::kSwingKneeUnload : EventType::kSwingKneeReload, t, y);
        break;
      default:
        break;
    }
  }
}

void Simulator::applyTerminal(EventType type, double t, const Vector8& y) {
  switch (type) {
    case EventType::kKneeStrike:
      kneeStrike(t, y);
      break;
    case EventType::kHeelStrike:
      heelStrike(t, y);
      break;
    default:
      fail(type, t, y);
      break;
  }
}

template <typename Locating, typename Interpolate>
bool Simulator::processSpan(const Locating& locating, double t0, const EventValues& g0, double t1,
                            const EventValues& g1, Interpolate interpolate) {
  if (!options_.events) {
    emitSamples(t0, t1, interpolate);
    return false;
  }
  const ModeSpec& mode = modeOf(state_.phase);
  LocatedCrossing found[kGuardCount];
  auto guard_at = [&](int slot, double t) {
    EventValues v;
    eventValues(t, interpolate(t), &v);
    return v[slot];
  };
  const int count = locateCrossings(mode, arming_, options_.detect_scuff, locating, t0, g0, t1, g1,
                                    guard_at, found);
  // At an exact crossing the tip is at the floor; at a grid point, where it is.
  const bool below_floor = !Locating::kAtGridPoint || g1[kTipGuard] < 0.0;
  int cut = -1;
  TerminalVerdict verdict;
  Vector8 y_event;
  for (int i = 0; i < count && cut < 0; ++i) {
    if (!isTerminal(mode.roles[found[i].slot].outcome)) continue;
    y_event = interpolate(found[i].time_s);
    verdict = terminalEvent(model_, mode, state_.stance, found[i].slot, y_event.head<3>(),
                            below_floor, options_.detect_scuff);
    if (verdict.terminal) cut = i;
  }
  const double t_end = cut >= 0 ? found[cut].time_s : t1;
  emitSamples(t0, t_end, interpolate);

  reportMonitors<Locating>(found, cut >= 0 ? cut : count, g1, interpolate);
  if (cut < 0) return false;
  applyTerminal(verdict.type, found[cut].time_s, y_event);
  if (!stopped_) failIfNotIntegrable();
  return true;
}

void Simulator::acceptSpan(double t1, const Vector8& y1, const Vector8& f1, const EventValues& g1,
                           bool move_arming) {
  unpackState(t1, y1);
  derivative_ = f1;
  have_derivative_ = true;
  events_now_ = g1;
  have_events_ = true;
  if (options_.check_integrable && !integrability_.integrable(state_) && failIfNotIntegrable())
    return;
  if (move_arming)
    updateArming(modeOf(state_.phase), g1, kGuardArmThreshold, kGuardArmThreshold, &arming_);
  accumulateMonitors(g1);
}

void Simulator::prepare() {
  const Vector8 y = packState();
  if (!have_derivative_) {
    rhs(state_.time_s, y, &derivative_);
    have_derivative_ = true;
  }
  if (!have_events_) {
    eventValues(state_.time_s, y, &events_now_);
    have_events_ = true;
    accumulateMonitors(events_now_);
    // A knee that starts a phase unloaded is reported at once (sign changes report the rest).
    const ModeSpec& mode = modeOf(state_.phase);
    if (options_.events && events_now_[kStanceKneeGuard] > 0.0)
      emit(EventType::kStanceKneeUnload, state_.time_s, y);
    if (options_.events && watched(mode, kSwingKneeGuard, arming_, options_.detect_scuff) &&
        events_now_[kSwingKneeGuard] > 0.0)
      emit(EventType::kSwingKneeUnload, state_.time_s, y);
  }
}

void Simulator::stepAdaptive(double t_limit) {
  prepare();
  const double t0 = state_.time_s;
  const Vector8 y0 = packState();
  KneeTorques knees1;
  WalkerModel::EventKinematics kinematics1;
  auto f = [this](double t, const Vector8& y, Vector8* dy) { rhs(t, y, dy); };
  auto f_last = [&](double t, const Vector8& y, Vector8* dy) {
    rhs(t, y, dy, &knees1, &kinematics1);
  };
  Vector8 y1, k7;
  const double t1 = dopri_.advance(f, f_last, t0, y0, derivative_, t_limit, &y1, &k7);
  EventValues g1;
  eventValues(t1, y1, &g1, &knees1, &kinematics1);
  const EventValues g0 = events_now_;
  const Dopri5<8>::Dense& dense = dopri_.dense();
  auto interpolate = [&dense, t1, &y1](double t) { return t >= t1 ? y1 : dense(t); };
  if (!processSpan(ExactLocating(), t0, g0, t1, g1, interpolate)) acceptSpan(t1, y1, k7, g1, true);
}

Simulator::Vector8 Simulator::rk4(double t0, const Vector8& y0, const Vector8& k1, double h) {
  auto f = [this](double t, const Vector8& y, Vector8* dy) { rhs(t, y, dy); };
  return rk4Step(f, t0, y0, k1, h);
}

void Simulator::stepFixed(double t_limit, bool paper_events) {
  prepare();
  const double dt = options_.integrator.fixed_step_s;
  const double t0 = state_.time_s;
  // Keep the grid aligned with the reset time, across events inside a step.
  const double n = std::floor((t0 - grid_origin_s_) / dt + 1e-9);
  double t1 = grid_origin_s_ + (n + 1.0) * dt;
  if (t1 - t0 < 1e-12) t1 += dt;
  t1 = std::min(t1, t_limit);
  const double h = t1 - t0;
  const Vector8 y0 = packState();
  const Vector8 k1 = derivative_;
  const Vector8 y1 = rk4(t0, y0, k1, h);
  ++accepted_steps_;
  Vector8 f1;
  KneeTorques knees1;
  WalkerModel::EventKinematics kinematics1;
  rhs(t1, y1, &f1, &knees1, &kinematics1);
  EventValues g1;
  eventValues(t1, y1, &g1, &knees1, &kinematics1);
  const EventValues g0 = events_now_;
  auto interpolate = [&](double t) {
    if (t <= t0) return y0;
    if (t >= t1) return y1;
    return rk4(t0, y0, k1, t - t0);
  };
  if (!paper_events) {
    if (processSpan(ExactLocating(), t0, g0, t1, g1, interpolate)) return;
    acceptSpan(t1, y1, f1, g1, true);
    return;
  }
  // The paper's scheme: the grid point's values arm the guards and decide the events.
  const IntegratorOptions& o = options_.integrator;
  const PaperLocating paper{o.paper_knee_angle_rad, o.paper_heel_height_m};
  if (options_.events)
    updateArming(modeOf(state_.phase), g1, paper.knee_arm_threshold, paper.tip_arm_threshold,
                 &arming_);
  if (processSpan(paper, t0, g0, t1, g1, interpolate)) return;
  acceptSpan(t1, y1, f1, g1, false);
}

void Simulator::advanceTo(double t_end_s) {
  while (!stopped_ && state_.time_s < t_end_s) {
    switch (options_.integrator.kind) {
      case IntegratorKind::kAdaptive:
        stepAdaptive(t_end_s);
        break;
      case IntegratorKind::kFixedStep:
        stepFixed(t_end_s, false);
        break;
      case IntegratorKind::kPaperFixedStep:
        stepFixed(t_end_s, true);
        break;
    }
  }
}

int Simulator::advanceSteps(int steps, double max_time_s) {
  const int target = heel_strikes_ + steps;
  const double t_end = state_.time_s + max_time_s;
  const int start = heel_strikes_;
  while (!stopped_ && heel_strikes_ < target && state_.time_s < t_end) {
    switch (options_.integrator.kind) {
      case IntegratorKind::kAdaptive:
        stepAdaptive(t_end);
        break;
      case IntegratorKind::kFixedStep:
        stepFixed(t_end, false);
        break;
      case IntegratorKind::kPaperFixedStep:
        stepFixed(t_end, true);
        break;
    }
  }
  return heel_strikes_ - start;
}

}  // namespace walker_sim

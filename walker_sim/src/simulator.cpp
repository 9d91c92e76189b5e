// The Simulator's continuous side: the integrators, the guards on their dense output, and the
// event location (the impacts and resets are in simulator_impacts.cpp).
#include "walker_sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walker_sim {
namespace {
constexpr double kRootTimeTolerance_s = 1e-13;
constexpr int kRootIterations = 100;
}  // namespace

Simulator::Simulator(const WalkerModel& model, const SimulatorOptions& options)
    : model_(model), options_(options) {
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
  if (state_.phase == Phase::kKneeLocked) {
    // Exact by construction; reassert against rounding in interpolation.
    state_.theta_rad[2] =
        state_.theta_rad[1] - model_.parameters().leg(state_.swing()).knee_offset_rad;
    state_.omega_radps[2] = state_.omega_radps[1];
  }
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

template <typename Interpolate>
int Simulator::locateEvents(double t0, const EventValues& g0, double t1, const EventValues& g1,
                            Interpolate interpolate, LocatedEvent* found) {
  const Phase phase = state_.phase;
  int count = 0;
  const GuardArming arming{knee_armed_, tip_armed_, options_.detect_scuff};
#pragma GCC unroll 8  // the table's entries become constants: this runs every step
  for (int slot = 0; slot < kGuardCount; ++slot) {
    const double a = g0[slot], b = g1[slot];
    if (!((a > 0.0 && b <= 0.0) || (a < 0.0 && b >= 0.0))) continue;  // no sign change: usual
    if (!crosses(a, b, kGuards[slot].direction) ||
        !watched(static_cast<EventGuard>(slot), phase, arming))
      continue;
    auto g = [&](double t) {
      EventValues v;
      eventValues(t, interpolate(t), &v);
      return v[slot];
    };
    const double t =
        findCrossing(g, t0, g0[slot], t1, g1[slot], kRootTimeTolerance_s, kRootIterations);
    found[count++] = LocatedEvent{t, slot};
  }
  for (int i = 1; i < count; ++i)  // in time order (at most kGuardCount entries)
    for (int j = i; j > 0 && found[j].time_s < found[j - 1].time_s; --j)
      std::swap(found[j], found[j - 1]);
  return count;
}

template <typename Interpolate>
void Simulator::reportMonitors(const LocatedEvent* found, int n, const EventValues& g1,
                               Interpolate interpolate) {
  for (int i = 0; i < n; ++i) {
    const double t = found[i].time_s;
    const Vector8 y = interpolate(t);
    switch (found[i].slot) {
      case kTipRateGuard: {
        const double height = model_.swingTipPosition(state_.stance, y.head<3>()).y();
        if (height > 0.0 && !(height >= step_.min_clearance_m)) step_.min_clearance_m = height;
        break;
      }
      case kStanceKneeGuard:
        emit(g1[kStanceKneeGuard] > 0.0 ? EventType::kStanceKneeUnload
                                        : EventType::kStanceKneeReload,
             t, y);
        break;
      case kSwingKneeGuard:
        emit(g1[kSwingKneeGuard] > 0.0 ? EventType::kSwingKneeUnload : EventType::kSwingKneeReload,
             t, y);
        break;
      default:
        break;
    }
  }
}

void Simulator::applyTerminal(const LocatedEvent& event, const Vector8& y) {
  const double t = event.time_s;
  const bool knee_free = state_.phase == Phase::kKneeFree;
  switch (event.slot) {
    case kKneeGuard:
      kneeStrike(t, y);
      break;
    case kTipGuard:
      if (knee_free)
        fail(EventType::kScuff, t, y);
      else if (footAhead(model_, state_.stance, y.head<3>()))
        heelStrike(t, y);
      else
        fail(EventType::kScuff, t, y);
      break;
    case kFallGuard:
      fail(fallType(model_, state_.stance, y.head<3>()), t, y);
      break;
    case kTimeoutGuard:
      fail(EventType::kStepTimeout, t, y);
      break;
    default:
      break;
  }
}

template <typename Interpolate>
bool Simulator::processSpan(double t0, const EventValues& g0, double t1, const Vector8& y1,
                            const EventValues& g1, Interpolate interpolate) {
  if (!options_.events) {
    emitSamples(t0, t1, interpolate);
    return false;
  }
  const bool knee_free = state_.phase == Phase::kKneeFree;
  LocatedEvent found[kGuardCount];
  const int count = locateEvents(t0, g0, t1, g1, interpolate, found);
  auto terminal = [&](const LocatedEvent& e) {
    if (e.slot == kTipGuard && !knee_free && !options_.detect_scuff) {
      // Without scuff detection a straight swing leg passing behind the stance foot goes on.
      const Vector8 y = interpolate(e.time_s);
      return footAhead(model_, state_.stance, y.head<3>());
    }
    return kGuards[e.slot].terminal;
  };
  int cut = -1;
  for (int i = 0; i < count && cut < 0; ++i)
    if (terminal(found[i])) cut = i;
  const double t_end = cut >= 0 ? found[cut].time_s : t1;
  emitSamples(t0, t_end, interpolate);

  reportMonitors(found, cut >= 0 ? cut : count, g1, interpolate);
  if (cut < 0) return false;
  applyTerminal(found[cut], interpolate(found[cut].time_s));
  (void)y1;
  return true;
}

void Simulator::acceptSpan(double t1, const Vector8& y1, const Vector8& f1, const EventValues& g1) {
  unpackState(t1, y1);
  derivative_ = f1;
  have_derivative_ = true;
  events_now_ = g1;
  have_events_ = true;
  if (options_.integrator.kind != IntegratorKind::kPaperFixedStep) updateArming(g1);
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
    if (options_.events && events_now_[kStanceKneeGuard] > 0.0)
      emit(EventType::kStanceKneeUnload, state_.time_s, y);
    if (options_.events && state_.phase == Phase::kKneeLocked && events_now_[kSwingKneeGuard] > 0.0)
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
  if (!processSpan(t0, g0, t1, y1, g1, interpolate)) acceptSpan(t1, y1, k7, g1);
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
  if (!paper_events) {
    const EventValues g0 = events_now_;
    auto interpolate = [&](double t) {
      if (t <= t0) return y0;
      if (t >= t1) return y1;
      return rk4(t0, y0, k1, t - t0);
    };
    if (processSpan(t0, g0, t1, y1, g1, interpolate)) return;
    acceptSpan(t1, y1, f1, g1);
    return;
  }

  stepPaper(t0, y0, k1, t1, y1, f1, g1);
}

// The paper's scheme: events decided on the grid by thresholds.
void Simulator::stepPaper(double t0, const Vector8& y0, const Vector8& k1, double t1,
                          const Vector8& y1, const Vector8& f1, const EventValues& g1) {
  const IntegratorOptions& o = options_.integrator;
  const EventValues g0 = events_now_;
  emitSamples(t0, t1,
              [&](double t) { return t <= t0 ? y0 : (t >= t1 ? y1 : rk4(t0, y0, k1, t - t0)); });
  if (!options_.events) {
    acceptSpan(t1, y1, f1, g1);
    return;
  }
  if (g1[kStanceKneeGuard] * g0[kStanceKneeGuard] < 0.0)
    emit(g1[kStanceKneeGuard] > 0.0 ? EventType::kStanceKneeUnload : EventType::kStanceKneeReload,
         t1, y1);
  if (state_.phase == Phase::kKneeLocked && g1[kSwingKneeGuard] * g0[kSwingKneeGuard] < 0.0)
    emit(g1[kSwingKneeGuard] > 0.0 ? EventType::kSwingKneeUnload : EventType::kSwingKneeReload, t1,
         y1);
  if (g1[kFallGuard] <= 0.0) {
    fail(fallType(model_, state_.stance, y1.head<3>()), t1, y1);
    return;
  }
  if (g1[kTimeoutGuard] >= 0.0) {
    fail(EventType::kStepTimeout, t1, y1);
    return;
  }
  const double tip = g1[kTipGuard];
  if (state_.phase == Phase::kKneeFree) {
    knee_armed_ = knee_armed_ || g1[kKneeGuard] > o.paper_knee_angle_rad;
    tip_armed_ = tip_armed_ || tip > o.paper_heel_height_m;
    if (tip_armed_ && tip < 0.0 && options_.detect_scuff) {
      fail(EventType::kScuff, t1, y1);
      return;
    }
    if (knee_armed_ && g1[kKneeGuard] < o.paper_knee_angle_rad) {
      kneeStrike(t1, y1);
      return;
    }
  } else if (tip < o.paper_heel_height_m) {
    if (footAhead(model_, state_.stance, y1.head<3>())) {
      heelStrike(t1, y1);
      return;
    }
    if (tip < 0.0 && options_.detect_scuff) {
      fail(EventType::kScuff, t1, y1);
      return;
    }
  }
  if (g1[kTipRateGuard] >= 0.0 && g0[kTipRateGuard] < 0.0 && tip > 0.0 &&
      (state_.phase == Phase::kKneeLocked || tip_armed_) && !(tip >= step_.min_clearance_m))
    step_.min_clearance_m = tip;
  acceptSpan(t1, y1, f1, g1);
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

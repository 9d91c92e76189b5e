#include "walker_sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walker_sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kArmThreshold = 1e-9;
constexpr double kRootTimeTolerance_s = 1e-13;

// Dormand-Prince 5(4) (Hairer, Norsett, Wanner: dopri5) with its continuous extension.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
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
  }
  return "unknown";
}

bool isFailure(EventType type) {
  return type == EventType::kScuff || type == EventType::kFallForward ||
         type == EventType::kFallBackward || type == EventType::kFootDidNotLift ||
         type == EventType::kStepTimeout;
}

struct Simulator::Dense {
  double t0, h;
  Vector8 r1, r2, r3, r4, r5;
  Vector8 operator()(double t) const {
    const double s = (t - t0) / h;
    const double s1 = 1.0 - s;
    return r1 + s * (r2 + s1 * (r3 + s * (r4 + s1 * r5)));
  }
};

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
  const WalkerParameters& p = model_.parameters();
  const bool free_knee = state_.phase == Phase::kKneeFree;
  (*g)[kKneeSlot] = free_knee ? theta[2] - theta[1] + p.leg(state_.swing()).knee_offset_rad : 1.0;
  const WalkerModel::EventKinematics k =
      known_kinematics ? *known_kinematics : model_.eventKinematics(stance, theta, omega);
  (*g)[kTipSlot] = k.tip.y();
  (*g)[kTipRateSlot] = k.tip_velocity.y();
  (*g)[kFallSlot] = k.hip.y() - options_.fall_hip_height_ratio * p.leg(stance).length_m();
  (*g)[kTimeoutSlot] = (t - step_.start_time_s) - options_.max_step_duration_s;
  const KneeTorques knees =
      known ? *known
            : model_.kneeTorques(stance, state_.phase, theta, omega, torqueAt(t, theta, omega));
  (*g)[kStanceKneeSlot] = knees.stance_nm;
  (*g)[kSwingKneeSlot] = free_knee ? -1.0 : knees.swing_nm;
}

namespace {
enum class Crossing { kFalling, kRising, kEither };

bool crosses(double g0, double g1, Crossing direction) {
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

// Illinois regula falsi on [a, b] where f(a) and f(b) bracket a root.
template <typename F>
double findRoot(F f, double a, double fa, double b, double fb) {
  int side = 0;
  for (int iteration = 0; iteration < 100 && (b - a) > kRootTimeTolerance_s; ++iteration) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double fc = f(c);
    if (fc == 0.0) return c;
    if ((fc > 0.0) == (fb > 0.0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  // The end on the far side of the crossing, so the event's condition holds there.
  return b;
}
}  // namespace

struct LocatedEvent {
  double time_s;
  int slot;
};

void Simulator::reset(const HybridState& state) {
  if (!state.theta_rad.allFinite() || !state.omega_radps.allFinite() ||
      !std::isfinite(state.time_s))
    throw std::invalid_argument("reset: state has non-finite entries");
  state_ = state;
  input_energy_paper_j_ = 0.0;
  work_mechanical_j_ = 0.0;
  stopped_ = false;
  stop_reason_ = EventType::kHeelStrike;
  step_h_ = 0.0;
  heel_strikes_ = 0;
  have_derivative_ = false;
  have_events_ = false;
  sample_origin_s_ = next_sample_s_ = state_.time_s;
  samples_emitted_ = 0;
  grid_origin_s_ = state_.time_s;
  beginStep();
  if (state_.phase == Phase::kKneeLocked) {
    state_.theta_rad[2] =
        state_.theta_rad[1] - model_.parameters().leg(state_.swing()).knee_offset_rad;
    state_.omega_radps[2] = state_.omega_radps[1];
    knee_armed_ = false;
    tip_armed_ = true;
  } else {
    const double knee = state_.theta_rad[2] - state_.theta_rad[1] +
                        model_.parameters().leg(state_.swing()).knee_offset_rad;
    if (options_.events && knee < -1e-9)
      throw std::invalid_argument("reset: the swing knee is bent past its stopper");
    const double tip = model_.swingTipPosition(state_.stance, state_.theta_rad).y();
    knee_armed_ = knee > kArmThreshold;
    tip_armed_ = tip > kArmThreshold;
    if (options_.events && (!tip_armed_ || !knee_armed_)) enterPhase1();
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

void Simulator::enterPhase1() {
  // Called with the swing knee on its stopper and (after heel strike) the swing foot on the floor.
  const Vector3& w = state_.omega_radps;
  const Vector8 y = packState();
  const double tip = model_.swingTipPosition(state_.stance, state_.theta_rad).y();
  if (tip <= kArmThreshold) {
    const double lift = model_.swingTipVelocity(state_.stance, state_.theta_rad, w).y();
    if (!(lift > 0.0)) {
      fail(EventType::kFootDidNotLift, state_.time_s, y);
      return;
    }
  }
  const double knee = state_.theta_rad[2] - state_.theta_rad[1] +
                      model_.parameters().leg(state_.swing()).knee_offset_rad;
  if (knee <= kArmThreshold && w[2] - w[1] < 0.0) {
    // The knee closes against its stopper at once: it stays locked.
    kneeStrike(state_.time_s, y);
  }
}

void Simulator::emit(EventType type, double t, const Vector8& y) {
  if (!on_event_) return;
  GaitEventRecord e;
  e.type = type;
  e.time_s = t;
  e.stance = state_.stance;
  e.step_index = state_.step_index;
  e.theta_rad = y.head<3>();
  e.omega_before_radps = y.segment<3>(3);
  e.omega_after_radps = e.omega_before_radps;
  on_event_(e);
}

void Simulator::fail(EventType type, double t, const Vector8& y) {
  unpackState(t, y);
  stopped_ = true;
  stop_reason_ = type;
  have_derivative_ = false;
  have_events_ = false;
  emit(type, t, y);
}

void Simulator::kneeStrike(double t, const Vector8& y) {
  unpackState(t, y);
  const Leg stance = state_.stance;
  const Vector3 theta_at_event = state_.theta_rad;
  Vector3 theta = state_.theta_rad;
  theta[2] = theta[1] - model_.parameters().leg(state_.swing()).knee_offset_rad;
  const Vector3 before = state_.omega_radps;
  const Vector3 after = model_.kneeStrikeRates(stance, theta, before);
  const double lost =
      model_.kineticEnergy(stance, theta, before) - model_.kineticEnergy(stance, theta, after);
  state_.theta_rad = theta;
  state_.omega_radps = after;
  state_.phase = Phase::kKneeLocked;
  step_.knee_strike_time_s = t - step_.start_time_s;
  step_.knee_strike_omega_before_radps = before;
  step_.knee_strike_omega_after_radps = after;
  step_.knee_strike_energy_lost_j = lost;
  have_derivative_ = false;
  have_events_ = false;
  knee_armed_ = false;
  if (on_event_) {
    GaitEventRecord e;
    e.type = EventType::kKneeStrike;
    e.time_s = t;
    e.stance = stance;
    e.step_index = state_.step_index;
    e.theta_rad = theta_at_event;
    e.omega_before_radps = before;
    e.omega_after_radps = after;
    e.energy_lost_j = lost;
    on_event_(e);
  }
  // The straight swing leg must clear the floor, or land in front.
  const Vector2 tip = model_.swingTipPosition(stance, theta);
  if (tip.y() <= 0.0) {
    if (tip.x() < 0.0)
      heelStrike(t, packState());
    else if (options_.detect_scuff)
      fail(EventType::kScuff, t, packState());
    return;
  }
  tip_armed_ = true;
}

void Simulator::heelStrike(double t, const Vector8& y) {
  unpackState(t, y);
  const Leg stance = state_.stance;
  const Vector3 theta = state_.theta_rad;
  const Vector3 before = state_.omega_radps;
  const HeelStrikeResult r = model_.heelStrike(stance, theta, before);
  const Leg new_stance = otherLeg(stance);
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
  state_.phase = Phase::kKneeFree;
  state_.theta_rad = r.theta_rad;
  state_.omega_radps = r.omega_radps;
  state_.stance_foot_m += length;
  state_.step_index += 1;
  step_.end_state = state_;
  ++heel_strikes_;
  have_derivative_ = false;
  have_events_ = false;

  if (on_event_) {
    GaitEventRecord e;
    e.type = EventType::kHeelStrike;
    e.time_s = t;
    e.stance = stance;
    e.step_index = step_.step_index;
    e.theta_rad = theta;
    e.omega_before_radps = before;
    e.omega_after_radps = r.omega_radps;
    e.energy_lost_j = lost;
    e.step_length_m = length;
    e.step_duration_s = step_.duration_s;
    on_event_(e);
  }
  if (on_step_) on_step_(step_);
  beginStep();
  knee_armed_ = false;
  tip_armed_ = false;
  enterPhase1();
}

void Simulator::updateArming(const EventValues& g) {
  if (state_.phase == Phase::kKneeFree) {
    knee_armed_ = knee_armed_ || g[kKneeSlot] > kArmThreshold;
    tip_armed_ = tip_armed_ || g[kTipSlot] > kArmThreshold;
  }
}

void Simulator::accumulateMonitors(const EventValues& g) {
  step_.stance_knee_torque_min_nm = std::min(step_.stance_knee_torque_min_nm, g[kStanceKneeSlot]);
  step_.stance_knee_torque_max_nm = std::max(step_.stance_knee_torque_max_nm, g[kStanceKneeSlot]);
  if (state_.phase == Phase::kKneeLocked)
    step_.swing_knee_torque_max_nm = std::max(step_.swing_knee_torque_max_nm, g[kSwingKneeSlot]);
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
bool Simulator::processSpan(double t0, const EventValues& g0, double t1, const Vector8& y1,
                            const EventValues& g1, Interpolate interpolate) {
  if (!options_.events) {
    emitSamples(t0, t1, interpolate);
    return false;
  }
  const Phase phase = state_.phase;
  const bool knee_free = phase == Phase::kKneeFree;
  LocatedEvent found[kSlotCount];
  int count = 0;
  auto consider = [&](int slot, bool active, Crossing direction) {
    if (!active || !crosses(g0[slot], g1[slot], direction)) return;
    auto g = [&](double t) {
      EventValues v;
      eventValues(t, interpolate(t), &v);
      return v[slot];
    };
    found[count++] = LocatedEvent{findRoot(g, t0, g0[slot], t1, g1[slot]), slot};
  };
  consider(kKneeSlot, knee_free && knee_armed_, Crossing::kFalling);
  consider(kTipSlot, !knee_free || (tip_armed_ && options_.detect_scuff), Crossing::kFalling);
  consider(kTipRateSlot, !knee_free || tip_armed_, Crossing::kRising);
  consider(kFallSlot, true, Crossing::kFalling);
  consider(kTimeoutSlot, true, Crossing::kRising);
  consider(kStanceKneeSlot, true, Crossing::kEither);
  consider(kSwingKneeSlot, !knee_free, Crossing::kEither);
  for (int i = 1; i < count; ++i)  // in time order (at most kSlotCount entries)
    for (int j = i; j > 0 && found[j].time_s < found[j - 1].time_s; --j)
      std::swap(found[j], found[j - 1]);

  auto terminal = [&](const LocatedEvent& e) {
    if (e.slot == kTipSlot && !knee_free && !options_.detect_scuff) {
      // Without scuff detection a straight swing leg passing behind the stance foot goes on.
      const Vector8 y = interpolate(e.time_s);
      return model_.swingTipPosition(state_.stance, y.head<3>()).x() < 0.0;
    }
    return e.slot == kKneeSlot || e.slot == kTipSlot || e.slot == kFallSlot ||
           e.slot == kTimeoutSlot;
  };
  int cut = -1;
  for (int i = 0; i < count && cut < 0; ++i)
    if (terminal(found[i])) cut = i;
  const double t_end = cut >= 0 ? found[cut].time_s : t1;
  emitSamples(t0, t_end, interpolate);

  const int monitors = cut >= 0 ? cut : count;
  for (int i = 0; i < monitors; ++i) {
    const double t = found[i].time_s;
    const Vector8 y = interpolate(t);
    switch (found[i].slot) {
      case kTipRateSlot: {
        const double height = model_.swingTipPosition(state_.stance, y.head<3>()).y();
        if (height > 0.0 && !(height >= step_.min_clearance_m)) step_.min_clearance_m = height;
        break;
      }
      case kStanceKneeSlot:
        emit(
            g1[kStanceKneeSlot] > 0.0 ? EventType::kStanceKneeUnload : EventType::kStanceKneeReload,
            t, y);
        break;
      case kSwingKneeSlot:
        emit(g1[kSwingKneeSlot] > 0.0 ? EventType::kSwingKneeUnload : EventType::kSwingKneeReload,
             t, y);
        break;
      default:
        break;
    }
  }
  if (cut < 0) return false;

  const double t = found[cut].time_s;
  const Vector8 y = interpolate(t);
  switch (found[cut].slot) {
    case kKneeSlot:
      kneeStrike(t, y);
      break;
    case kTipSlot:
      if (knee_free)
        fail(EventType::kScuff, t, y);
      else if (model_.swingTipPosition(state_.stance, y.head<3>()).x() < 0.0)
        heelStrike(t, y);
      else
        fail(EventType::kScuff, t, y);
      break;
    case kFallSlot:
      fail(model_.hipPosition(state_.stance, y.head<3>()).x() < 0.0 ? EventType::kFallForward
                                                                    : EventType::kFallBackward,
           t, y);
      break;
    case kTimeoutSlot:
      fail(EventType::kStepTimeout, t, y);
      break;
    default:
      break;
  }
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
    if (options_.events && events_now_[kStanceKneeSlot] > 0.0)
      emit(EventType::kStanceKneeUnload, state_.time_s, y);
    if (options_.events && state_.phase == Phase::kKneeLocked && events_now_[kSwingKneeSlot] > 0.0)
      emit(EventType::kSwingKneeUnload, state_.time_s, y);
  }
}

void Simulator::stepAdaptive(double t_limit) {
  prepare();
  const IntegratorOptions& o = options_.integrator;
  const double t0 = state_.time_s;
  const Vector8 y0 = packState();
  const Vector8& k1 = derivative_;
  if (!(step_h_ > 0.0)) step_h_ = std::min(1e-3, o.max_step_s);
  double h = std::min(step_h_, o.max_step_s);
  bool truncated = false;
  if (t0 + h >= t_limit) {
    h = t_limit - t0;
    truncated = true;
  }
  Vector8 k2, k3, k4, k5, k6, k7, y1;
  KneeTorques knees1;
  WalkerModel::EventKinematics kinematics1;
  for (;;) {
    rhs(t0 + c2 * h, y0 + h * (a21 * k1), &k2);
    rhs(t0 + c3 * h, y0 + h * (a31 * k1 + a32 * k2), &k3);
    rhs(t0 + c4 * h, y0 + h * (a41 * k1 + a42 * k2 + a43 * k3), &k4);
    rhs(t0 + c5 * h, y0 + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4), &k5);
    rhs(t0 + h, y0 + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5), &k6);
    y1 = y0 + h * (a71 * k1 + a73 * k3 + a74 * k4 + a75 * k5 + a76 * k6);
    rhs(t0 + h, y1, &k7, &knees1, &kinematics1);
    const Vector8 err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    double sum = 0.0;
    for (int i = 0; i < 6; ++i) {
      const double scale = o.tolerance * (1.0 + std::max(std::abs(y0[i]), std::abs(y1[i])));
      sum += (err[i] / scale) * (err[i] / scale);
    }
    const double norm = std::sqrt(sum / 6.0);
    const double factor = norm > 0.0 ? std::clamp(0.9 * std::pow(norm, -0.2), 0.2, 5.0) : 5.0;
    if (norm <= 1.0 && std::isfinite(norm)) {
      ++accepted_steps_;
      if (!truncated || factor < 1.0) step_h_ = std::min(h * factor, o.max_step_s);
      break;
    }
    ++rejected_steps_;
    h *= std::isfinite(norm) ? std::max(0.2, factor) : 0.1;
    truncated = false;
    if (h < 1e-14)
      throw std::runtime_error("adaptive integrator: step size underflow at t = " +
                               std::to_string(t0));
  }
  Dense dense;
  dense.t0 = t0;
  dense.h = h;
  dense.r1 = y0;
  dense.r2 = y1 - y0;
  dense.r3 = h * k1 - dense.r2;
  dense.r4 = dense.r2 - h * k7 - dense.r3;
  dense.r5 = h * (d1 * k1 + d3 * k3 + d4 * k4 + d5 * k5 + d6 * k6 + d7 * k7);
  const double t1 = (truncated && h == t_limit - t0) ? t_limit : t0 + h;

  EventValues g1;
  eventValues(t1, y1, &g1, &knees1, &kinematics1);
  const EventValues g0 = events_now_;
  auto interpolate = [&dense, t1, &y1](double t) { return t >= t1 ? y1 : dense(t); };
  if (!processSpan(t0, g0, t1, y1, g1, interpolate)) acceptSpan(t1, y1, k7, g1);
}

Simulator::Vector8 Simulator::rk4(double t0, const Vector8& y0, const Vector8& k1, double h) {
  Vector8 k2, k3, k4;
  rhs(t0 + 0.5 * h, y0 + (0.5 * h) * k1, &k2);
  rhs(t0 + 0.5 * h, y0 + (0.5 * h) * k2, &k3);
  rhs(t0 + h, y0 + h * k3, &k4);
  return y0 + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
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

  // The paper's scheme: events decided on the grid by thresholds.
  const IntegratorOptions& o = options_.integrator;
  const EventValues g0 = events_now_;
  if (!options_.events) {
    emitSamples(t0, t1,
                [&](double t) { return t <= t0 ? y0 : (t >= t1 ? y1 : rk4(t0, y0, k1, t - t0)); });
    acceptSpan(t1, y1, f1, g1);
    return;
  }
  emitSamples(t0, t1,
              [&](double t) { return t <= t0 ? y0 : (t >= t1 ? y1 : rk4(t0, y0, k1, t - t0)); });
  if (g1[kStanceKneeSlot] * g0[kStanceKneeSlot] < 0.0)
    emit(g1[kStanceKneeSlot] > 0.0 ? EventType::kStanceKneeUnload : EventType::kStanceKneeReload,
         t1, y1);
  if (state_.phase == Phase::kKneeLocked && g1[kSwingKneeSlot] * g0[kSwingKneeSlot] < 0.0)
    emit(g1[kSwingKneeSlot] > 0.0 ? EventType::kSwingKneeUnload : EventType::kSwingKneeReload, t1,
         y1);
  if (g1[kFallSlot] <= 0.0) {
    fail(model_.hipPosition(state_.stance, y1.head<3>()).x() < 0.0 ? EventType::kFallForward
                                                                   : EventType::kFallBackward,
         t1, y1);
    return;
  }
  if (g1[kTimeoutSlot] >= 0.0) {
    fail(EventType::kStepTimeout, t1, y1);
    return;
  }
  const double tip = g1[kTipSlot];
  if (state_.phase == Phase::kKneeFree) {
    knee_armed_ = knee_armed_ || g1[kKneeSlot] > o.paper_knee_angle_rad;
    tip_armed_ = tip_armed_ || tip > o.paper_heel_height_m;
    if (tip_armed_ && tip < 0.0 && options_.detect_scuff) {
      fail(EventType::kScuff, t1, y1);
      return;
    }
    if (knee_armed_ && g1[kKneeSlot] < o.paper_knee_angle_rad) {
      kneeStrike(t1, y1);
      return;
    }
  } else if (tip < o.paper_heel_height_m) {
    if (model_.swingTipPosition(state_.stance, y1.head<3>()).x() < 0.0) {
      heelStrike(t1, y1);
      return;
    }
    if (tip < 0.0 && options_.detect_scuff) {
      fail(EventType::kScuff, t1, y1);
      return;
    }
  }
  if (g1[kTipRateSlot] >= 0.0 && g0[kTipRateSlot] < 0.0 && tip > 0.0 &&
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
  for (int i = 0; i < 30; ++i) {
    const double height = model.swingTipPosition(stance, s.theta_rad).y();
    if (std::abs(height) < 1e-15) break;
    const double eps = 1e-7;
    Vector3 shifted = s.theta_rad;
    shifted[1] += eps;
    shifted[2] += eps;
    const double slope = (model.swingTipPosition(stance, shifted).y() - height) / eps;
    s.theta_rad[1] -= height / slope;
    s.theta_rad[2] -= height / slope;
  }
  s.omega_radps = Vector3(omega_ratio * theta0, 0.0, 0.0);
  return s;
}

}  // namespace walker_sim

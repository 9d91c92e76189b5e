// The second method for the step map's Jacobian: the variational equations along the hybrid
// orbit (the shared Dormand-Prince of integrator.h on the state and its transition matrix), run
// through the mode graph of events.h (its entry checks, arming and terminal events, located as
// the simulator locates them), with the saltation matrix at each knee and heel strike built from
// the graph's resets and guard gradients, projected on the section along the flow.
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>

#include "walker_sim/events.h"
#include "walker_sim/gait/gait.h"
#include "walker_sim/integrator.h"

namespace walker_sim {
namespace analysis {
namespace {
using Augmented = Dopri5<42>;
using AugmentedState = Augmented::State;

// Central differences of a map of the state, each entry moved by step * (1 + |y_j|).
template <typename F>
Matrix6 centralJacobian(F f, const Vector6& y, double step) {
  Matrix6 d;
  for (int j = 0; j < 6; ++j) {
    const double h = step * (1.0 + std::abs(y[j]));
    Vector6 yp = y, ym = y;
    yp[j] += h;
    ym[j] -= h;
    d.col(j) = (f(yp) - f(ym)) / (2.0 * h);
  }
  return d;
}

// The state after a reset map (ResetState, HeelStrikeResult) as one vector.
template <typename Reset>
Vector6 stacked(const Reset& r) {
  Vector6 out;
  out << r.theta_rad, r.omega_radps;
  return out;
}

class VariationalFlow {
 public:
  VariationalFlow(GaitSystem& system) : system_(system), model_(system.model()) {}

  Vector6 field(Leg stance, Phase phase, const Vector6& y) {
    const Vector3 theta = y.head<3>();
    const Vector3 omega = y.tail<3>();
    const TorqueQuery query{0.0, phase, stance, theta, omega};
    const double tau = system_.torque().hipTorqueNm(query);
    Vector6 f;
    f.head<3>() = omega;
    f.tail<3>() = model_.accelerations(stance, phase, theta, omega, tau);
    return f;
  }

  Matrix6 jacobian(Leg stance, Phase phase, const Vector6& y) {
    return centralJacobian([&](const Vector6& v) { return field(stance, phase, v); }, y, 1e-6);
  }

  // Every guard of the table at a state (the simulator's guardValues, with the same context).
  GuardValues guards(Leg stance, Phase phase, double t, double step_start_s, const Vector6& y) {
    const Vector3 theta = y.head<3>();
    const Vector3 omega = y.tail<3>();
    const TorqueQuery query{0.0, phase, stance, theta, omega};
    const double tau = system_.torque().hipTorqueNm(query);
    const SimulatorOptions& o = system_.simulatorOptions();
    const GuardContext context{stance, phase, step_start_s, o.fall_hip_height_ratio,
                               o.max_step_duration_s};
    GuardValues g;
    guardValues(model_, context, t, theta, model_.eventKinematics(stance, theta, omega),
                model_.kneeTorques(stance, phase, theta, omega, tau), &g);
    return g;
  }
  // The gradient of a guard of the angles (the knee's, the tip height's), from its rate.
  Vector6 gradient(Leg stance, EventGuard guard, const Vector6& y) const {
    return guardGradient(model_, stance, guard, Vector3(y.head<3>()));
  }

  Vector6 kneeReset(Leg stance, const Vector6& y) const {
    return stacked(kneeStrikeReset(model_, stance, Vector3(y.head<3>()), Vector3(y.tail<3>())));
  }
  Vector6 heelReset(Leg stance, const Vector6& y) const {
    return stacked(heelStrikeReset(model_, stance, Vector3(y.head<3>()), Vector3(y.tail<3>())));
  }

  template <typename Reset>
  Matrix6 resetJacobian(Reset reset, const Vector6& y) const {
    return centralJacobian(reset, y, 1e-7);
  }

 private:
  GaitSystem& system_;
  const WalkerModel& model_;
};

Matrix6 saltation(const Matrix6& dr, const Vector6& f_minus, const Vector6& f_plus,
                  const Vector6& grad) {
  const double rate = grad.dot(f_minus);
  return dr + ((f_plus - dr * f_minus) * grad.transpose()) / rate;
}
}  // namespace

namespace {
// The hybrid orbit from a section point with its state transition matrix, one phase at a time.
// Each phase returns an empty string, or why the orbit cannot be followed.
class VariationalOrbit {
 public:
  VariationalOrbit(GaitSystem& system, const Section& x, double tolerance)
      : system_(system), flow_(system), integrator_(integratorOptions(system, tolerance)) {
    const HybridState start = system.stateFromSection(x, Leg::kInner);
    stance_ = start.stance;
    y_ << start.theta_rad, start.omega_radps;
  }

  // One step: the phases from heel strike to heel strike, as the mode graph chains them.
  std::string step(VariationalResult* out) {
    step_start_ = t_;
    phase_ = Phase::kKneeFree;
    heel_struck_ = false;
    while (!heel_struck_) {
      const std::string why = runPhase(out);
      if (!why.empty()) return why;
    }
    return "";
  }

  // The phase the orbit is in, from its entry to its first terminal event: an impact, with its
  // saltation (the next phase is the impact's), or why the orbit cannot be followed.
  std::string runPhase(VariationalResult* out) {
    const Phase phase = phase_;
    const ModeSpec& mode = modeOf(phase);
    const bool detect_scuff = system_.simulatorOptions().detect_scuff;
    const EntryVerdict entry = entryEvent(system_.model(), mode, stance_, Vector3(y_.head<3>()),
                                          Vector3(y_.tail<3>()), detect_scuff);
    if (entry.any) return entryFailure(entry.type);
    GuardArming arming =
        phase == Phase::kKneeFree
            ? armingAtReset(mode, flow_.guards(stance_, phase, t_, step_start_, y_))
            : armingAfterImpact(mode);
    restart();
    for (;;) {
      const double t0 = integrator_.time();
      const GuardValues g0 =
          flow_.guards(stance_, phase, t0, step_start_, head(integrator_.state()));
      const auto& dense = integrator_.step(rhs_, step_start_ + maxStepDuration());
      const double t1 = integrator_.time();
      const GuardValues g1 =
          flow_.guards(stance_, phase, t1, step_start_, head(integrator_.state()));
      auto at = [&](double s) { return s >= t1 ? integrator_.state() : dense(s); };
      auto guard_at = [&](int slot, double s) {
        return flow_.guards(stance_, phase, s, step_start_, head(at(s)))[slot];
      };
      LocatedCrossing found[kGuardCount];
      const int count = locateCrossings(mode, arming, detect_scuff, ExactLocating(), t0, g0, t1, g1,
                                        guard_at, found);
      for (int i = 0; i < count; ++i) {
        if (!isTerminal(mode.roles[found[i].slot].outcome)) continue;
        const double t_event = found[i].time_s;
        const AugmentedState z = at(t_event);
        const TerminalVerdict verdict = terminalEvent(system_.model(), mode, stance_, found[i].slot,
                                                      Vector3(z.head<3>()), true, detect_scuff);
        if (!verdict.terminal) continue;
        if (verdict.type == EventType::kKneeStrike) {
          kneeStrike(t_event, z, out);
          return "";
        }
        if (verdict.type == EventType::kHeelStrike) {
          heelStrike(t_event, z, out);
          return "";
        }
        return failure(verdict.type);
      }
      updateArming(mode, g1, kGuardArmThreshold, kGuardArmThreshold, &arming);
      if (t1 >= step_start_ + maxStepDuration()) return failure(EventType::kStepTimeout);
    }
  }

  // The Jacobian of the section map: the monodromy projected on the section along the flow.
  std::string project(const Section& x, VariationalResult* out);

 private:
  static Dopri5Options integratorOptions(const GaitSystem& system, double tolerance) {
    Dopri5Options io;
    io.tolerance = tolerance;
    io.absolute_tolerance = tolerance;
    io.max_step_s = system.simulatorOptions().integrator.max_step_s;
    return io;
  }
  static Vector6 head(const AugmentedState& z) { return z.head<6>(); }

  std::string inPhase(const char* what) const {
    return std::string(what) + (phase_ == Phase::kKneeFree ? " in phase 1" : " in phase 2");
  }
  std::string failure(EventType type) const {
    switch (type) {
      case EventType::kScuff:
        return phase_ == Phase::kKneeFree ? "the swing foot scuffs in phase 1"
                                          : "the swing foot lands behind the stance foot";
      case EventType::kStepTimeout:
        return inPhase("step timeout");
      default:
        return inPhase(eventName(type));
    }
  }
  std::string entryFailure(EventType type) const {
    if (phase_ == Phase::kKneeLocked)
      return "the straight swing leg is below the floor at knee strike";
    if (type == EventType::kKneeStrike)
      return "the knee closes at once after heel strike (not handled by the variational method)";
    return "the swing foot does not lift after heel strike";
  }
  double maxStepDuration() const { return system_.simulatorOptions().max_step_duration_s; }

  void restart() {
    AugmentedState z;
    z.head<6>() = y_;
    Eigen::Map<Matrix6>(z.data() + 6) = phi_;
    integrator_.reset(rhs_, t_, z);
  }

  // An impact at z: the reset (and its Jacobian), the saltation matrix from the guard's gradient
  // and the flows before (this stance, phase `before`) and after.
  template <typename Reset>
  void impact(const AugmentedState& z, Reset reset, const Vector6& grad, Phase before,
              Leg stance_after, Phase after) {
    const Vector6 ym = z.head<6>();
    const Matrix6 pm = Eigen::Map<const Matrix6>(z.data() + 6);
    const Matrix6 dr = flow_.resetJacobian(reset, ym);
    const Vector6 yp = reset(ym);
    const Vector6 f_minus = flow_.field(stance_, before, ym);
    const Vector6 f_plus = flow_.field(stance_after, after, yp);
    phi_ = saltation(dr, f_minus, f_plus, grad) * pm;
    y_ = yp;
  }

  void kneeStrike(double t_event, const AugmentedState& z, VariationalResult* out) {
    const Leg s = stance_;
    impact(
        z, [&](const Vector6& v) { return flow_.kneeReset(s, v); },
        flow_.gradient(stance_, kKneeGuard, head(z)), Phase::kKneeFree, stance_,
        kKneeStrikeImpact.next);
    t_ = t_event;
    phase_ = kKneeStrikeImpact.next;
    out->knee_strike_times_s.push_back(t_event - step_start_);
  }

  void heelStrike(double t_event, const AugmentedState& z, VariationalResult* out) {
    const Leg s = stance_;
    const Leg after = kHeelStrikeImpact.legs_exchange ? otherLeg(stance_) : stance_;
    impact(
        z, [&](const Vector6& v) { return flow_.heelReset(s, v); },
        flow_.gradient(stance_, kTipGuard, head(z)), Phase::kKneeLocked, after,
        kHeelStrikeImpact.next);
    t_ = t_event;
    stance_ = after;
    phase_ = kHeelStrikeImpact.next;
    heel_struck_ = true;
    out->heel_strike_times_s.push_back(t_event - step_start_);
  }

  struct Rhs {
    VariationalOrbit* orbit;
    void operator()(double, const AugmentedState& z, AugmentedState* dz) const {
      VariationalFlow& flow = orbit->flow_;
      const Vector6 state = z.head<6>();
      const Eigen::Map<const Matrix6> p(z.data() + 6);
      dz->head<6>() = flow.field(orbit->stance_, orbit->phase_, state);
      Eigen::Map<Matrix6> dp(dz->data() + 6);
      dp = flow.jacobian(orbit->stance_, orbit->phase_, state) * p;
    }
  };

  GaitSystem& system_;
  VariationalFlow flow_;
  Augmented integrator_;
  Rhs rhs_{this};
  Leg stance_ = Leg::kInner;
  Phase phase_ = Phase::kKneeFree;
  Vector6 y_;
  Matrix6 phi_ = Matrix6::Identity();
  double t_ = 0.0;
  double step_start_ = 0.0;
  bool heel_struck_ = false;
};

std::string VariationalOrbit::project(const Section& x, VariationalResult* out) {
  out->monodromy = phi_;
  // Project on the section along the flow: the perturbed orbit reaches its heel strike a little
  // earlier or later; the swing-tip height of the new swing leg (zero on the section) measures
  // how far along the flow the nominal end has moved.
  const Vector6 f_end = flow_.field(stance_, Phase::kKneeFree, y_);
  const Vector6 sigma = flow_.gradient(stance_, kTipGuard, y_);
  const double rate = sigma.dot(f_end);
  if (!(rate > 0.0)) return "the flow does not leave the section after the last heel strike";
  const Matrix6 projection = Matrix6::Identity() - (f_end * sigma.transpose()) / rate;
  Eigen::Matrix<double, 6, 4> embed;
  for (int j = 0; j < 4; ++j) {
    const double h = 1e-7;
    Section xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const HybridState sp = system_.stateFromSection(xp), sm = system_.stateFromSection(xm);
    Vector6 vp, vm;
    vp << sp.theta_rad, sp.omega_radps;
    vm << sm.theta_rad, sm.omega_radps;
    embed.col(j) = (vp - vm) / (2.0 * h);
  }
  Eigen::Matrix<double, 4, 6> pick = Eigen::Matrix<double, 4, 6>::Zero();
  pick(0, 0) = pick(1, 3) = pick(2, 4) = pick(3, 5) = 1.0;
  out->jacobian = pick * projection * phi_ * embed;
  out->x_end = Section(y_[0], y_[3], y_[4], y_[5]);
  return "";
}
}  // namespace

VariationalResult variationalJacobian(GaitSystem& system, const Section& x, int steps,
                                      double tolerance) {
  VariationalResult out;
  if (steps < 0) steps = system.mapSteps();
  VariationalOrbit orbit(system, x, tolerance);
  for (int step = 0; step < steps && out.failure.empty(); ++step) {
    out.failure = orbit.step(&out);
  }
  if (out.failure.empty()) out.failure = orbit.project(x, &out);
  out.ok = out.failure.empty();
  return out;
}

}  // namespace analysis
}  // namespace walker_sim

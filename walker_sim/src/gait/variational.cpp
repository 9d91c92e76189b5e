// The second method for the step map's Jacobian: the variational equations along the hybrid
// orbit (the shared Dormand-Prince of integrator.h on the state and its transition matrix), with
// the saltation matrix at each knee and heel strike built from the guards and resets of
// events.h, projected on the section along the flow.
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

  double kneeGuard(Leg stance, const Vector6& y) const {
    return walker_sim::kneeGuard(model_, stance, Vector3(y.head<3>()));
  }
  double tipHeight(Leg stance, const Vector6& y) const {
    return tipGuard(model_, stance, Vector3(y.head<3>()));
  }
  Vector6 tipGradient(Leg stance, const Vector6& y) const {
    Vector6 g = Vector6::Zero();
    for (int j = 0; j < 3; ++j) {
      Vector6 yp = y, ym = y;
      yp[j] += 1e-7;
      ym[j] -= 1e-7;
      g[j] = (tipHeight(stance, yp) - tipHeight(stance, ym)) / 2e-7;
    }
    return g;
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

  // Phase 1: until the knee strikes (armed once the knee has flexed), then its saltation.
  std::string kneeFree(VariationalResult* out) {
    step_start_ = t_;
    phase_ = Phase::kKneeFree;
    if (flow_.kneeGuard(stance_, y_) <= kGuardArmThreshold && y_[5] - y_[4] < 0.0)
      return "the knee closes at once after heel strike (not handled by the variational method)";
    bool knee_armed = flow_.kneeGuard(stance_, y_) > kGuardArmThreshold;
    bool tip_armed = flow_.tipHeight(stance_, y_) > kGuardArmThreshold;
    restart();
    for (;;) {
      const double t0 = integrator_.time();
      const Vector6 y0 = integrator_.state().head<6>();
      const double g0 = flow_.kneeGuard(stance_, y0), h0 = flow_.tipHeight(stance_, y0);
      const auto& dense = integrator_.step(rhs_, step_start_ + maxStepDuration());
      const double t1 = integrator_.time();
      const Vector6 y1 = integrator_.state().head<6>();
      const double g1 = flow_.kneeGuard(stance_, y1), h1 = flow_.tipHeight(stance_, y1);
      double t_knee = std::numeric_limits<double>::infinity();
      double t_scuff = std::numeric_limits<double>::infinity();
      if (knee_armed && crosses(g0, g1, kGuards[kKneeGuard].direction))
        t_knee = findCrossing([&](double s) { return flow_.kneeGuard(stance_, head(dense(s))); },
                              t0, g0, t1, g1);
      if (tip_armed && crosses(h0, h1, kGuards[kTipGuard].direction))
        t_scuff = findCrossing([&](double s) { return flow_.tipHeight(stance_, head(dense(s))); },
                               t0, h0, t1, h1);
      if (t_scuff < t_knee) return "the swing foot scuffs in phase 1";
      if (std::isfinite(t_knee)) {
        kneeStrike(t_knee, t_knee >= t1 ? integrator_.state() : dense(t_knee), out);
        if (flow_.tipHeight(stance_, y_) <= 0.0)
          return "the straight swing leg is below the floor at knee strike";
        return "";
      }
      knee_armed = knee_armed || g1 > kGuardArmThreshold;
      tip_armed = tip_armed || h1 > kGuardArmThreshold;
      if (t1 >= step_start_ + maxStepDuration()) return "step timeout in phase 1";
    }
  }

  // Phase 2: until the swing foot reaches the floor, then the heel strike's saltation.
  std::string kneeLocked(VariationalResult* out) {
    phase_ = Phase::kKneeLocked;
    restart();
    for (;;) {
      const double t0 = integrator_.time();
      const double h0 = flow_.tipHeight(stance_, head(integrator_.state()));
      const auto& dense = integrator_.step(rhs_, step_start_ + maxStepDuration());
      const double t1 = integrator_.time();
      const double h1 = flow_.tipHeight(stance_, head(integrator_.state()));
      if (crosses(h0, h1, kGuards[kTipGuard].direction)) {
        const double t_event = findCrossing(
            [&](double s) { return flow_.tipHeight(stance_, head(dense(s))); }, t0, h0, t1, h1);
        const AugmentedState z = t_event >= t1 ? integrator_.state() : dense(t_event);
        if (!footAhead(system_.model(), stance_, Vector3(z.head<3>())))
          return "the swing foot lands behind the stance foot";
        heelStrike(t_event, z, out);
        return "";
      }
      if (t1 >= step_start_ + maxStepDuration()) return "step timeout in phase 2";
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
    Vector6 grad = Vector6::Zero();  // of the knee guard, theta3 - theta2 + phi_off
    grad[1] = -1.0;
    grad[2] = 1.0;
    impact(
        z, [&](const Vector6& v) { return flow_.kneeReset(s, v); }, grad, Phase::kKneeFree, stance_,
        Phase::kKneeLocked);
    t_ = t_event;
    out->knee_strike_times_s.push_back(t_event - step_start_);
  }

  void heelStrike(double t_event, const AugmentedState& z, VariationalResult* out) {
    const Leg s = stance_;
    impact(
        z, [&](const Vector6& v) { return flow_.heelReset(s, v); },
        flow_.tipGradient(stance_, head(z)), Phase::kKneeLocked, otherLeg(stance_),
        Phase::kKneeFree);
    t_ = t_event;
    stance_ = otherLeg(stance_);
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
};

std::string VariationalOrbit::project(const Section& x, VariationalResult* out) {
  out->monodromy = phi_;
  // Project on the section along the flow: the perturbed orbit reaches its heel strike a little
  // earlier or later; the swing-tip height of the new swing leg (zero on the section) measures
  // how far along the flow the nominal end has moved.
  const Vector6 f_end = flow_.field(stance_, Phase::kKneeFree, y_);
  const Vector6 sigma = flow_.tipGradient(stance_, y_);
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
    out.failure = orbit.kneeFree(&out);
    if (out.failure.empty()) out.failure = orbit.kneeLocked(&out);
  }
  if (out.failure.empty()) out.failure = orbit.project(x, &out);
  out.ok = out.failure.empty();
  return out;
}

}  // namespace analysis
}  // namespace walker_sim

#include "walker_sim/gait/gait.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "walker_sim/constants.h"

namespace walker_sim {
namespace analysis {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool sameSegment(const SegmentParameters& a, const SegmentParameters& b) {
  return a.mass_kg == b.mass_kg && a.length_m == b.length_m && a.com_m == b.com_m &&
         a.inertia_kgm2 == b.inertia_kgm2;
}

bool sameLeg(const LegParameters& a, const LegParameters& b) {
  return sameSegment(a.thigh, b.thigh) && sameSegment(a.shank, b.shank) &&
         a.knee_offset_rad == b.knee_offset_rad && a.knee_damping_nms == b.knee_damping_nms;
}
}  // namespace

SimulatorOptions analysisSimulatorOptions(double tolerance) {
  SimulatorOptions o;
  o.integrator.kind = IntegratorKind::kAdaptive;
  o.integrator.tolerance = tolerance;
  return o;
}

GaitSystem::GaitSystem(const WalkerParameters& parameters,
                       const walker_control::SelfExcitationConfig& control,
                       const SimulatorOptions& options, int map_steps)
    : model_(std::make_unique<WalkerModel>(parameters)), control_(control), options_(options) {
  const std::string error = walker_control::SelfExcitationLaw::validate(control);
  if (!error.empty()) throw std::invalid_argument("controller: " + error);
  torque_ = std::make_unique<SelfExcitationTorque>(*model_, control_);
  simulator_ = std::make_unique<Simulator>(*model_, options_);
  simulator_->setTorqueSource(torque_.get());
  symmetric_ = sameLeg(parameters.leg(Leg::kInner), parameters.leg(Leg::kOuter));
  if (map_steps < 0 || map_steps > 2)
    throw std::invalid_argument("map steps must be 0 (automatic), 1 or 2");
  map_steps_ = map_steps > 0 ? map_steps : (symmetric_ ? 1 : 2);
}

void GaitSystem::setGain(double k) {
  control_.gain_nm_per_rad = k;
  torque_->law().setGain(k);
}

HybridState GaitSystem::stateFromSection(const Section& x, Leg stance) const {
  const WalkerModel& m = *model_;
  const double offset = m.parameters().leg(otherLeg(stance)).knee_offset_rad;
  HybridState s;
  s.stance = stance;
  s.phase = Phase::kKneeFree;
  double theta2 = kPi - x[0];
  auto height = [&](double t2) {
    return m.swingTipPosition(stance, Vector3(x[0], t2, t2 - offset)).y();
  };
  for (int i = 0; i < 40; ++i) {
    const double h = height(theta2);
    if (std::abs(h) < 1e-15) break;
    const double eps = 1e-7;
    const double slope = (height(theta2 + eps) - height(theta2 - eps)) / (2.0 * eps);
    if (!(std::abs(slope) > 1e-12)) break;
    theta2 -= h / slope;
  }
  s.theta_rad = Vector3(x[0], theta2, theta2 - offset);
  s.omega_radps = x.tail<3>();
  return s;
}

Section GaitSystem::sectionOf(const HybridState& state) {
  return Section(state.theta_rad[0], state.omega_radps[0], state.omega_radps[1],
                 state.omega_radps[2]);
}

StepMapResult GaitSystem::run(const HybridState& start, int steps) {
  StepMapResult r;
  Simulator& sim = *simulator_;
  sim.onStep([&r](const StepRecord& record) { r.steps.push_back(record); });
  sim.onEvent(nullptr);
  sim.reset(start);
  r.steps_done = sim.advanceSteps(steps, steps * options_.max_step_duration_s + 1.0);
  sim.onStep(nullptr);
  r.end = sim.state();
  r.x = sectionOf(r.end);
  if (sim.stopped())
    r.failure = sim.stopReason();
  else if (r.steps_done < steps)
    r.failure = EventType::kStepTimeout;
  r.ok = r.steps_done == steps && !sim.stopped();
  return r;
}

StepMapResult GaitSystem::map(const Section& x, int steps, Leg stance) {
  if (!x.allFinite()) {
    StepMapResult r;
    r.failure = EventType::kFallForward;
    return r;
  }
  return run(stateFromSection(x, stance), steps < 0 ? map_steps_ : steps);
}

bool GaitSystem::jacobianCentral(const Section& x, double h, SectionJacobian* jacobian, int steps) {
  for (int j = 0; j < 4; ++j) {
    Section xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const StepMapResult p = map(xp, steps);
    if (!p.ok) return false;
    const StepMapResult m = map(xm, steps);
    if (!m.ok) return false;
    jacobian->col(j) = (p.x - m.x) / (2.0 * h);
  }
  return true;
}

const char* stabilityName(Stability s) {
  switch (s) {
    case Stability::kStable:
      return "stable";
    case Stability::kFlip:
      return "flip (period doubling)";
    case Stability::kFold:
      return "fold (multiplier through +1)";
    case Stability::kNeimarkSacker:
      return "Neimark-Sacker (complex pair)";
  }
  return "unknown";
}

std::vector<std::complex<double>> multipliersOf(const SectionJacobian& jacobian) {
  Eigen::EigenSolver<SectionJacobian> solver(jacobian, false);
  std::vector<std::complex<double>> out;
  for (int i = 0; i < 4; ++i) out.push_back(solver.eigenvalues()[i]);
  std::sort(out.begin(), out.end(),
            [](const std::complex<double>& a, const std::complex<double>& b) {
              if (std::abs(a) != std::abs(b)) return std::abs(a) > std::abs(b);
              return a.imag() > b.imag();
            });
  return out;
}

Stability classify(const std::vector<std::complex<double>>& multipliers, bool* stable) {
  double largest = 0.0;
  std::complex<double> dominant = 0.0;
  for (const auto& m : multipliers)
    if (std::abs(m) > largest) {
      largest = std::abs(m);
      dominant = m;
    }
  *stable = largest < 1.0;
  if (*stable) return Stability::kStable;
  if (std::abs(dominant.imag()) > 1e-7 * std::abs(dominant)) return Stability::kNeimarkSacker;
  return dominant.real() < 0.0 ? Stability::kFlip : Stability::kFold;
}

void describeLimitCycle(GaitSystem& system, const LimitCycleOptions& options, LimitCycle* c) {
  c->start = system.stateFromSection(c->fixed_point);
  const StepMapResult r = system.map(c->fixed_point);
  ++c->map_evaluations;
  c->steps = r.steps;
  double t = 0.0, length = 0.0, energy = 0.0, work = 0.0;
  double clearance = std::numeric_limits<double>::infinity();
  double stance_knee = -std::numeric_limits<double>::infinity();
  double swing_knee = -std::numeric_limits<double>::infinity();
  for (const StepRecord& s : r.steps) {
    t += s.duration_s;
    length += s.length_m;
    energy += s.input_energy_paper_j;
    work += s.work_mechanical_j;
    if (std::isfinite(s.min_clearance_m)) clearance = std::min(clearance, s.min_clearance_m);
    stance_knee = std::max(stance_knee, s.stance_knee_torque_max_nm);
    swing_knee = std::max(swing_knee, s.swing_knee_torque_max_nm);
  }
  const double n = std::max<size_t>(1, r.steps.size());
  c->period_s = t > 0.0 ? 2.0 * t / n : kNaN;
  c->step_length_m = length / n;
  c->velocity_mps = t > 0.0 ? length / t : kNaN;
  c->power_paper_w = t > 0.0 ? energy / t : kNaN;
  c->power_mechanical_w = t > 0.0 ? work / t : kNaN;
  c->efficiency_paper = c->power_paper_w > 0.0 ? c->velocity_mps / c->power_paper_w : kNaN;
  c->min_clearance_m = std::isfinite(clearance) ? clearance : kNaN;
  c->stance_knee_torque_max_nm = stance_knee;
  c->swing_knee_torque_max_nm = swing_knee;
  if (options.multipliers) {
    SectionJacobian j;
    c->map_evaluations += 8;
    if (system.jacobianCentral(c->fixed_point, options.fd_step, &j)) {
      c->jacobian = j;
      c->multipliers = multipliersOf(j);
      c->has_multipliers = true;
      c->stability = classify(c->multipliers, &c->stable);
    }
  }
}

namespace {
// The Newton residual f = P(z) - z of the step map P, one map evaluation counted in c; false
// (with what stopped the walker in *why when given) when the map fails or f is not finite.
bool stepMapResidual(GaitSystem& system, const Section& z, LimitCycle* c, Section* f,
                     EventType* why) {
  const StepMapResult r = system.map(z);
  ++c->map_evaluations;
  if (!r.ok) {
    if (why) *why = r.failure;
    return false;
  }
  *f = r.x - z;
  return f->allFinite();
}

// Newton's matrix DP - I at x, DP by central differences (8 map evaluations).
bool newtonMatrix(GaitSystem& system, const Section& x, double fd_step, LimitCycle* c,
                  SectionJacobian* a) {
  SectionJacobian j;
  c->map_evaluations += 8;
  if (!system.jacobianCentral(x, fd_step, &j)) return false;
  *a = j - SectionJacobian::Identity();
  return true;
}

// The Newton step -A^-1 f, cut to at most 0.3 in the max norm; false when it is not finite.
bool newtonStep(const SectionJacobian& a, const Section& f, Section* dx) {
  *dx = -a.partialPivLu().solve(f);
  if (!dx->allFinite()) return false;
  const double size = dx->lpNorm<Eigen::Infinity>();
  if (size > 0.3) *dx *= 0.3 / size;
  return true;
}

// Backtracking: the first of x + dx, x + dx/2, ... (8 tries) whose residual is below r.
bool backtrack(GaitSystem& system, const Section& x, const Section& dx, double r, LimitCycle* c,
               Section* xn, Section* fn) {
  double lambda = 1.0;
  for (int ls = 0; ls < 8; ++ls, lambda *= 0.5) {
    *xn = x + lambda * dx;
    if (stepMapResidual(system, *xn, c, fn, nullptr) && fn->lpNorm<Eigen::Infinity>() < r)
      return true;
  }
  return false;
}

// Broyden's rank-one update of A after the step s = xn - x, which changed the residual by y.
void broydenUpdate(const Section& s, const Section& y, SectionJacobian* a) {
  *a += ((y - *a * s) * s.transpose()) / s.squaredNorm();
}
}  // namespace

LimitCycle solveLimitCycle(GaitSystem& system, const Section& seed, const LimitCycleOptions& o) {
  LimitCycle c;
  Section x = seed;
  Section f;
  EventType why = EventType::kHeelStrike;
  if (!stepMapResidual(system, x, &c, &f, &why)) {
    c.failure = std::string("the step map fails at the seed: ") + eventName(why);
    return c;
  }
  SectionJacobian a;
  bool have_a = false, fresh = false;
  for (c.iterations = 0; c.iterations <= o.max_iterations; ++c.iterations) {
    const double r = f.lpNorm<Eigen::Infinity>();
    c.residual = r;
    if (r < o.tolerance) {
      c.found = true;
      c.fixed_point = x;
      break;
    }
    if (c.iterations == o.max_iterations) {
      c.failure = "Newton did not converge (residual " + std::to_string(r) + ")";
      return c;
    }
    if (!have_a) {
      if (!newtonMatrix(system, x, o.fd_step, &c, &a)) {
        c.failure = "the step map fails next to the iterate (no Jacobian)";
        return c;
      }
      have_a = true;
      fresh = true;
    }
    Section dx, xn, fn;
    if (!newtonStep(a, f, &dx)) {
      c.failure = "singular Jacobian";
      return c;
    }
    if (!backtrack(system, x, dx, r, &c, &xn, &fn)) {
      if (!fresh) {
        have_a = false;  // a stale Broyden matrix: recompute and retry
        continue;
      }
      c.failure = "Newton stalled (no decrease of the residual " + std::to_string(r) + ")";
      return c;
    }
    if (o.broyden) {
      broydenUpdate(xn - x, fn - f, &a);
      fresh = false;
    } else
      have_a = false;
    x = xn;
    f = fn;
  }
  describeLimitCycle(system, o, &c);
  return c;
}

LimitCycle findLimitCycle(GaitSystem& system, const LimitCycleOptions& o) {
  LimitCycle best;
  best.failure = "no seed tried";
  int evaluations = 0;
  std::string failures;
  for (double ratio : o.seed_omega_ratios) {
    for (double length : o.seed_step_lengths) {
      HybridState start;
      try {
        start = paperInitialState(system.model(), length, Leg::kInner, ratio);
      } catch (const std::exception&) {
        continue;
      }
      StepMapResult t = system.run(start, std::max(1, o.transient_steps));
      ++evaluations;
      if (t.ok && t.end.stance != Leg::kInner && system.mapSteps() == 2) {
        t = system.run(t.end, 1);
        ++evaluations;
      }
      if (!t.ok) {
        if (failures.size() < 400)
          failures += "seed " + std::to_string(length).substr(0, 4) + " m x " +
                      std::to_string(ratio).substr(0, 4) + ": " + eventName(t.failure) +
                      " in the transient; ";
        if (!o.search) break;
        continue;
      }
      LimitCycle c = solveLimitCycle(system, t.x, o);
      evaluations += c.map_evaluations;
      if (c.found) {
        c.map_evaluations = evaluations;
        return c;
      }
      if (failures.size() < 400)
        failures += "seed " + std::to_string(length).substr(0, 4) + " m x " +
                    std::to_string(ratio).substr(0, 4) + ": " + c.failure + "; ";
      if (!o.search) break;
    }
    if (!o.search) break;
  }
  best.failure = failures.empty() ? "no usable seed" : failures;
  best.map_evaluations = evaluations;
  return best;
}

}  // namespace analysis
}  // namespace walker_sim

#include "walker_analysis/continuation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "walker_analysis/report.h"

namespace walker_sim {
namespace analysis {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double between(double a, double b, double lambda) { return a + lambda * (b - a); }

ContinuationPoint pointOf(double lambda, const LimitCycle& cycle) {
  ContinuationPoint p;
  p.lambda = lambda;
  p.found = cycle.found;
  p.stable = cycle.found && cycle.stable;
  p.step_length_m = cycle.found ? cycle.step_length_m : kNaN;
  p.min_clearance_m = cycle.found ? cycle.min_clearance_m : kNaN;
  p.largest_multiplier = cycle.multipliers.empty() ? kNaN : std::abs(cycle.multipliers.front());
  return p;
}
}  // namespace

WalkerParameters interpolateParameters(const WalkerParameters& a, const WalkerParameters& b,
                                       double lambda) {
  // Every registry parameter of the walker that differs (each leg's own row; a value both share
  // stays bit for bit the target's).
  ModelValues from, to;
  from.parameters = a;
  to.parameters = b;
  ModelValues q = to;
  for (const ModelParameter& p : modelParameters()) {
    if (p.group == ParameterGroup::kController || p.group == ParameterGroup::kBothLegs) continue;
    const double va = p.get(from), vb = p.get(to);
    if (va != vb) p.set(&q, between(va, vb, lambda));
  }
  return q.parameters;
}

Continuation continueLimitCycle(const GaitModel& from, const GaitModel& to, int steps,
                                const LimitCycleOptions& o, double tol, int map_steps) {
  const WalkerParameters& a = from.parameters;
  const WalkerParameters& b = to.parameters;
  const double ka = from.control.gain_nm_per_rad, kb = to.control.gain_nm_per_rad;
  Continuation result;
  LimitCycle& c = result.cycle;
  {
    GaitSystem s0(interpolateParameters(a, b, 0.0), from.control, analysisSimulatorOptions(tol),
                  map_steps);
    c = findLimitCycle(s0, o);
  }
  double lambda = 0.0, dl = 1.0 / steps;
  result.path.push_back(pointOf(0.0, c));
  if (!c.found)
    result.end = "no gait at the start of the continuation: " + c.failure.substr(0, 200);
  while (c.found && lambda < 1.0 - 1e-12) {
    const double next = std::min(1.0, lambda + dl);
    walker_control::SelfExcitationConfig control = to.control;
    control.gain_nm_per_rad = ka + next * (kb - ka);
    GaitSystem sl(interpolateParameters(a, b, next), control, analysisSimulatorOptions(tol),
                  map_steps);
    LimitCycle cn = solveLimitCycle(sl, c.fixed_point, o);
    if (!cn.found) {
      if (dl > 1.0 / (16.0 * steps)) {
        dl *= 0.5;
        continue;
      }
      result.end = "the branch ends between lambda = " + formatNumber(lambda, 4) + " and " +
                   formatNumber(next, 4) + ": " + cn.failure.substr(0, 200);
      result.path.push_back(pointOf(next, cn));
      c = cn;
      break;
    }
    lambda = next;
    c = cn;
    result.path.push_back(pointOf(lambda, c));
  }
  return result;
}

}  // namespace analysis
}  // namespace walker_sim

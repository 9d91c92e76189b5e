#include "walker_sim/ros/limit_cycle.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace walker_sim {
LimitCycleResult findLimitCycle(const WalkerModel& model, const LimitCycleOptions& options) {
  LimitCycleResult result;
  SimulatorOptions sim_options = options.simulator;
  Simulator sim(model, sim_options);
  SelfExcitationTorque law(model, options.law);
  sim.setTorqueSource(&law);
  std::vector<StepRecord> steps;
  sim.onStep([&steps](const StepRecord& r) { steps.push_back(r); });
  sim.reset(paperInitialState(model, options.start_step_length_m, options.start_stance));

  auto change = [](const HybridState& a, const HybridState& b) {
    return std::max((a.theta_rad - b.theta_rad).cwiseAbs().maxCoeff(),
                    (a.omega_radps - b.omega_radps).cwiseAbs().maxCoeff());
  };
  for (int i = 0; i < options.max_steps; ++i) {
    if (sim.advanceSteps(1, 10.0) != 1 || sim.stopped()) {
      std::ostringstream s;
      s << "the walker stopped after " << steps.size()
        << " steps: " << (sim.stopped() ? eventName(sim.stopReason()) : "no heel strike");
      result.message = s.str();
      result.steps = static_cast<int>(steps.size());
      return result;
    }
    const std::size_t n = steps.size();
    if (n < 3) continue;
    result.residual = change(steps[n - 1].end_state, steps[n - 3].end_state);
    if (result.residual < options.tolerance) {
      result.converged = true;
      break;
    }
  }
  const std::size_t n = steps.size();
  result.steps = static_cast<int>(n);
  if (!result.converged) {
    std::ostringstream s;
    s << "no convergence within " << options.max_steps << " steps (last change " << result.residual
      << ")";
    result.message = s.str();
    return result;
  }
  for (std::size_t i = n - 2; i < n; ++i) {
    const StepRecord& r = steps[i];
    result.step[index(r.stance)] = r;
    // The state after this step's heel strike: the other leg stands.
    result.start_state[index(r.end_state.stance)] = r.end_state;
  }
  result.period_s = steps[n - 1].duration_s + steps[n - 2].duration_s;
  result.mean_step_length_m = 0.5 * (steps[n - 1].length_m + steps[n - 2].length_m);
  result.mean_velocity_mps = 2.0 * result.mean_step_length_m / result.period_s;
  std::ostringstream s;
  s << "limit cycle after " << n << " steps: period " << result.period_s << " s, step length "
    << result.mean_step_length_m << " m";
  result.message = s.str();
  return result;
}

}  // namespace walker_sim

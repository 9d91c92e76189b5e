// The gait's limit cycle found by simulation with the core (until the two-step return map
// converges), for MODE_LIMIT_CYCLE resets and as the tests' reference. ROS-free. (An analysis
// library with a proper fixed-point solver may replace this; the interface is what the node and
// the tests need.)
#pragma once

#include <walker_control/self_excitation_law.h>

#include <string>
#include <vector>

#include "walker_sim/simulator.h"

namespace walker_sim {
struct LimitCycleOptions {
  walker_control::SelfExcitationConfig law;  // the law on the true phase (SelfExcitationTorque)
  double start_step_length_m = 0.22;
  Leg start_stance = Leg::kInner;
  SimulatorOptions simulator;  // default: adaptive, tolerance 1e-10
  int max_steps = 400;
  double tolerance = 1e-9;  // max |change| of theta (rad) and omega (rad/s) over one period
};

struct LimitCycleResult {
  bool converged = false;
  std::string message;    // why not, or a summary
  int steps = 0;          // heel strikes simulated
  double residual = 0.0;  // the last return map change
  // Post-heel-strike states on the cycle: index(Leg) = the stance leg after the heel strike.
  HybridState start_state[2];
  StepRecord step[2];     // the two steps of one period, by their stance leg
  double period_s = 0.0;  // two steps
  double mean_step_length_m = 0.0;
  double mean_velocity_mps = 0.0;
};

LimitCycleResult findLimitCycle(const WalkerModel& model, const LimitCycleOptions& options);

}  // namespace walker_sim

// Natural-parameter continuation of a limit cycle from a model that has one to another model:
// the knee offsets, knee damping, slope, restitution and gain move linearly with lambda in
// [0, 1]; each step solves from the previous fixed point, and a failed step is halved (down to a
// sixteenth of the first) before the branch is declared ended.
#pragma once

#include <string>
#include <vector>

#include "walker_analysis/model_options.h"
#include "walker_sim/gait/gait.h"

namespace walker_sim {
namespace analysis {
struct ContinuationPoint {
  double lambda = 0.0;
  bool found = false;
  bool stable = false;
  double step_length_m = 0.0;       // NaN when not found
  double min_clearance_m = 0.0;     // NaN when not found
  double largest_multiplier = 0.0;  // |largest Floquet multiplier|, NaN when there is none
};

struct Continuation {
  LimitCycle cycle;                     // at lambda = 1, or the last one tried
  std::vector<ContinuationPoint> path;  // lambda = 0 first
  std::string end;                      // empty when the branch reached lambda = 1
};

// The parameters at lambda between from (0) and to (1): every registry parameter of the walker
// (model_registry.h) where the two differ; everything else is to's.
WalkerParameters interpolateParameters(const WalkerParameters& from, const WalkerParameters& to,
                                       double lambda);

// Continues from `from` (where findLimitCycle looks for the start gait) to `to` in `steps` equal
// steps of lambda, with the analysis integrator at `tolerance`.
Continuation continueLimitCycle(const GaitModel& from, const GaitModel& to, int steps,
                                const LimitCycleOptions& options, double tolerance, int map_steps);

}  // namespace analysis
}  // namespace walker_sim

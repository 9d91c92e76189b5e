// Statistics over the results of the studies: where a sweep is stable and where its gait
// changes kind, the periods and step lengths of a walk, how many distinct step lengths an orbit
// shows.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "walker_analysis/studies.h"

namespace walker_sim {
namespace analysis {
// What a sweep point's gait is: "no fixed point", "stable" or the stability's name.
std::string gaitState(const LimitCycle& cycle);
// Stable: found, with multipliers, stable.
bool stableGait(const LimitCycle& cycle);

struct StateTransition {
  double before = 0.0, after = 0.0;  // the grid values on either side
  std::string from, to;              // gaitState() there
};

struct StabilityChanges {
  // [first, last] grid value of each run of consecutive stable points, in grid order.
  std::vector<std::pair<double, double>> stable_intervals;
  std::vector<StateTransition> transitions;  // between consecutive points of different state
};
StabilityChanges stabilityChanges(const std::vector<SweepPoint>& points);

struct StepStatistics {
  size_t steps = 0;
  size_t pairs = 0;  // periods: consecutive pairs of steps (one per leg)
  // NaN when there is no pair (periods) or no step (the rest).
  double period_mean_s = kNotANumber, period_min_s = kNotANumber, period_max_s = kNotANumber;
  double length_mean_m = kNotANumber, length_min_m = kNotANumber, length_max_m = kNotANumber;
  double duration_mean_s = kNotANumber;  // of a step (a period of an odd count: twice this)
  double velocity_mps = kNotANumber;     // total length over total duration
  double power_paper_w = kNotANumber;    // total input energy (the paper's) over total duration
};
// Of a walk's steps (the session's, a study's, a bag's, Section 5's): the one implementation.
StepStatistics stepStatistics(const std::vector<StepRecord>& steps);

// How many values differ from every one before them by at least `tolerance` (1: period 1, ...).
size_t distinctValues(const std::vector<double>& values, double tolerance);

}  // namespace analysis
}  // namespace walker_sim

#include "walker_analysis/gait_statistics.h"

#include <algorithm>
#include <cmath>

namespace walker_sim {
namespace analysis {
bool stableGait(const LimitCycle& c) { return c.found && c.has_multipliers && c.stable; }

std::string gaitState(const LimitCycle& c) {
  return !c.found ? "no fixed point" : (stableGait(c) ? "stable" : stabilityName(c.stability));
}

StabilityChanges stabilityChanges(const std::vector<SweepPoint>& points) {
  StabilityChanges out;
  bool in_stable = false;
  double interval_start = 0.0, last_stable = 0.0;
  std::string previous_state;
  double previous_value = 0.0;
  for (const SweepPoint& pt : points) {
    const bool stable = stableGait(pt.gait);
    const std::string state = gaitState(pt.gait);
    if (!previous_state.empty() && state != previous_state)
      out.transitions.push_back({previous_value, pt.value, previous_state, state});
    previous_state = state;
    previous_value = pt.value;
    if (stable && !in_stable) {
      in_stable = true;
      interval_start = pt.value;
    }
    if (stable) last_stable = pt.value;
    if (!stable && in_stable) {
      in_stable = false;
      out.stable_intervals.emplace_back(interval_start, last_stable);
    }
  }
  if (in_stable) out.stable_intervals.emplace_back(interval_start, last_stable);
  return out;
}

StepStatistics stepStatistics(const std::vector<StepRecord>& records) {
  StepStatistics s;
  double pmin = 1e9, pmax = -1e9, psum = 0.0, lmin = 1e9, lmax = -1e9, lsum = 0.0, tt = 0.0,
         e = 0.0;
  for (size_t i = 0; i + 1 < records.size(); i += 2) {
    const double period = records[i].duration_s + records[i + 1].duration_s;
    pmin = std::min(pmin, period);
    pmax = std::max(pmax, period);
    psum += period;
  }
  for (const StepRecord& r : records) {
    lmin = std::min(lmin, r.length_m);
    lmax = std::max(lmax, r.length_m);
    lsum += r.length_m;
    tt += r.duration_s;
    e += r.input_energy_paper_j;
  }
  s.steps = records.size();
  s.pairs = records.size() / 2;
  if (s.pairs) {
    s.period_mean_s = psum / s.pairs;
    s.period_min_s = pmin;
    s.period_max_s = pmax;
  }
  if (!records.empty()) {
    s.length_mean_m = lsum / records.size();
    s.duration_mean_s = tt / records.size();
    s.length_min_m = lmin;
    s.length_max_m = lmax;
  }
  if (tt > 0) {
    s.velocity_mps = lsum / tt;
    s.power_paper_w = e / tt;
  }
  return s;
}

size_t distinctValues(const std::vector<double>& values, double tolerance) {
  std::vector<double> distinct;
  for (double l : values) {
    bool seen = false;
    for (double d : distinct) seen = seen || std::abs(d - l) < tolerance;
    if (!seen) distinct.push_back(l);
  }
  return distinct.size();
}

}  // namespace analysis
}  // namespace walker_sim

// The analysis library's statistics over study results (stable intervals and transitions of a
// sweep, the periods and step lengths of a walk, distinct step lengths) and the continuation of
// a limit cycle between two models.
#include <gtest/gtest.h>

#include <cmath>

#include "walker_analysis/continuation.h"
#include "walker_analysis/gait_statistics.h"

using namespace walker_sim;
using namespace walker_sim::analysis;

namespace {
SweepPoint point(double value, bool found, bool stable, Stability stability = Stability::kStable) {
  SweepPoint p;
  p.value = value;
  p.gait.found = found;
  p.gait.has_multipliers = found;
  p.gait.stable = stable;
  p.gait.stability = stability;
  return p;
}

StepRecord step(double duration_s, double length_m, double energy_j) {
  StepRecord r;
  r.duration_s = duration_s;
  r.length_m = length_m;
  r.input_energy_paper_j = energy_j;
  return r;
}
}  // namespace

TEST(GaitStatistics, StableIntervalsAndTransitionsOfASweep) {
  const std::vector<SweepPoint> points{
      point(1, false, false), point(2, true, true),
      point(3, true, true),   point(4, true, false, Stability::kFlip),
      point(5, true, true),
  };
  const StabilityChanges c = stabilityChanges(points);
  ASSERT_EQ(c.stable_intervals.size(), 2u);
  EXPECT_EQ(c.stable_intervals[0], std::make_pair(2.0, 3.0));
  EXPECT_EQ(c.stable_intervals[1], std::make_pair(5.0, 5.0));  // open at the end: closed there
  ASSERT_EQ(c.transitions.size(), 3u);
  EXPECT_EQ(c.transitions[0].before, 1.0);
  EXPECT_EQ(c.transitions[0].after, 2.0);
  EXPECT_EQ(c.transitions[0].from, "no fixed point");
  EXPECT_EQ(c.transitions[0].to, "stable");
  EXPECT_EQ(c.transitions[1].to, stabilityName(Stability::kFlip));
  EXPECT_EQ(c.transitions[2].from, stabilityName(Stability::kFlip));
  EXPECT_EQ(c.transitions[2].to, "stable");
  // Found without multipliers is not stable.
  SweepPoint unknown = point(6, true, true);
  unknown.gait.has_multipliers = false;
  EXPECT_FALSE(stableGait(unknown.gait));
  EXPECT_TRUE(stabilityChanges({}).stable_intervals.empty());
}

TEST(GaitStatistics, StepStatisticsPairStepsIntoPeriods) {
  const StepStatistics s =
      stepStatistics({step(0.5, 0.2, 1.0), step(0.7, 0.3, 2.0), step(0.4, 0.1, 1.0)});
  EXPECT_EQ(s.steps, 3u);
  EXPECT_EQ(s.pairs, 1u);  // the third step has no partner
  EXPECT_DOUBLE_EQ(s.period_mean_s, 1.2);
  EXPECT_DOUBLE_EQ(s.period_min_s, 1.2);
  EXPECT_DOUBLE_EQ(s.period_max_s, 1.2);
  EXPECT_DOUBLE_EQ(s.length_mean_m, 0.2);
  EXPECT_DOUBLE_EQ(s.length_min_m, 0.1);
  EXPECT_DOUBLE_EQ(s.length_max_m, 0.3);
  EXPECT_DOUBLE_EQ(s.velocity_mps, 0.6 / 1.6);
  EXPECT_DOUBLE_EQ(s.power_paper_w, 4.0 / 1.6);
  const StepStatistics one = stepStatistics({step(0.5, 0.2, 1.0)});
  EXPECT_TRUE(std::isnan(one.period_mean_s));
  EXPECT_TRUE(std::isnan(one.period_min_s));
  EXPECT_DOUBLE_EQ(one.length_mean_m, 0.2);
  const StepStatistics none = stepStatistics({});
  EXPECT_TRUE(std::isnan(none.length_mean_m));
  EXPECT_TRUE(std::isnan(none.velocity_mps));
  EXPECT_TRUE(std::isnan(none.power_paper_w));
}

TEST(GaitStatistics, DistinctValuesWithinATolerance) {
  EXPECT_EQ(distinctValues({}, 1e-4), 0u);
  EXPECT_EQ(distinctValues({0.2, 0.20005, 0.2}, 1e-4), 1u);            // period 1
  EXPECT_EQ(distinctValues({0.2, 0.25, 0.20001, 0.24999}, 1e-4), 2u);  // period 2
  EXPECT_EQ(distinctValues({0.1, 0.2, 0.3}, 1e-4), 3u);
}

TEST(Continuation, InterpolatesOnlyTheContinuedParameters) {
  WalkerParameters a = buildModel(ModelSpec()).parameters;
  WalkerParameters b = a;
  b.slope_rad = 0.02;
  b.heel_strike_velocity_factor = 0.9;
  for (int leg = 0; leg < 2; ++leg) {
    b.legs[leg].knee_offset_rad = 0.04;
    b.legs[leg].knee_damping_nms = 0.25;
  }
  a.gravity_mps2 = 1.0;  // not continued: the target's value
  const WalkerParameters q = interpolateParameters(a, b, 0.25);
  EXPECT_DOUBLE_EQ(q.slope_rad, a.slope_rad + 0.25 * (0.02 - a.slope_rad));
  EXPECT_DOUBLE_EQ(q.heel_strike_velocity_factor,
                   a.heel_strike_velocity_factor + 0.25 * (0.9 - a.heel_strike_velocity_factor));
  EXPECT_DOUBLE_EQ(q.legs[1].knee_offset_rad,
                   a.legs[1].knee_offset_rad + 0.25 * (0.04 - a.legs[1].knee_offset_rad));
  EXPECT_DOUBLE_EQ(q.legs[0].knee_damping_nms,
                   a.legs[0].knee_damping_nms + 0.25 * (0.25 - a.legs[0].knee_damping_nms));
  EXPECT_EQ(q.gravity_mps2, b.gravity_mps2);
}

TEST(Continuation, ReachesTheTargetGaitFromAnotherGain) {
  ModelSpec from_spec, to_spec;
  from_spec.set("k", 6.0);
  to_spec.set("k", 6.4);
  const GaitModel from = buildModel(from_spec), to = buildModel(to_spec);
  const Continuation c = continueLimitCycle(from, to, 2, LimitCycleOptions(), 1e-10, 0);
  ASSERT_TRUE(c.cycle.found) << c.end;
  EXPECT_TRUE(c.end.empty());
  ASSERT_EQ(c.path.size(), 3u);
  EXPECT_EQ(c.path.front().lambda, 0.0);
  EXPECT_DOUBLE_EQ(c.path[1].lambda, 0.5);
  EXPECT_EQ(c.path.back().lambda, 1.0);
  for (const ContinuationPoint& p : c.path) EXPECT_TRUE(p.found && p.stable) << p.lambda;
  // The same gait as solving the target model directly.
  GaitSystem direct(to.parameters, to.control);
  const LimitCycle d = findLimitCycle(direct, LimitCycleOptions());
  ASSERT_TRUE(d.found);
  EXPECT_NEAR(c.cycle.step_length_m, d.step_length_m, 1e-6);
  EXPECT_NEAR(c.path.back().step_length_m, d.step_length_m, 1e-6);
}

TEST(Continuation, ReportsAStartWithoutAGait) {
  ModelSpec from_spec;
  from_spec.set("k", 0.5);  // too weak to walk
  const GaitModel from = buildModel(from_spec), to = buildModel(ModelSpec());
  LimitCycleOptions o;
  o.search = false;
  const Continuation c = continueLimitCycle(from, to, 4, o, 1e-10, 0);
  EXPECT_FALSE(c.cycle.found);
  ASSERT_EQ(c.path.size(), 1u);
  EXPECT_EQ(c.end.rfind("no gait at the start of the continuation: ", 0), 0u) << c.end;
}

// The step map, its fixed point and its multipliers; the parameter studies built on them.
#include <gtest/gtest.h>

#include <cmath>

#include "walker_analysis/model_options.h"
#include "walker_analysis/studies.h"
#include "walker_sim/constants.h"
#include "walker_sim/gait/gait.h"

using namespace walker_sim;
using namespace walker_sim::analysis;

namespace {
walker_control::SelfExcitationConfig control(double k) {
  walker_control::SelfExcitationConfig c;
  c.gain_nm_per_rad = k;
  c.theta3_source = walker_control::Theta3Source::kGroundTruth;
  return c;
}

double maxDifference(const std::vector<std::complex<double>>& a,
                     const std::vector<std::complex<double>>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}
}  // namespace

TEST(StepMap, SectionStateHasTheSwingFootOnTheFloorBehind) {
  GaitSystem system(WalkerParameters::paperUniform(), control(6.0));
  for (double offset_deg : {0.0, 2.0}) {
    WalkerParameters p = WalkerParameters::paperUniform();
    for (auto& leg : p.legs) leg.knee_offset_rad = offset_deg * kRadPerDeg;
    GaitSystem s(p, control(6.0));
    const HybridState h = s.stateFromSection(Section(3.0, 0.8, 0.3, 1.0));
    EXPECT_NEAR(s.model().swingTipPosition(h.stance, h.theta_rad).y(), 0.0, 1e-13);
    EXPECT_GT(s.model().swingTipPosition(h.stance, h.theta_rad).x(), 0.0);
    EXPECT_NEAR(h.theta_rad[2] - h.theta_rad[1], -offset_deg * kRadPerDeg, 1e-15);
  }
  EXPECT_TRUE(system.symmetric());
  EXPECT_EQ(system.mapSteps(), 1);
}

TEST(LimitCycle, UniformModelAtK6) {
  GaitSystem system(WalkerParameters::paperUniform(), control(6.0));
  const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
  ASSERT_TRUE(c.found) << c.failure;
  EXPECT_LT(c.residual, 1e-9);
  EXPECT_TRUE(c.stable);
  // The measured facts of the core (brief): step 0.655 s, period 1.31 s, step length ~0.153 m.
  EXPECT_NEAR(c.period_s, 1.31, 0.005);
  EXPECT_NEAR(c.step_length_m, 0.153, 0.002);
  EXPECT_NEAR(c.velocity_mps, c.step_length_m / (0.5 * c.period_s), 1e-12);
  // The section's map has a 3-dimensional image: one multiplier vanishes.
  ASSERT_EQ(c.multipliers.size(), 4u);
  EXPECT_LT(std::abs(c.multipliers.back()), 1e-6);
  EXPECT_LT(std::abs(c.multipliers.front()), 1.0);
}

TEST(LimitCycle, FixedPointResimulatedFiftyStepsStaysOnIt) {
  GaitSystem system(WalkerParameters::paperUniform(), control(6.0));
  const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
  ASSERT_TRUE(c.found);
  std::vector<StepRecord> steps;
  Simulator& sim = system.simulator();
  sim.onStep([&](const StepRecord& s) { steps.push_back(s); });
  sim.reset(c.start);
  ASSERT_EQ(sim.advanceSteps(50), 50);
  sim.onStep(nullptr);
  ASSERT_EQ(steps.size(), 50u);
  for (const StepRecord& s : steps) {
    const Section x = GaitSystem::sectionOf(s.end_state);
    ASSERT_LT((x - c.fixed_point).lpNorm<Eigen::Infinity>(), 1e-7) << "step " << s.step_index;
    ASSERT_NEAR(s.duration_s, c.steps.front().duration_s, 1e-8);
    ASSERT_NEAR(s.length_m, c.step_length_m, 1e-8);
  }
}

TEST(LimitCycle, MultipliersByTwoMethodsAgree) {
  // Stable (k = 6), near the flip (k = 7), past it (k = 7.5), and a two-step map.
  for (double k : {6.0, 7.0, 7.5}) {
    GaitSystem system(WalkerParameters::paperUniform(), control(k));
    const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
    ASSERT_TRUE(c.found) << "k = " << k;
    const VariationalResult v = variationalJacobian(system, c.fixed_point);
    ASSERT_TRUE(v.ok) << v.failure;
    EXPECT_LT((v.jacobian - c.jacobian).cwiseAbs().maxCoeff(),
              1e-4 * (1.0 + c.jacobian.cwiseAbs().maxCoeff()))
        << "k = " << k;
    EXPECT_LT(maxDifference(multipliersOf(v.jacobian), c.multipliers), 1e-5) << "k = " << k;
    // The variational orbit is the simulator's: same impacts, back on the fixed point.
    EXPECT_NEAR(v.knee_strike_times_s[0], c.steps[0].knee_strike_time_s, 1e-8);
    EXPECT_NEAR(v.heel_strike_times_s[0], c.steps[0].duration_s, 1e-8);
    EXPECT_LT((v.x_end - c.fixed_point).lpNorm<Eigen::Infinity>(), 1e-8);
  }
  GaitSystem two(WalkerParameters::paperUniform(), control(6.0), analysisSimulatorOptions(), 2);
  const LimitCycle c2 = findLimitCycle(two, LimitCycleOptions());
  ASSERT_TRUE(c2.found);
  const VariationalResult v2 = variationalJacobian(two, c2.fixed_point);
  ASSERT_TRUE(v2.ok);
  EXPECT_LT(maxDifference(multipliersOf(v2.jacobian), c2.multipliers), 1e-5);
  // Two steps of a symmetric walker: the multipliers are the squares of one step's.
  GaitSystem one(WalkerParameters::paperUniform(), control(6.0));
  const LimitCycle c1 = findLimitCycle(one, LimitCycleOptions());
  for (size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(std::abs(c2.multipliers[i]), std::norm(c1.multipliers[i]), 1e-5);
}

TEST(LimitCycle, FlipAboveSevenAndStableBelow) {
  GaitSystem system(WalkerParameters::paperUniform(), control(7.5));
  const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
  ASSERT_TRUE(c.found);
  EXPECT_FALSE(c.stable);
  EXPECT_EQ(c.stability, Stability::kFlip);
  EXPECT_LT(c.multipliers.front().real(), -1.0);
  // Simulated: the walker leaves the period-1 gait for alternating steps (the brief's period 2).
  std::vector<StepRecord> steps;
  Simulator& sim = system.simulator();
  sim.onStep([&](const StepRecord& s) { steps.push_back(s); });
  HybridState start = c.start;
  start.omega_radps[0] += 1e-4;
  sim.reset(start);
  sim.advanceSteps(200);
  sim.onStep(nullptr);
  ASSERT_EQ(steps.size(), 200u);
  const double a = steps[198].length_m, b = steps[199].length_m;
  EXPECT_GT(std::abs(a - b), 1e-3);
  EXPECT_NEAR(steps[197].length_m, b, 1e-5);
}

TEST(GainRange, StableRangeBracketsWalkingAndFailing) {
  SweepOptions o;
  o.parameter = SweepParameter::kGain;
  o.from = 2.0;
  o.to = 8.0;
  o.step = 0.5;
  o.threads = 2;
  GaitModel base;
  base.parameters = WalkerParameters::paperUniform();
  base.control = control(6.0);
  const std::vector<SweepPoint> points = runSweep(base, o);
  double low = 1e9, high = -1e9;
  for (const SweepPoint& p : points)
    if (p.gait.found && p.gait.stable) {
      low = std::min(low, p.value);
      high = std::max(high, p.value);
    }
  ASSERT_LT(low, high);
  // Inside the range: the walker really walks and comes back to the gait after a push.
  for (double k : {low, 0.5 * (low + high), high}) {
    GaitSystem system(base.parameters, control(k));
    const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
    ASSERT_TRUE(c.found);
    HybridState start = c.start;
    start.omega_radps[0] += 1e-4;
    const double initial = 1e-4;
    const StepMapResult r = system.run(start, 400);
    ASSERT_TRUE(r.ok) << "k = " << k << ": " << eventName(r.failure);
    EXPECT_LT((r.x - c.fixed_point).lpNorm<Eigen::Infinity>(), 0.1 * initial) << "k = " << k;
  }
  // Below: no gait; a walker started on the last stable gait does not keep walking: its steps
  // shrink geometrically towards standing still (or it falls).
  {
    GaitSystem at_low(base.parameters, control(low));
    const LimitCycle c = findLimitCycle(at_low, LimitCycleOptions());
    GaitSystem below(base.parameters, control(low - 0.5));
    EXPECT_FALSE(findLimitCycle(below, LimitCycleOptions()).found);
    const StepMapResult r = below.run(c.start, 300);
    EXPECT_TRUE(!r.ok || r.steps.back().length_m < 0.2 * c.step_length_m)
        << "k = " << low - 0.5 << " walked " << r.steps_done << " steps, last length "
        << r.steps.back().length_m;
  }
  // Just above: the period-1 gait is unstable; started on it, the walker leaves it.
  {
    GaitSystem above(base.parameters, control(high + 0.5));
    const LimitCycle c = findLimitCycle(above, LimitCycleOptions());
    ASSERT_TRUE(c.found);
    EXPECT_FALSE(c.stable);
    HybridState start = c.start;
    start.omega_radps[0] += 1e-5;
    const StepMapResult r = above.run(start, 100);
    EXPECT_TRUE(!r.ok || (r.x - c.fixed_point).lpNorm<Eigen::Infinity>() > 1e-3);
  }
}

TEST(GainRange, BisectedBoundariesAndHowStabilityIsLost) {
  GaitSystem system(WalkerParameters::paperUniform(), control(6.0));
  const GainRange g =
      stableGainRange(system, 6.0, nullptr, GainRangeOptions(), LimitCycleOptions());
  ASSERT_TRUE(g.found) << g.failure;
  EXPECT_LT(g.upper.k_beyond - g.upper.k_stable, 0.011);
  EXPECT_GT(g.upper.k_beyond, g.upper.k_stable);
  EXPECT_NEAR(g.upper.multiplier_real, -1.0, 0.05);  // a flip: period doubling
  EXPECT_NE(g.upper.how.find("flip"), std::string::npos);
  EXPECT_LT(g.lower.k_stable, 4.8);  // our model walks below the paper's 4.8 (docs/reproduction.md)
  EXPECT_NEAR(g.optimum, 0.5 * (g.low + g.high), 1e-12);
}

TEST(Sweep, ShardsConcatenateToTheWholeSweep) {
  GaitModel base;
  base.parameters = WalkerParameters::paperUniform();
  base.control = control(6.0);
  SweepOptions o;
  o.parameter = SweepParameter::kGain;
  o.from = 5.0;
  o.to = 6.5;
  o.step = 0.25;
  o.threads = 1;
  const std::vector<SweepPoint> whole = runSweep(base, o);
  std::vector<SweepPoint> parts;
  for (size_t i = 0; i < 3; ++i) {
    o.shard.index = i;
    o.shard.count = 3;
    o.threads = 2;
    const std::vector<SweepPoint> part = runSweep(base, o);
    parts.insert(parts.end(), part.begin(), part.end());
  }
  ASSERT_EQ(parts.size(), whole.size());
  for (size_t i = 0; i < whole.size(); ++i) {
    EXPECT_EQ(parts[i].index, whole[i].index);
    EXPECT_DOUBLE_EQ(parts[i].value, whole[i].value);
    ASSERT_TRUE(parts[i].gait.found && whole[i].gait.found);
    EXPECT_LT((parts[i].gait.fixed_point - whole[i].gait.fixed_point).lpNorm<Eigen::Infinity>(),
              1e-8);
  }
}

TEST(Sweep, LinkParametersKeepTheLegMassAndLength) {
  WalkerParameters p = WalkerParameters::paperUniform();
  setShankLengthRatio(&p, 0.6);
  EXPECT_NEAR(p.legs[0].length_m(), 0.8, 1e-12);
  EXPECT_NEAR(p.legs[0].shank.length_m, 0.48, 1e-12);
  setShankMassRatio(&p, 0.25);
  EXPECT_NEAR(p.legs[1].mass_kg(), 4.0, 1e-12);
  EXPECT_NEAR(p.legs[1].shank.mass_kg, 1.0, 1e-12);
  setLegLength(&p, 1.2, MassScaling::kSquare);
  EXPECT_NEAR(p.legs[0].thigh.mass_kg, 2.0 * 1.5 * 1.5, 1e-12);
  EXPECT_NEAR(p.legs[0].shank.inertia_kgm2, 4.5 * 0.36 / 12.0, 1e-12);
}

TEST(Basin, TheFixedPointIsInItsBasinAndFarStartsFall) {
  GaitModel base;
  base.parameters = WalkerParameters::paperUniform();
  base.control = control(6.0);
  BasinOptions o;
  o.length_from = 0.2;
  o.length_to = 0.24;
  o.length_count = 3;
  o.rate_from = 0.5;
  o.rate_to = 3.0;
  o.rate_count = 3;
  o.threads = 2;
  const BasinResult b = runBasin(base, o);
  ASSERT_TRUE(b.gait.found);
  ASSERT_EQ(b.cells.size(), 9u);
  GaitSystem system(base.parameters, base.control);
  const BasinCell on = classifyStart(system, b.gait.start, {b.gait.fixed_point}, 10, 1e-3);
  EXPECT_TRUE(on.converged);
  EXPECT_EQ(on.steps, 1);
  // The paper's start at 0.22 m reaches the gait (the brief's measured fact).
  const BasinCell paper = classifyStart(system, paperInitialState(system.model(), 0.22),
                                        {b.gait.fixed_point}, 80, 1e-3);
  EXPECT_TRUE(paper.converged) << paper.outcome;
  // A support leg that starts almost at rest falls back.
  HybridState slow = paperInitialState(system.model(), 0.22);
  slow.omega_radps[0] = 0.05;
  const BasinCell fell = classifyStart(system, slow, {b.gait.fixed_point}, 80, 1e-3);
  EXPECT_FALSE(fell.converged);
}

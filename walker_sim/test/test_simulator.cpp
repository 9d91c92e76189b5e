// The simulator's bookkeeping: step records, samples, resets, and the uniform model's gait.
#include <gtest/gtest.h>

#include <cstdlib>

#include "test_support.h"

namespace walker_sim::test {
TEST(Simulator, UniformModelWalksAtK6) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  Simulator sim(model);
  sim.setTorqueSource(&law);
  std::vector<StepRecord> steps;
  sim.onStep([&](const StepRecord& r) { steps.push_back(r); });
  sim.reset(paperInitialState(model, 0.22));
  ASSERT_EQ(sim.advanceSteps(40), 40) << eventName(sim.stopReason());
  const StepRecord& a = steps[38];
  const StepRecord& b = steps[39];
  // Converged: consecutive steps agree.
  EXPECT_NEAR(a.duration_s, b.duration_s, 1e-6);
  EXPECT_NEAR(a.length_m, b.length_m, 1e-6);
  EXPECT_GT(b.length_m, 0.1);
  EXPECT_LT(b.length_m, 0.25);
  EXPECT_GT(b.duration_s, 0.5);
  EXPECT_LT(b.duration_s, 0.8);
  EXPECT_NEAR(b.mean_velocity_mps, b.length_m / b.duration_s, 1e-12);
  EXPECT_GT(b.input_energy_paper_j, 0.0);
  EXPECT_GT(b.min_clearance_m, 0.0);
  EXPECT_GT(b.knee_strike_time_s, 0.0);
  EXPECT_LT(b.knee_strike_time_s, b.duration_s);
  EXPECT_GT(b.knee_strike_energy_lost_j, 0.0);
  EXPECT_GT(b.heel_strike_energy_lost_j, 0.0);
  // Energy balance over a converged step: input work = losses at the impacts + damping.
  EXPECT_GT(b.work_mechanical_j, b.knee_strike_energy_lost_j + b.heel_strike_energy_lost_j - 1e-9);
  EXPECT_NE(a.stance, b.stance);
  EXPECT_NEAR(b.end_state.stance_foot_m - b.start_state.stance_foot_m, b.length_m, 1e-12);
}

TEST(Simulator, SamplesArriveAtTheirPeriodAcrossEvents) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  Simulator sim(model);
  sim.setTorqueSource(&law);
  std::vector<double> times;
  sim.onSample(0.001,
               [&](const HybridState& s, const SampleExtras&) { times.push_back(s.time_s); });
  sim.reset(paperInitialState(model, 0.22));
  sim.advanceTo(2.0);
  ASSERT_EQ(times.size(), 2001u);
  for (size_t i = 0; i < times.size(); ++i)
    EXPECT_NEAR(times[i], 0.001 * static_cast<double>(i), 1e-9);
}

TEST(Simulator, AdvanceToIsResumable) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  SimulatorOptions options;
  options.integrator.kind = IntegratorKind::kFixedStep;
  Simulator whole(model, options), pieces(model, options);
  whole.setTorqueSource(&law);
  pieces.setTorqueSource(&law);
  whole.reset(paperInitialState(model, 0.22));
  pieces.reset(paperInitialState(model, 0.22));
  whole.advanceTo(3.0);
  for (int i = 1; i <= 3000; ++i) pieces.advanceTo(0.001 * i);
  EXPECT_EQ(whole.state().step_index, pieces.state().step_index);
  EXPECT_NEAR((whole.state().theta_rad - pieces.state().theta_rad).norm(), 0.0, 1e-9);
}

// A run depends on its start alone: the same start in a simulator that ran before (a basin
// worker's, a sweep's) gives the same run, bit for bit, as in a new one. (The sine and
// cosine cache's reference used to survive a reset: a basin cell could flip between runs with
// --threads 2.)
TEST(Simulator, ARunDependsOnItsStartAloneNotOnTheRunBefore) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  Simulator fresh(model), reused(model);
  fresh.setTorqueSource(&law);
  reused.setTorqueSource(&law);
  const HybridState start = paperInitialState(model, 0.22);
  // First a run from a start a few mrad away: the cache's reference (that start's angles) would
  // be near this start, so its series, not sincos, would give this start's sines.
  reused.reset(paperInitialState(model, 0.23));
  reused.advanceTo(0.01);
  fresh.reset(start);
  reused.reset(start);
  fresh.advanceTo(2.5);
  reused.advanceTo(2.5);
  EXPECT_EQ(fresh.state().step_index, reused.state().step_index);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(fresh.state().theta_rad[i], reused.state().theta_rad[i]) << i;
    EXPECT_EQ(fresh.state().omega_radps[i], reused.state().omega_radps[i]) << i;
  }
  EXPECT_EQ(fresh.state().time_s, reused.state().time_s);
}

TEST(Simulator, RejectsBadResetsAndOptions) {
  const WalkerModel model(uniformParameters());
  Simulator sim(model);
  HybridState s = paperInitialState(model, 0.2);
  s.omega_radps[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sim.reset(s), std::invalid_argument);
  s = paperInitialState(model, 0.2);
  s.theta_rad[2] = s.theta_rad[1] - 0.1;  // knee bent past its stopper
  EXPECT_THROW(sim.reset(s), std::invalid_argument);
  SimulatorOptions bad;
  bad.integrator.fixed_step_s = 0.0;
  EXPECT_THROW(Simulator(model, bad), std::invalid_argument);
  WalkerParameters p = uniformParameters();
  p.leg(Leg::kOuter).shank.mass_kg = -1.0;
  try {
    WalkerModel m(p);
    FAIL() << "negative mass accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outer_leg.shank.mass_kg"), std::string::npos) << e.what();
  }
}

TEST(Simulator, PaperInitialStatePutsTheSwingFootOnTheFloor) {
  for (const WalkerParameters& p : {uniformParameters(), robotParameters()}) {
    const WalkerModel model(p);
    for (Leg stance : {Leg::kInner, Leg::kOuter}) {
      const HybridState s = paperInitialState(model, 0.18, stance);
      EXPECT_NEAR(model.swingTipPosition(stance, s.theta_rad).y(), 0.0, 1e-12);
      EXPECT_NEAR(model.swingTipPosition(stance, s.theta_rad).x(), 0.18, 1e-9);
      const double off = p.leg(stance).knee_offset_rad;
      const double chord = std::sqrt(0.32 + 0.32 * std::cos(off));
      EXPECT_NEAR(s.omega_radps[0], 7.53 * std::asin(0.09 / chord), 1e-12);
    }
  }
}

// The Simulator checks every state it accepts: a swing leg flung by a huge hip torque leaves the
// integrable rates and stops the walker with kIntegrationFailed, the state where it failed and
// the reason kept, the event reported once.
TEST(Simulator, AStateBeyondTheIntegrableLimitsStopsTheWalker) {
  const WalkerModel model(uniformParameters());
  HeldTorque torque;
  torque.set(1000.0);
  Simulator sim(model);
  sim.setTorqueSource(&torque);
  int failures = 0;
  sim.onEvent([&](const GaitEventRecord& e) {
    if (e.type == EventType::kIntegrationFailed) ++failures;
  });
  sim.reset(paperInitialState(model, 0.22));
  sim.advanceTo(1.0);
  ASSERT_TRUE(sim.stopped());
  EXPECT_EQ(sim.stopReason(), EventType::kIntegrationFailed) << eventName(sim.stopReason());
  EXPECT_EQ(failures, 1);
  EXPECT_NE(sim.integrationFailure().find("omega_radps"), std::string::npos)
      << sim.integrationFailure();
  EXPECT_EQ(sim.integrationFailure(), whyNotIntegrable(model, sim.state()));
  // A reset walks again.
  torque.set(0.0);
  sim.reset(paperInitialState(model, 0.22));
  EXPECT_FALSE(sim.stopped());
  EXPECT_TRUE(sim.integrationFailure().empty());
}

// The check's cheap bound gives whyNotIntegrable's verdict: the mass matrix's diagonal does not
// depend on the angles, and random states on both sides of the energy limit agree.
TEST(Simulator, TheIntegrabilityCheckAgreesWithWhyNotIntegrable) {
  for (const WalkerParameters& p : {uniformParameters(), robotParameters()}) {
    const WalkerModel model(p);
    const IntegrabilityCheck check(model);
    std::srand(7);
    auto uniform = [](double a, double b) {
      return a + (b - a) * static_cast<double>(std::rand()) / RAND_MAX;
    };
    int refused = 0;
    for (int i = 0; i < 20000; ++i) {
      HybridState s;
      s.stance = i % 2 ? Leg::kInner : Leg::kOuter;
      s.theta_rad = Vector3(uniform(-4, 4), uniform(-4, 4), uniform(-4, 4));
      const double scale = uniform(0.0, 60.0);
      s.omega_radps = scale * Vector3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
      EXPECT_NEAR(model.massMatrix(s.stance, s.theta_rad).diagonal().sum(),
                  model.massMatrix(s.stance, Vector3::Zero()).diagonal().sum(), 1e-12);
      const bool integrable = whyNotIntegrable(model, s).empty();
      EXPECT_EQ(check.integrable(s), integrable) << i;
      refused += !integrable;
    }
    EXPECT_GT(refused, 1000);
    EXPECT_LT(refused, 19000);
  }
}
}  // namespace walker_sim::test

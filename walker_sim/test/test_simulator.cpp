// The simulator's bookkeeping: step records, samples, resets, and the uniform model's gait.
#include <gtest/gtest.h>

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

}  // namespace walker_sim::test

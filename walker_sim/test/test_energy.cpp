// Energy is conserved in each continuous phase with k = 0 and no damping; results do not depend
// on the integrator; the dynamics are mirror symmetric.
#include <gtest/gtest.h>

#include "test_support.h"

namespace walker_sim::test {
namespace {
struct Drift {
  double max_relative = 0.0;
  int samples = 0;
};

Drift energyDrift(const WalkerModel& model, IntegratorKind kind, const HybridState& start,
                  double tolerance) {
  SimulatorOptions options;
  options.events = false;
  options.integrator.kind = kind;
  options.integrator.tolerance = tolerance;
  Simulator sim(model, options);
  sim.reset(start);
  const double e0 = totalEnergy(model, start);
  Drift drift;
  sim.onSample(0.01, [&](const HybridState& s, const SampleExtras&) {
    drift.max_relative =
        std::max(drift.max_relative, std::abs(totalEnergy(model, s) - e0) / std::abs(e0));
    ++drift.samples;
  });
  sim.advanceTo(1.0);
  return drift;
}

HybridState phase1Start() {
  HybridState s;
  s.phase = Phase::kKneeFree;
  s.theta_rad = Vector3(kPi - 0.15, 0.35, 0.9);
  s.omega_radps = Vector3(0.8, -1.5, 0.4);
  return s;
}

HybridState phase2Start(const WalkerModel& model) {
  HybridState s;
  s.phase = Phase::kKneeLocked;
  s.theta_rad =
      Vector3(kPi - 0.1, -0.3, -0.3 - model.parameters().leg(Leg::kOuter).knee_offset_rad);
  s.omega_radps = Vector3(1.0, 2.0, 2.0);
  return s;
}
}  // namespace

TEST(Energy, ConservedInPhase1WithoutTorqueOrDamping) {
  for (const WalkerParameters& p :
       {conservative(uniformParameters()), conservative(robotParameters())}) {
    const WalkerModel model(p);
    const Drift adaptive = energyDrift(model, IntegratorKind::kAdaptive, phase1Start(), 1e-12);
    EXPECT_EQ(adaptive.samples, 101);
    EXPECT_LT(adaptive.max_relative, 1e-9);
    const Drift rk4 = energyDrift(model, IntegratorKind::kFixedStep, phase1Start(), 1e-10);
    EXPECT_LT(rk4.max_relative, 1e-9);
  }
}

TEST(Energy, ConservedInPhase2WithoutTorqueOrDamping) {
  for (const WalkerParameters& p :
       {conservative(uniformParameters()), conservative(robotParameters())}) {
    const WalkerModel model(p);
    EXPECT_LT(energyDrift(model, IntegratorKind::kAdaptive, phase2Start(model), 1e-12).max_relative,
              1e-9);
    EXPECT_LT(
        energyDrift(model, IntegratorKind::kFixedStep, phase2Start(model), 1e-10).max_relative,
        1e-9);
  }
}

TEST(Energy, ConservedOnASlope) {
  WalkerParameters p = conservative(uniformParameters());
  p.slope_rad = 0.05;
  const WalkerModel model(p);
  EXPECT_LT(energyDrift(model, IntegratorKind::kAdaptive, phase1Start(), 1e-12).max_relative, 1e-9);
}

TEST(Energy, DampingOnlyRemovesEnergy) {
  WalkerParameters p = uniformParameters();
  p.hip_damping_nms = 0.2;
  const WalkerModel model(p);
  SimulatorOptions options;
  options.events = false;
  Simulator sim(model, options);
  sim.reset(phase1Start());
  double previous = totalEnergy(model, phase1Start());
  int increases = 0;
  sim.onSample(0.01, [&](const HybridState& s, const SampleExtras&) {
    const double e = totalEnergy(model, s);
    if (e > previous + 1e-12) ++increases;
    previous = e;
  });
  sim.advanceTo(1.0);
  EXPECT_EQ(increases, 0);
  EXPECT_LT(previous, totalEnergy(model, phase1Start()) - 1e-3);
}

TEST(Energy, MechanicalWorkBalancesEnergyWithTorque) {
  // With torque, the energy gained equals the motor's work T2*(theta2' - theta1') when there is
  // no damping: checks the power bookkeeping of StepRecord and SampleExtras.
  const WalkerModel model(conservative(uniformParameters()));
  SimulatorOptions options;
  options.events = false;
  options.integrator.tolerance = 1e-12;
  Simulator sim(model, options);
  SelfExcitationTorque law(model, lawConfig(6.0));
  sim.setTorqueSource(&law);
  sim.reset(phase1Start());
  double work = 0.0, last_t = 0.0, last_p = 0.0;
  bool first = true;
  sim.onSample(1e-4, [&](const HybridState& s, const SampleExtras& x) {
    if (!first) work += 0.5 * (x.input_power_mechanical_w + last_p) * (s.time_s - last_t);
    first = false;
    last_t = s.time_s;
    last_p = x.input_power_mechanical_w;
  });
  sim.advanceTo(0.5);
  const double gained = totalEnergy(model, sim.state()) - totalEnergy(model, phase1Start());
  EXPECT_GT(std::abs(gained), 0.01);
  EXPECT_NEAR(work, gained, 1e-6);
}

TEST(Symmetry, MirroredStartGivesMirroredMotion) {
  // Reflection about the vertical: theta1 -> 2*pi - theta1, theta2,3 -> -theta2,3; the law is odd
  // in theta3, so the reflected motion is a motion. The stopper is not mirror symmetric, so this
  // uses the continuous dynamics only.
  const WalkerModel model(uniformParameters());
  SimulatorOptions options;
  options.events = false;
  options.integrator.tolerance = 1e-12;
  SelfExcitationTorque law(model, lawConfig(6.0));
  auto run = [&](const HybridState& s) {
    Simulator sim(model, options);
    sim.setTorqueSource(&law);
    sim.reset(s);
    sim.advanceTo(0.7);
    return sim.state();
  };
  HybridState a = phase1Start();
  HybridState b = a;
  b.theta_rad = Vector3(2 * kPi - a.theta_rad[0], -a.theta_rad[1], -a.theta_rad[2]);
  b.omega_radps = -a.omega_radps;
  const HybridState ea = run(a);
  const HybridState eb = run(b);
  EXPECT_NEAR(eb.theta_rad[0], 2 * kPi - ea.theta_rad[0], 1e-9);
  EXPECT_NEAR(eb.theta_rad[1], -ea.theta_rad[1], 1e-9);
  EXPECT_NEAR(eb.theta_rad[2], -ea.theta_rad[2], 1e-9);
  EXPECT_NEAR((eb.omega_radps + ea.omega_radps).norm(), 0.0, 1e-8);
}

TEST(Symmetry, EqualLegsWalkTheSameWithEitherLegInStance) {
  const WalkerModel model(WalkerParameters::paperUniform());
  SelfExcitationTorque law(model, lawConfig(6.0));
  auto steps = [&](Leg stance) {
    Simulator sim(model);
    sim.setTorqueSource(&law);
    std::vector<StepRecord> records;
    sim.onStep([&](const StepRecord& r) { records.push_back(r); });
    sim.reset(paperInitialState(model, 0.22, stance));
    sim.advanceSteps(6);
    return records;
  };
  const auto inner = steps(Leg::kInner);
  const auto outer = steps(Leg::kOuter);
  ASSERT_EQ(inner.size(), 6u);
  ASSERT_EQ(outer.size(), 6u);
  for (size_t i = 0; i < inner.size(); ++i) {
    EXPECT_NE(inner[i].stance, outer[i].stance);
    EXPECT_NEAR(inner[i].duration_s, outer[i].duration_s, 1e-12);
    EXPECT_NEAR(inner[i].length_m, outer[i].length_m, 1e-12);
  }
}

TEST(TimeStep, AdaptiveAndFixedStepAgreeAfterTenSteps) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  auto run = [&](IntegratorKind kind) {
    SimulatorOptions options;
    options.integrator.kind = kind;
    options.integrator.tolerance = 1e-12;
    options.integrator.fixed_step_s = 0.25e-3;
    Simulator sim(model, options);
    sim.setTorqueSource(&law);
    sim.reset(paperInitialState(model, 0.22));
    EXPECT_EQ(sim.advanceSteps(10), 10);
    return sim.state();
  };
  const HybridState adaptive = run(IntegratorKind::kAdaptive);
  const HybridState fixed = run(IntegratorKind::kFixedStep);
  EXPECT_EQ(adaptive.step_index, 10);
  EXPECT_EQ(fixed.step_index, 10);
  EXPECT_NEAR(adaptive.time_s, fixed.time_s, 1e-6);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(adaptive.theta_rad[i], fixed.theta_rad[i], 1e-6) << "theta" << i + 1;
}

TEST(TimeStep, PaperSchemeDependsOnTheStepExactEventsDoNot) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  auto firstStep = [&](IntegratorKind kind, double dt) {
    SimulatorOptions options;
    options.integrator.kind = kind;
    options.integrator.fixed_step_s = dt;
    Simulator sim(model, options);
    sim.setTorqueSource(&law);
    StepRecord first;
    sim.onStep([&](const StepRecord& r) {
      if (r.step_index == 0) first = r;
    });
    sim.reset(paperInitialState(model, 0.22));
    sim.advanceSteps(1);
    return first;
  };
  const double exact_2ms = firstStep(IntegratorKind::kFixedStep, 2e-3).duration_s;
  const double exact_fine = firstStep(IntegratorKind::kFixedStep, 0.25e-3).duration_s;
  const double paper_2ms = firstStep(IntegratorKind::kPaperFixedStep, 2e-3).duration_s;
  EXPECT_NEAR(exact_2ms, exact_fine, 1e-7);
  EXPECT_GT(std::abs(paper_2ms - exact_fine), 1e-4);
}

}  // namespace walker_sim::test

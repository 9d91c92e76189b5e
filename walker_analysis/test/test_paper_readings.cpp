// Section 4.1's readings of the paper (docs/reproduction.md, "Readings of the paper at k = 6"): the
// support leg's inertia option sets what it says and keeps the physics; the table's key rows.
#include <gtest/gtest.h>

#include <cmath>

#include "walker_analysis/model_options.h"
#include "walker_sim/constants.h"
#include "walker_sim/gait/gait.h"
#include "walker_sim/simulator.h"

using namespace walker_sim;
using namespace walker_sim::analysis;

namespace {
double totalEnergy(const WalkerModel& model, const HybridState& s) {
  return model.kineticEnergy(s.stance, s.theta_rad, s.omega_radps) +
         model.potentialEnergy(s.stance, s.theta_rad);
}

// Largest |E(t) - E(0)| / |E(0)| over one second of a torque-free continuous phase (no events).
double energyDrift(const WalkerModel& model, Phase phase) {
  HybridState start;
  start.phase = phase;
  start.theta_rad =
      phase == Phase::kKneeFree ? Vector3(kPi - 0.15, 0.35, 0.9) : Vector3(kPi - 0.1, -0.3, -0.3);
  start.omega_radps = phase == Phase::kKneeFree ? Vector3(0.8, -1.5, 0.4) : Vector3(1.0, 2.0, 2.0);
  SimulatorOptions options;
  options.events = false;
  options.integrator.tolerance = 1e-12;
  Simulator sim(model, options);
  sim.reset(start);
  const double e0 = totalEnergy(model, start);
  double drift = 0.0;
  sim.onSample(0.01, [&](const HybridState& s, const SampleExtras&) {
    drift = std::max(drift, std::abs(totalEnergy(model, s) - e0));
  });
  sim.advanceTo(1.0);
  return drift / std::abs(e0);
}

ModelSpec uniformAt6() {
  ModelSpec spec;
  spec.set("k", 6.0);
  return spec;
}
}  // namespace

TEST(PaperReadings, SupportLegInertiaOptionSetsTheStanceLegsInertiaOnly) {
  // Table 1's bars give the leg 4 * 0.8^2 / 12 = 0.21333 about its centre; the option makes the
  // stance leg's 0.21: M11 = I1 + m1 a1^2 + (m2 + m3) l1^2 (eq. 11), the swing leg's M22, M33 kept.
  const WalkerParameters bars = WalkerParameters::paperUniform();
  EXPECT_NEAR(lockedLegInertiaAboutCentre(bars.leg(Leg::kInner)), 0.64 / 3.0, 1e-15);
  ModelSpec spec = uniformAt6();
  spec.set("support_leg_inertia", 0.21);
  const GaitModel table1 = buildModel(spec);
  EXPECT_EQ(table1.parameters.support_leg_inertia_kgm2, 0.21);
  const Vector3 theta(kPi - 0.1, 0.2, 0.4);
  for (Leg stance : {Leg::kInner, Leg::kOuter}) {
    const Matrix3 with = WalkerModel(table1.parameters).massMatrix(stance, theta);
    const Matrix3 without = WalkerModel(bars).massMatrix(stance, theta);
    EXPECT_NEAR(with(0, 0), 0.21 + 4.0 * 0.4 * 0.4 + 4.0 * 0.8 * 0.8, 1e-12);
    EXPECT_NEAR(without(0, 0), 0.64 / 3.0 + 4.0 * 0.4 * 0.4 + 4.0 * 0.8 * 0.8, 1e-12);
    EXPECT_NEAR((with - without).norm(), 0.64 / 3.0 - 0.21, 1e-12);  // only M11 differs
  }
  spec.set("support_leg_inertia", -1.0);
  EXPECT_THROW(buildModel(spec), std::invalid_argument);
}

TEST(PaperReadings, SupportLegInertiaConservesEnergyWithoutTorqueOrDamping) {
  WalkerParameters p = WalkerParameters::paperUniform();
  for (auto& leg : p.legs) leg.knee_damping_nms = 0.0;
  p.support_leg_inertia_kgm2 = 0.21;
  const WalkerModel model(p);
  EXPECT_LT(energyDrift(model, Phase::kKneeFree), 1e-9);
  EXPECT_LT(energyDrift(model, Phase::kKneeLocked), 1e-9);
}

// The table's rows at k = 6 that the doc's answer rests on (to 1e-4 m).
TEST(PaperReadings, Section41TableRowsAtK6) {
  struct Row {
    const char* reading;
    ModelSpec spec;
    double step_length_m, velocity_mps;
    bool stable;
  };
  std::vector<Row> rows;
  rows.push_back({"support leg I1 = 0.21", uniformAt6(), 0.15120, 0.23097, true});
  rows.back().spec.set("support_leg_inertia", 0.21);
  rows.push_back({"theta3 from eq. (10)", uniformAt6(), 0.20003, 0.28783, false});
  rows.back().spec.theta3 = "estimate";
  rows.push_back({"knee locked 2 deg bent", uniformAt6(), 0.20088, 0.31523, true});
  rows.back().spec.set("knee_offset_deg", -2.0);
  for (const Row& row : rows) {
    const GaitModel m = buildModel(row.spec);
    GaitSystem system(m.parameters, m.control);
    const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
    ASSERT_TRUE(c.found) << row.reading << ": " << c.failure;
    EXPECT_NEAR(c.step_length_m, row.step_length_m, 1e-4) << row.reading;
    EXPECT_NEAR(c.velocity_mps, row.velocity_mps, 1e-4) << row.reading;
    EXPECT_EQ(c.stable, row.stable) << row.reading;
  }
}

// walker_analysis fit: a known parameter recovered from its gait figures, the combinations the
// data cannot tell apart, the report's keys.
#include <gtest/gtest.h>

#include <cmath>

#include "walker_analysis/commands.h"
#include "walker_analysis/fit.h"
#include "walker_analysis/report.h"

using namespace walker_sim::analysis;

namespace {
// The uniform model's gait figures with the hip damped by `hip_damping`.
LimitCycle uniformGait(double hip_damping) {
  ModelSpec spec;
  spec.set("hip_damping", hip_damping);
  const GaitModel m = buildModel(spec);
  GaitSystem system(m.parameters, m.control);
  LimitCycleOptions o;
  o.multipliers = false;
  return findLimitCycle(system, o);
}

Value runFit(std::vector<std::string> args) {
  args.push_back("--json");
  args.push_back("--no-progress");
  const CommandOutput out = runCommand("fit", args);
  return parseJson(render(out.report, out.format));
}
}  // namespace

// The truth: hip damping 0.037 N m s/rad (no point of the 3-point sample: 0, 0.1, 0.05); the fit
// starts from the model's 0 within 0:0.2. The figures are solved to a Newton tolerance of 1e-9
// and the step length's sensitivity to the damping is -0.92 (relative, per N m s/rad), so the
// damping is determined to ~1e-9 (measured: 9e-12 off); 1e-6 leaves room for the differences.
TEST(Fit, RecoversAKnownHipDampingFromTheGaitFigures) {
  const LimitCycle truth = uniformGait(0.037);
  ASSERT_TRUE(truth.found) << truth.failure;
  const GaitFigureData data({{"period", truth.period_s},
                             {"step-length", truth.step_length_m},
                             {"velocity", truth.velocity_mps}});
  FitOptions o;
  o.free = {{"hip-damping", 0.0, 0.2}};
  o.samples = 3;
  o.refine_starts = 1;
  o.threads = 2;
  const FitResult f = fitModel(buildModel(ModelSpec()), data, o);
  ASSERT_TRUE(f.found) << f.failure;
  EXPECT_EQ(f.start[0], 0.0);
  EXPECT_NEAR(f.values[0], 0.037, 1e-6);
  EXPECT_GT(f.refine_iterations, 1);
  EXPECT_LT(f.cost, 1e-10);
  ASSERT_EQ(f.identity.determined.size(), 1u);
  EXPECT_TRUE(f.identity.determined[0]);
  EXPECT_GT(f.identity.standard_error[0], 0.0);
  EXPECT_TRUE(f.identity.identified[0]);  // 0.011 of a 0.2 box
  EXPECT_TRUE(f.cycle.has_multipliers);
}

// The third column is the first plus twice the second (up to rounding: J^T J's small eigenvalue
// is ~1e-16, not 0): the combination (1, 2, -1)/sqrt(6) is not determined, no parameter gets a
// standard error, and the first and third are correlated.
TEST(Fit, DependentColumnsAreReportedAsOneCombination) {
  Eigen::MatrixXd j(4, 3);
  j << 1, 0.1, 1.2, 0.3, 1.1, 2.5, -0.7, 0.4, 0.1, 0.2, -0.5, -0.8;
  const Identifiability id = identifiability(j, {1.0, 1.0, 1.0}, 0.01);
  ASSERT_EQ(id.null_combinations.size(), 1u);
  const std::vector<double>& v = id.null_combinations[0];
  const double sign = v[0] > 0.0 ? 1.0 : -1.0;
  EXPECT_NEAR(sign * v[0], 1.0 / std::sqrt(6.0), 1e-9);
  EXPECT_NEAR(sign * v[1], 2.0 / std::sqrt(6.0), 1e-9);
  EXPECT_NEAR(sign * v[2], -1.0 / std::sqrt(6.0), 1e-9);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_FALSE(id.determined[i]);
    EXPECT_TRUE(std::isnan(id.standard_error[i]));
  }
  EXPECT_GT(std::abs(id.correlation(0, 2)), 0.3);
  EXPECT_FALSE(std::isfinite(id.condition_number) && id.condition_number < 1e12);

  Eigen::MatrixXd well(2, 2);
  well << 1, 0, 0, 2;
  const Identifiability ok = identifiability(well, {0.5, 2.0}, 0.01);
  EXPECT_TRUE(ok.null_combinations.empty());
  EXPECT_NEAR(ok.condition_number, 4.0, 1e-12);
  EXPECT_NEAR(ok.standard_error[0], 0.01 * 0.5, 1e-12);  // sigma / |J col| * range
  EXPECT_NEAR(ok.standard_error[1], 0.01 / 2.0 * 2.0, 1e-12);
}

// The velocity is 2 step-length / period: with both as targets it is a function of them and adds
// no information. Fitted with and without it, the uniform model's hip and knee damping get the
// same standard errors (measured: equal to 5e-8; counted as a third measurement, as before, they
// came out 25 % and 22 % smaller: 0.094 and 0.136 against 0.126 and 0.174).
TEST(Fit, ADependentVelocityTargetLeavesTheStandardErrorsAsPeriodAndStepGiveThem) {
  const LimitCycle truth = uniformGait(0.05);
  ASSERT_TRUE(truth.found) << truth.failure;
  FitOptions o;
  o.free = {{"hip-damping", 0.0, 0.2}, {"gamma", 0.1, 0.2}};
  o.samples = 8;
  o.refine_starts = 1;
  o.threads = 2;
  const GaitFigureData with({{"period", truth.period_s},
                             {"step-length", truth.step_length_m},
                             {"velocity", truth.velocity_mps}});
  const GaitFigureData without({{"period", truth.period_s}, {"step-length", truth.step_length_m}});
  const FitResult a = fitModel(buildModel(ModelSpec()), with, o);
  const FitResult b = fitModel(buildModel(ModelSpec()), without, o);
  ASSERT_TRUE(a.found) << a.failure;
  ASSERT_TRUE(b.found) << b.failure;
  ASSERT_EQ(a.dependent.size(), 1u);
  EXPECT_EQ(a.dependent[0].first, "velocity");
  EXPECT_TRUE(b.dependent.empty());
  for (size_t j = 0; j < 2; ++j) {
    ASSERT_TRUE(a.identity.determined[j] && b.identity.determined[j]);
    EXPECT_NEAR(a.identity.standard_error[j] / b.identity.standard_error[j], 1.0, 1e-5) << j;
  }
  ASSERT_EQ(a.identity.determined_combinations.size(), 2u);
  EXPECT_NEAR(
      a.identity.determined_combination_errors[0] / b.identity.determined_combination_errors[0],
      1.0, 1e-5);
  // As an independent third measurement, the velocity would shrink them.
  const Identifiability naive =
      identifiability(a.jacobian * Eigen::DiagonalMatrix<double, 2>(0.2, 0.1), {0.2, 0.1}, 0.01);
  EXPECT_LT(naive.standard_error[0], 0.9 * a.identity.standard_error[0]);
}

// The error map: the mean step length of both legs' and the velocity of the period and that
// mean are dependent; a Jacobian whose rows follow the map has the information of its
// independent rows alone.
TEST(Fit, GaitFigureErrorMapMakesTheMeanAndTheVelocityDependent) {
  const GaitFigureData data({{"period", 1.8},
                             {"step-length-inner", 0.25},
                             {"step-length-outer", 0.30},
                             {"step-length", 0.275},
                             {"velocity", 0.3},
                             {"clearance", 0.004}});
  const Eigen::MatrixXd e = data.errorMap();
  ASSERT_EQ(e.rows(), 6);
  ASSERT_EQ(e.cols(), 4);  // period, the two legs, clearance
  EXPECT_NEAR(e(3, 1), 0.25 / 0.55, 1e-15);
  EXPECT_NEAR(e(3, 2), 0.30 / 0.55, 1e-15);
  EXPECT_NEAR(e(4, 0), -1.0, 1e-15);
  EXPECT_NEAR(e(4, 1), 0.25 / 0.55, 1e-15);
  const auto dependent = data.dependentResiduals();
  ASSERT_EQ(dependent.size(), 2u);
  EXPECT_EQ(dependent[0].first, "step-length");
  EXPECT_EQ(dependent[1].first, "velocity");

  Eigen::MatrixXd independent(4, 3);
  independent << 1.0, 0.2, -0.3, 0.1, 0.9, 0.4, -0.5, 0.3, 1.1, 0.2, -0.1, 0.6;
  const Eigen::MatrixXd j = e * independent;  // every row a combination of the independent ones
  const Identifiability mapped = identifiability(j, {1.0, 1.0, 1.0}, 0.01, e);
  const Identifiability alone = identifiability(independent, {1.0, 1.0, 1.0}, 0.01);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(mapped.standard_error[k], alone.standard_error[k], 1e-12 * alone.standard_error[k]);
    EXPECT_NEAR(mapped.eigenvalues[k], alone.eigenvalues[k], 1e-12 * alone.eigenvalues[2]);
  }
  // A figure no other determines stays independent: period, velocity and the legs, no mean.
  const GaitFigureData legs({{"period", 1.8}, {"velocity", 0.3}, {"step-length-inner", 0.25}});
  EXPECT_EQ(legs.errorMap().cols(), 3);
  EXPECT_TRUE(legs.dependentResiduals().empty());
}

// The legs' step durations are figures of their own, and with both the period is their sum:
// dependent, as is a velocity then (its time from them). At the uniform model's gait (symmetric)
// each leg's step lasts half the period.
TEST(Fit, StepDurationsPerLegMakeThePeriodDependent) {
  const LimitCycle truth = uniformGait(0.0);
  ASSERT_TRUE(truth.found) << truth.failure;
  EXPECT_NEAR(gaitFigure(truth, "step-duration-inner") + gaitFigure(truth, "step-duration-outer"),
              truth.period_s, 1e-12);
  const GaitFigureData data({{"step-duration-inner", 0.9},
                             {"step-duration-outer", 1.0},
                             {"period", 1.9},
                             {"step-length", 0.28},
                             {"velocity", 0.29}});
  const Eigen::MatrixXd e = data.errorMap();
  ASSERT_EQ(e.cols(), 3);  // the two durations and the step length
  EXPECT_NEAR(e(2, 0), 0.9 / 1.9, 1e-15);
  EXPECT_NEAR(e(2, 1), 1.0 / 1.9, 1e-15);
  EXPECT_NEAR(e(4, 2), 1.0, 1e-15);
  EXPECT_NEAR(e(4, 0), -0.9 / 1.9, 1e-15);
  const auto dependent = data.dependentResiduals();
  ASSERT_EQ(dependent.size(), 2u);
  EXPECT_EQ(dependent[0].first, "period");
  EXPECT_EQ(dependent[1].first, "velocity");
}

// Two free parameters and one target: the data fix one combination of them only, and the
// report says which; and the report's keys.
TEST(Fit, MoreParametersThanTargetsLeaveACombinationUndetermined) {
  const LimitCycle truth = uniformGait(0.05);
  ASSERT_TRUE(truth.found);
  const Value v = runFit({"--free", "hip-damping=0:0.2,gamma=0.1:0.2", "--target",
                          "velocity=" + formatNumber(truth.velocity_mps, 12), "--samples", "3",
                          "--refine", "1", "--threads", "2"});
  for (const char* key : {"cost", "stable", "stability", "condition_number", "target_sigma",
                          "samples_with_gait", "elapsed_s"})
    EXPECT_TRUE(v.has(key)) << key;
  EXPECT_LT(v["cost"].asNumber(), 1e-10);
  EXPECT_TRUE(v["best"].has("hip-damping"));
  EXPECT_TRUE(v["best"].has("gamma"));
  ASSERT_EQ(v["undetermined_combinations"].size(), 1u);
  EXPECT_TRUE(v["undetermined_combinations"][0].has("hip-damping") ||
              v["undetermined_combinations"][0].has("gamma"));
  ASSERT_EQ(v["parameters"].size(), 2u);
  EXPECT_EQ(v["parameters"][0]["name"].asString(), "hip-damping");
  EXPECT_TRUE(v["parameters"][0]["standard_error"].isNull());  // NaN: not determined
  EXPECT_FALSE(v["parameters"][0]["identified"].asBool());
  ASSERT_EQ(v["not_identified"].size(), 2u);
  EXPECT_EQ(v["not_identified"][0].asString(), "hip-damping");
  ASSERT_EQ(v["targets"].size(), 1u);
  EXPECT_EQ(v["targets"][0]["figure"].asString(), "velocity");
  EXPECT_TRUE(v["targets"][0]["d_residual_d_gamma"].isNumber());
  EXPECT_EQ(v["samples"].size(), 3u);
  EXPECT_TRUE(v["floquet_multipliers"].isArray());
}

// At k = 8 the uniform model's gait is unstable (flip): fitted as it is, but refused with
// stable_only.
TEST(Fit, StableOnlyRefusesAnUnstableGait) {
  ModelSpec spec;
  spec.set("k", 8.0);
  const GaitModel model = buildModel(spec);
  const GaitFigureData data({{"velocity", 0.284}});
  FitOptions o;
  o.free = {{"k", 7.9, 8.1}};
  o.samples = 3;
  o.refine_starts = 1;
  const FitResult any = fitModel(model, data, o);
  ASSERT_TRUE(any.found) << any.failure;
  EXPECT_TRUE(any.cycle.has_multipliers);
  EXPECT_FALSE(any.cycle.stable);
  EXPECT_LT(any.cost, 1e-10);
  o.stable_only = true;
  const FitResult stable = fitModel(model, data, o);
  EXPECT_FALSE(stable.found);
  EXPECT_EQ(stable.samples_found, 0u);
  EXPECT_NE(stable.failure.find("no stable limit cycle"), std::string::npos) << stable.failure;
}

TEST(Fit, EveryParameterNameSetsAndReadsTheModel) {
  const GaitModel base = buildModel(ModelSpec());
  for (const FitParameter& p : fitParameters()) {
    GaitModel m = base;
    const double v = p.get(m) + 0.01;
    p.set(&m, v);
    EXPECT_NEAR(p.get(m), v, 1e-12) << p.name;
  }
  EXPECT_NE(findFitParameter("inner-shank-mass"), nullptr);
  EXPECT_NE(findFitParameter("rotor-inertia"), nullptr);
  EXPECT_EQ(findFitParameter("no-such"), nullptr);
}

// A both-legs parameter on legs that differ (the robot's inner shank 1.20 kg, outer pair 1.29 kg):
// its start value is the start model itself, and a value moves both legs by the same factor.
TEST(Fit, ABothLegsParameterKeepsTheLegsRatio) {
  ModelSpec spec;
  spec.model = "robot";
  const GaitModel robot = buildModel(spec);
  const FitParameter* shank = findFitParameter("shank-mass");
  ASSERT_NE(shank, nullptr);
  const double inner = robot.parameters.legs[0].shank.mass_kg;
  const double outer = robot.parameters.legs[1].shank.mass_kg;
  ASSERT_NE(inner, outer);
  GaitModel m = robot;
  shank->set(&m, shank->get(robot));
  EXPECT_EQ(m.parameters.legs[1].shank.mass_kg, outer);
  shank->set(&m, 1.1 * inner);
  EXPECT_DOUBLE_EQ(m.parameters.legs[0].shank.mass_kg, 1.1 * inner);
  EXPECT_DOUBLE_EQ(m.parameters.legs[1].shank.mass_kg, 1.1 * outer);
  // Equal legs (the robot's knee offsets, 2 deg each) get the value itself.
  const FitParameter* offset = findFitParameter("knee-offset-deg");
  offset->set(&m, 1.5);
  EXPECT_DOUBLE_EQ(m.parameters.legs[0].knee_offset_rad, m.parameters.legs[1].knee_offset_rad);
}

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
  EXPECT_TRUE(f.identity.identified[0]);  // 0.008 of a 0.2 box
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

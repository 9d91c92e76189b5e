// The self-excitation law, eq. (10) and the phase estimator, one behaviour per test.
#include <gtest/gtest.h>
#include <walker_control/self_excitation_law.h>

#include <cmath>
#include <limits>

namespace walker_control {
namespace {
SelfExcitationLaw lawWith(double k, double max_torque, Theta3Source source) {
  SelfExcitationConfig config;
  config.gain_nm_per_rad = k;
  config.max_torque_nm = max_torque;
  config.theta3_source = source;
  return SelfExcitationLaw(config);
}
}  // namespace

TEST(SelfExcitationLaw, TorqueIsMinusKTimesTheta3) {
  const SelfExcitationLaw law = lawWith(6.0, 100.0, Theta3Source::kGroundTruth);
  EXPECT_DOUBLE_EQ(law.swingThighTorque(0.1), -0.6);
  EXPECT_DOUBLE_EQ(law.swingThighTorque(-0.2), 1.2);
  EXPECT_DOUBLE_EQ(law.swingThighTorque(0.0), 0.0);
}

TEST(SelfExcitationLaw, SaturatesAtMaxTorque) {
  const SelfExcitationLaw law = lawWith(6.0, 0.5, Theta3Source::kGroundTruth);
  EXPECT_DOUBLE_EQ(law.swingThighTorque(1.0), -0.5);
  EXPECT_DOUBLE_EQ(law.swingThighTorque(-1.0), 0.5);
}

TEST(SelfExcitationLaw, ZeroWhileTheSwingKneeIsLocked) {
  const SelfExcitationLaw law = lawWith(6.0, 10.0, Theta3Source::kGroundTruth);
  JointAngles joints;
  EXPECT_DOUBLE_EQ(law.hipMotorTorque(joints, SwingLeg::kInner, false, 0.3), 0.0);
  EXPECT_DOUBLE_EQ(law.hipMotorTorque(joints, SwingLeg::kInner, true, 0.3), -1.8);
}

TEST(SelfExcitationLaw, MapsT2OntoTheHipMotorForEitherSwingLeg) {
  // The motor drives the inner leg: T2 on the inner leg is +torque, on the outer pair -torque.
  EXPECT_DOUBLE_EQ(SelfExcitationLaw::hipMotorTorqueFromSwingTorque(1.5, SwingLeg::kInner), 1.5);
  EXPECT_DOUBLE_EQ(SelfExcitationLaw::hipMotorTorqueFromSwingTorque(1.5, SwingLeg::kOuter), -1.5);
  for (SwingLeg swing : {SwingLeg::kInner, SwingLeg::kOuter})
    EXPECT_DOUBLE_EQ(SelfExcitationLaw::swingTorqueFromHipMotorTorque(
                         SelfExcitationLaw::hipMotorTorqueFromSwingTorque(0.7, swing), swing),
                     0.7);
}

TEST(Eq10, ExactWhenTheThighsAreSymmetricAboutTheVertical) {
  // Stance thigh at -a, swing thigh at +a, swing shank at +a + beta: theta3 = a + beta.
  const double a = 0.2, beta = 0.35;
  JointAngles inner_swings;
  inner_swings.hip_rad = a - (-a);  // inner (swing) thigh minus outer (stance) thigh
  inner_swings.inner_knee_rad = beta;
  EXPECT_NEAR(SelfExcitationLaw::estimateTheta3(inner_swings, SwingLeg::kInner), a + beta, 1e-15);
  JointAngles outer_swings;
  outer_swings.hip_rad = -a - a;  // inner (stance) thigh minus outer (swing) thigh
  outer_swings.outer_knee_rad = beta;
  EXPECT_NEAR(SelfExcitationLaw::estimateTheta3(outer_swings, SwingLeg::kOuter), a + beta, 1e-15);
}

TEST(Eq10, ErrsByTheThighsAsymmetry) {
  // Stance thigh at -0.1, swing thigh at +0.3: the estimate is (0.4)/2 + beta, not 0.3 + beta.
  JointAngles joints;
  joints.hip_rad = 0.4;
  joints.inner_knee_rad = 0.2;
  EXPECT_NEAR(SelfExcitationLaw::estimateTheta3(joints, SwingLeg::kInner), 0.4, 1e-15);
  const SelfExcitationLaw law = lawWith(5.0, 10.0, Theta3Source::kEstimate);
  EXPECT_NEAR(law.hipMotorTorque(joints, SwingLeg::kInner, true, 0.5), -2.0, 1e-15);
}

TEST(SelfExcitationLaw, ValidateNamesTheBadField) {
  SelfExcitationConfig config;
  config.max_torque_nm = 0.0;
  EXPECT_NE(SelfExcitationLaw::validate(config).find("max_torque_nm"), std::string::npos);
  config = SelfExcitationConfig();
  config.gain_nm_per_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(SelfExcitationLaw::validate(config).find("gain_nm_per_rad"), std::string::npos);
  EXPECT_TRUE(SelfExcitationLaw::validate(SelfExcitationConfig()).empty());
}

TEST(GaitPhaseEstimator, FreesAndLocksTheSwingKneeWithHysteresis) {
  GaitPhaseEstimator estimator(PhaseEstimatorConfig(), SwingLeg::kInner);
  JointAngles joints;
  joints.inner_knee_rad = 0.01;  // below free_above
  EXPECT_FALSE(estimator.update(joints));
  EXPECT_FALSE(estimator.swingKneeFree());
  joints.inner_knee_rad = 0.03;
  EXPECT_TRUE(estimator.update(joints));
  EXPECT_TRUE(estimator.swingKneeFree());
  joints.inner_knee_rad = 0.01;  // inside the hysteresis band: still free
  EXPECT_FALSE(estimator.update(joints));
  EXPECT_TRUE(estimator.swingKneeFree());
  joints.inner_knee_rad = 0.001;
  EXPECT_TRUE(estimator.update(joints));
  EXPECT_FALSE(estimator.swingKneeFree());
  EXPECT_EQ(estimator.swingLeg(), SwingLeg::kInner);
}

TEST(GaitPhaseEstimator, TheOtherKneeFlexingMeansTheLegsSwapped) {
  PhaseEstimatorConfig config;
  config.inner_stopper_rad = -0.035;
  config.outer_stopper_rad = -0.035;
  GaitPhaseEstimator estimator(config, SwingLeg::kInner);
  JointAngles joints;
  joints.inner_knee_rad = -0.035;
  joints.outer_knee_rad = -0.035 + 0.05;
  EXPECT_TRUE(estimator.update(joints));
  EXPECT_EQ(estimator.swingLeg(), SwingLeg::kOuter);
  EXPECT_TRUE(estimator.swingKneeFree());
}

}  // namespace walker_control

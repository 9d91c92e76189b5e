// Section 2's swing leg: the linear analysis against an independent eigenvalue computation and the
// numbers model-notes verified; the nonlinear model's integrator and knee stopper.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <complex>

#include "walker_analysis/swing_leg.h"
#include "walker_sim/constants.h"

using namespace walker_sim::analysis;

namespace {
// Bisection on the sign of the largest real part of the state matrix's eigenvalues: independent of
// the closed-form Routh-Hurwitz quadratic the model uses.
double boundaryByEigenvalues(const SwingLegModel& m, double k_stable, double k_unstable) {
  const double g = m.parameters().knee_damping_nms;
  EXPECT_LT(m.growthRate(k_stable, g), 0.0);
  EXPECT_GT(m.growthRate(k_unstable, g), 0.0);
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (k_stable + k_unstable);
    (m.growthRate(mid, g) < 0.0 ? k_stable : k_unstable) = mid;
  }
  return 0.5 * (k_stable + k_unstable);
}
}  // namespace

TEST(SwingLinear, CriticalGainsMatchVerifiedNumbers) {
  const SwingLegModel m(SwingLegParameters::paper());
  const SwingLinearAnalysis a = m.analyseLinear();
  // model-notes: verified independently, g = 9.81.
  EXPECT_NEAR(a.k_critical_positive, 1.427, 5e-4);
  EXPECT_NEAR(a.k_critical_negative, -3.139, 5e-4);
  EXPECT_NEAR(a.frequency_hz_positive, 0.713, 5e-4);
  EXPECT_NEAR(a.frequency_hz_negative, 0.611, 5e-4);
}

TEST(SwingLinear, RouthHurwitzBoundaryAgreesWithEigenvalues) {
  const SwingLegModel m(SwingLegParameters::paper());
  const SwingLinearAnalysis a = m.analyseLinear();
  EXPECT_NEAR(boundaryByEigenvalues(m, 1.0, 2.0), a.k_critical_positive, 1e-9);
  EXPECT_NEAR(boundaryByEigenvalues(m, -2.0, -4.0), a.k_critical_negative, 1e-9);
  // At the boundary the critical pair sits on the imaginary axis at the reported frequency.
  const auto e = m.eigenvalues(a.k_critical_positive, m.parameters().knee_damping_nms);
  EXPECT_NEAR(e[0].real(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(e[0].imag()) / (2.0 * walker_sim::kPi), a.frequency_hz_positive, 1e-9);
}

TEST(SwingLinear, CriticalGainDoesNotDependOnDamping) {
  SwingLegParameters p = SwingLegParameters::paper();
  const SwingLinearAnalysis base = SwingLegModel(p).analyseLinear();
  for (double gamma : {0.01, 0.5, 2.0}) {
    p.knee_damping_nms = gamma;
    const SwingLinearAnalysis a = SwingLegModel(p).analyseLinear();
    EXPECT_NEAR(a.k_critical_positive, base.k_critical_positive, 1e-10);
    EXPECT_NEAR(a.frequency_hz_positive, base.frequency_hz_positive, 1e-10);
    // ... but the mode does change with it (Section 2).
    if (gamma == 2.0)
      EXPECT_GT(std::abs(std::arg(a.mode_ratio_positive) - std::arg(base.mode_ratio_positive)),
                1e-3);
  }
}

TEST(SwingLinear, PolynomialIsTheDeterminantOfEquationFour) {
  const SwingLegModel m(SwingLegParameters::paper());
  for (double k : {-2.0, 1.0, 6.0}) {
    const auto c = m.characteristicPolynomial(k);
    for (std::complex<double> l :
         {std::complex<double>(0.3, 1.1), std::complex<double>(-2.0, 0.5)}) {
      const Eigen::Matrix2cd d = m.massMatrix().cast<std::complex<double>>() * l * l +
                                 m.dampingMatrix().cast<std::complex<double>>() * l +
                                 m.stiffnessMatrix(k).cast<std::complex<double>>();
      const std::complex<double> poly =
          c[0] * l * l * l * l + c[1] * l * l * l + c[2] * l * l + c[3] * l + c[4];
      EXPECT_LT(std::abs(d.determinant() - poly), 1e-9 * (1.0 + std::abs(poly)));
    }
  }
}

TEST(SwingLinear, UndampedFlutterRange) {
  const SwingLegModel m(SwingLegParameters::paper());
  const SwingLinearAnalysis a = m.analyseLinear();
  EXPECT_NEAR(a.undamped_flutter_low, 6.324, 1e-3);
  EXPECT_NEAR(a.undamped_flutter_high, 30.300, 1e-3);
  // Inside: a complex pair with a positive real part; below: all on the imaginary axis.
  const auto inside = m.eigenvalues(15.0, 0.0);
  EXPECT_GT(inside[0].real(), 1e-3);
  EXPECT_GT(std::abs(inside[0].imag()), 1e-3);
  EXPECT_LT(m.growthRate(6.0, 0.0), 1e-7);
}

TEST(SwingLinear, ModeRatioSatisfiesBothRowsOfEquationFour) {
  const SwingLegModel m(SwingLegParameters::paper());
  const SwingLinearAnalysis a = m.analyseLinear();
  const double w = 2.0 * walker_sim::kPi * a.frequency_hz_positive;
  const std::complex<double> l(0.0, w);
  const Eigen::Matrix2cd d = m.massMatrix().cast<std::complex<double>>() * l * l +
                             m.dampingMatrix().cast<std::complex<double>>() * l +
                             m.stiffnessMatrix(a.k_critical_positive).cast<std::complex<double>>();
  const Eigen::Vector2cd mode(a.mode_ratio_positive, 1.0);
  EXPECT_LT((d * mode).norm(), 1e-8);
  // The lower link lags the upper one (positive phase of Theta2/Theta3).
  EXPECT_GT(std::arg(a.mode_ratio_positive), 0.0);
}

TEST(SwingSim, PassiveLegConservesEnergy) {
  SwingLegParameters p = SwingLegParameters::paper();
  p.knee_damping_nms = 0.0;
  const SwingLegModel m(p);
  SwingSimOptions o;
  o.gain_nm_per_rad = 0.0;
  o.theta2_rad = 0.5;
  o.theta3_rad = -0.3;
  o.duration_s = 20.0;
  const SwingSimulation s = m.simulate(o);
  const double e0 = m.energy({o.theta2_rad, o.theta3_rad}, {0.0, 0.0});
  for (const SwingSample& x : s.samples)
    ASSERT_NEAR(m.energy({x.theta2_rad, x.theta3_rad}, {x.omega2_radps, x.omega3_radps}), e0, 1e-7);
}

TEST(SwingSim, LinearGrowthRateAtSmallAmplitude) {
  const SwingLegModel m(SwingLegParameters::paper());
  SwingSimOptions o;
  o.gain_nm_per_rad = 6.0;
  o.theta2_rad = o.theta3_rad = 1e-5;
  o.duration_s = 12.0;
  o.sample_period_s = 0.002;
  const SwingSimulation s = m.simulate(o);
  // Growth of successive theta3 peaks against the linear analysis' growth rate.
  const SwingOscillation w = measureOscillation(s.samples, 4.0, 12.0);
  ASSERT_TRUE(w.valid);
  const double rate = std::log(w.growth_per_cycle) / w.period_s;
  // (The window's crossings are taken about its mean, which a growing oscillation biases a little.)
  EXPECT_NEAR(rate, m.growthRate(6.0, 0.15), 0.02 * m.growthRate(6.0, 0.15));
  EXPECT_NEAR(2.0 * walker_sim::kPi / w.period_s, std::abs(m.eigenvalues(6.0, 0.15)[0].imag()),
              0.1);
}

TEST(SwingSim, StopperHoldsTheKneeAndDissipates) {
  const SwingLegModel m(SwingLegParameters::paper());
  SwingSimOptions o;
  o.gain_nm_per_rad = 6.0;
  o.stopper = true;
  o.theta2_rad = 0.0;
  o.theta3_rad = 0.4;
  o.duration_s = 10.0;
  const SwingSimulation s = m.simulate(o);
  EXPECT_GT(s.knee_strikes, 4);
  EXPECT_GT(s.energy_lost_at_knee_j, 0.0);
  for (const SwingSample& x : s.samples) {
    ASSERT_GE(x.theta3_rad - x.theta2_rad, -1e-9);
    if (x.knee_locked) ASSERT_EQ(x.torque_nm, 0.0);
  }
  // Half the swing period is about 0.65 s (Section 4.1 reads it off Fig. 4).
  const SwingOscillation w = measureOscillation(s.samples, 4.0, 10.0);
  ASSERT_TRUE(w.valid);
  EXPECT_NEAR(0.5 * w.period_s, 0.65, 0.03);
}

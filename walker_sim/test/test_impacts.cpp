// Impacts: heel strike keeps the angular momentum about the new contact point (and every
// generalized momentum of the new coordinates); knee strike keeps the locked coordinates'
// momenta; neither adds energy.
#include <gtest/gtest.h>

#include "test_support.h"

namespace walker_sim::test {
namespace {
struct PreImpact {
  Leg stance;
  Vector3 theta;
  Vector3 omega;
};

// Random phase-2 states just before heel strike: swing leg ahead, its foot on the floor.
std::vector<PreImpact> heelStrikeStates(const WalkerModel& model, int count) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.08, 0.3), rate(-0.5, 2.5);
  std::vector<PreImpact> states;
  for (int i = 0; i < count; ++i) {
    const Leg stance = i % 2 ? Leg::kOuter : Leg::kInner;
    const double a = angle(rng);
    const double off = model.parameters().leg(otherLeg(stance)).knee_offset_rad;
    Vector3 theta = footOnFloor(model, stance, Vector3(kPi + a, -a, -a - off));
    const double w2 = rate(rng);
    states.push_back({stance, theta, Vector3(0.5 + rate(rng) * 0.4, w2, w2)});
  }
  return states;
}
}  // namespace

TEST(HeelStrike, KeepsAngularMomentumAboutTheNewContactPoint) {
  for (const WalkerParameters& p : {uniformParameters(), robotParameters()}) {
    const WalkerModel model(p);
    for (const PreImpact& s : heelStrikeStates(model, 20)) {
      const Vector2 contact = model.swingTipPosition(s.stance, s.theta);
      ASSERT_NEAR(contact.y(), 0.0, 1e-12);
      ASSERT_LT(contact.x(), 0.0);
      const double before = model.angularMomentumAbout(s.stance, s.theta, s.omega, contact);
      const HeelStrikeResult r = model.heelStrike(s.stance, s.theta, s.omega);
      const double after = model.angularMomentumAbout(otherLeg(s.stance), r.theta_rad,
                                                      r.omega_conserved_radps, Vector2::Zero());
      EXPECT_NEAR(after, before, 1e-12 * std::abs(before));
      EXPECT_NEAR(r.step_vector_x_m, contact.x(), 1e-15);
    }
  }
}

TEST(HeelStrike, KeepsEveryGeneralizedMomentumOfTheNewCoordinates) {
  // p_j = dT/dq_j' in the new coordinates (pinned at the new contact), evaluated with the
  // pre-impact velocity field: sum over bodies of m v_b . dv_b/dq_j' + I w_b dw_b/dq_j'. The
  // impulse acts at the new contact only, so all three are kept.
  const WalkerModel model(robotParameters());
  for (const PreImpact& s : heelStrikeStates(model, 10)) {
    const HeelStrikeResult r = model.heelStrike(s.stance, s.theta, s.omega);
    const Leg new_stance = otherLeg(s.stance);
    const Vector3 p_after = model.massMatrix(new_stance, r.theta_rad) * r.omega_conserved_radps;
    Eigen::Matrix<double, 2, 4> velocity_before;
    model.bodyCentres(s.stance, s.theta, s.omega, nullptr, &velocity_before);
    const LegParameters& sl = model.parameters().leg(new_stance);
    const LegParameters& wl = model.parameters().leg(s.stance);
    const double mass[4] = {sl.shank.mass_kg, sl.thigh.mass_kg, wl.thigh.mass_kg, wl.shank.mass_kg};
    const double inertia[4] = {sl.shank.inertia_kgm2, sl.thigh.inertia_kgm2, wl.thigh.inertia_kgm2,
                               wl.shank.inertia_kgm2};
    const Vector4 rate_before(s.omega[0], s.omega[0], s.omega[1], s.omega[2]);
    for (int j = 0; j < 3; ++j) {
      Vector3 unit = Vector3::Zero();
      unit[j] = 1.0;
      Eigen::Matrix<double, 2, 4> velocity_unit;
      model.bodyCentres(new_stance, r.theta_rad, unit, nullptr, &velocity_unit);
      const Vector4 rate_unit(unit[0], unit[0], unit[1], unit[2]);
      double p = 0.0;
      for (int b = 0; b < 4; ++b)  // new body b is old body 3 - b
        p += mass[b] * velocity_unit.col(b).dot(velocity_before.col(3 - b)) +
             inertia[b] * rate_unit[b] * rate_before[3 - b];
      EXPECT_NEAR(p_after[j], p, 1e-12 * (1.0 + std::abs(p))) << "momentum of new theta" << j + 1;
    }
  }
}

TEST(HeelStrike, LosesEnergyAndTheRearFootLifts) {
  for (const WalkerParameters& p : {uniformParameters(), robotParameters()}) {
    const WalkerModel model(p);
    for (const PreImpact& s : heelStrikeStates(model, 20)) {
      const HeelStrikeResult r = model.heelStrike(s.stance, s.theta, s.omega);
      const double before = model.kineticEnergy(s.stance, s.theta, s.omega);
      const double after =
          model.kineticEnergy(otherLeg(s.stance), r.theta_rad, r.omega_conserved_radps);
      EXPECT_LE(after, before * (1.0 + 1e-14));
      // The configuration is continuous through the impact: the same bodies at the same angles.
      const Vector4 phi_before = model.bodyAngles(s.stance, s.theta);
      const Vector4 phi_after = model.bodyAngles(otherLeg(s.stance), r.theta_rad);
      for (int b = 0; b < 4; ++b) EXPECT_NEAR(phi_after[b], phi_before[3 - b], 1e-14);
    }
  }
}

TEST(HeelStrike, VelocityFactorScalesTheRates) {
  WalkerParameters p = robotParameters();
  p.heel_strike_velocity_factor = 0.94;
  const WalkerModel model(p);
  const PreImpact s = heelStrikeStates(model, 1).front();
  const HeelStrikeResult r = model.heelStrike(s.stance, s.theta, s.omega);
  EXPECT_TRUE(r.omega_radps.isApprox(0.94 * r.omega_conserved_radps, 1e-15));
}

TEST(KneeStrike, KeepsTheLockedCoordinatesMomentaAndLosesEnergy) {
  for (const WalkerParameters& p : {uniformParameters(), robotParameters()}) {
    const WalkerModel model(p);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (Leg stance : {Leg::kInner, Leg::kOuter})
      for (int i = 0; i < 10; ++i) {
        const double off = p.leg(otherLeg(stance)).knee_offset_rad;
        const Vector3 theta(kPi + 0.1 * u(rng), 0.3 * u(rng), 0.0);
        Vector3 th = theta;
        th[2] = th[1] - off;
        const Vector3 omega(0.5 + 0.3 * u(rng), 1.0 + u(rng), -3.0 + u(rng));
        const Vector3 after = model.kneeStrikeRates(stance, th, omega);
        EXPECT_DOUBLE_EQ(after[1], after[2]);
        const Matrix3 m = model.massMatrix(stance, th);
        const Vector3 pb = m * omega, pa = m * after;
        EXPECT_NEAR(pa[0], pb[0], 1e-12);
        EXPECT_NEAR(pa[1] + pa[2], pb[1] + pb[2], 1e-12);
        EXPECT_LE(model.kineticEnergy(stance, th, after), model.kineticEnergy(stance, th, omega));
      }
  }
}

}  // namespace walker_sim::test

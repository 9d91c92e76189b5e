// The joints' physics beyond the paper (docs/model.md, "Joint damping, hip friction and the hip
// rotor"): damping and friction only remove energy, and only where the joint moves; the rotor's
// reflected inertia conserves energy, has its closed form and keeps its momentum through the
// impacts; the knee stoppers and dampers belong to their legs. The URDF's <dynamics>:
// test_urdf_loader.cpp.
#include <gtest/gtest.h>

#include "test_support.h"

namespace walker_sim::test {
namespace {
HybridState continuousStart(const WalkerModel& model, Phase phase, Leg stance) {
  HybridState s;
  s.stance = stance;
  s.phase = phase;
  if (phase == Phase::kKneeFree) {
    s.theta_rad = Vector3(kPi - 0.15, 0.35, 0.9);
    s.omega_radps = Vector3(0.8, -1.5, 0.4);
  } else {
    const double off = model.parameters().leg(otherLeg(stance)).knee_offset_rad;
    s.theta_rad = Vector3(kPi - 0.1, -0.3, -0.3 - off);
    s.omega_radps = Vector3(1.0, 2.0, 2.0);
  }
  return s;
}

struct EnergyHistory {
  double start_j = 0.0, end_j = 0.0;
  double largest_rise_j = 0.0;  // between consecutive samples
  double dissipated_j = 0.0;    // integral of dissipatedPower (trapezoid)
};

// One second of a torque-free continuous phase (no events), sampled every 0.1 ms.
EnergyHistory energyHistory(const WalkerModel& model, const HybridState& start) {
  SimulatorOptions options;
  options.events = false;
  options.integrator.tolerance = 1e-12;
  Simulator sim(model, options);
  sim.reset(start);
  EnergyHistory h;
  h.start_j = h.end_j = totalEnergy(model, start);
  double last_power = model.dissipatedPower(start.stance, start.omega_radps), last_t = 0.0;
  sim.onSample(1e-4, [&](const HybridState& s, const SampleExtras&) {
    const double e = totalEnergy(model, s);
    const double power = model.dissipatedPower(s.stance, s.omega_radps);
    h.largest_rise_j = std::max(h.largest_rise_j, e - h.end_j);
    h.dissipated_j += 0.5 * (power + last_power) * (s.time_s - last_t);
    h.end_j = e;
    last_power = power;
    last_t = s.time_s;
  });
  sim.advanceTo(1.0);
  return h;
}

WalkerParameters withRotor(WalkerParameters p, double rotor_kgm2, double gear_ratio) {
  p.rotor_inertia_kgm2 = rotor_kgm2;
  p.hip_gear_ratio = gear_ratio;
  return p;
}

// The paper's law T2 = -k theta3 in phase 1 (ground truth), none in phase 2.
class ShankFeedback : public TorqueSource {
 public:
  explicit ShankFeedback(double k) : k_(k) {}
  double hipTorqueNm(const TorqueQuery& q) override {
    const double t2 = q.phase == Phase::kKneeFree ? -k_ * q.theta_rad[2] : 0.0;
    return WalkerModel::hipMotorTorque(q.stance, t2);
  }

 private:
  double k_;
};

}  // namespace

TEST(JointDissipation, DampingAndFrictionRemoveEnergyOnlyWhereTheJointMoves) {
  // k = 0, level floor. The energy lost equals the integral of the dissipated power; a knee
  // damper works only on the swing knee while it is free, and only the swing leg's damper.
  struct Case {
    const char* name;
    double hip_damping, inner_knee, outer_knee, hip_friction;
  };
  const Case cases[] = {{"hip damping", 0.05, 0, 0, 0},
                        {"inner knee damping", 0, 0.3, 0, 0},
                        {"outer knee damping", 0, 0, 0.3, 0},
                        {"hip friction", 0, 0, 0, 0.05},
                        {"all", 0.05, 0.2, 0.3, 0.05}};
  for (const Case& c : cases)
    for (Leg stance : {Leg::kInner, Leg::kOuter})
      for (Phase phase : {Phase::kKneeFree, Phase::kKneeLocked}) {
        WalkerParameters p = conservative(robotParameters());
        p.hip_damping_nms = c.hip_damping;
        p.leg(Leg::kInner).knee_damping_nms = c.inner_knee;
        p.leg(Leg::kOuter).knee_damping_nms = c.outer_knee;
        p.hip_friction_nm = c.hip_friction;
        const WalkerModel model(p);
        const EnergyHistory h = energyHistory(model, continuousStart(model, phase, stance));
        const double swing_knee = p.leg(otherLeg(stance)).knee_damping_nms;
        const bool dissipates = c.hip_damping > 0.0 || c.hip_friction > 0.0 ||
                                (phase == Phase::kKneeFree && swing_knee > 0.0);
        const std::string where = std::string(c.name) + ", " + legName(stance) + " stance, " +
                                  (phase == Phase::kKneeFree ? "knee free" : "knee locked");
        EXPECT_LT(h.largest_rise_j, 1e-9) << where;
        EXPECT_NEAR(h.start_j - h.end_j, h.dissipated_j, 2e-6) << where;
        if (dissipates)
          EXPECT_GT(h.start_j - h.end_j, 0.01) << where;
        else
          EXPECT_NEAR(h.end_j, h.start_j, 1e-8) << where;
      }
}

TEST(HipRotor, ReflectedInertiaConservesEnergyWithoutTorqueOrDamping) {
  for (Leg stance : {Leg::kInner, Leg::kOuter})
    for (Phase phase : {Phase::kKneeFree, Phase::kKneeLocked}) {
      const WalkerModel bare(conservative(robotParameters()));
      const WalkerModel model(withRotor(conservative(robotParameters()), 5e-4, 10.0));
      const HybridState start = continuousStart(model, phase, stance);
      const EnergyHistory h = energyHistory(model, start);
      EXPECT_NEAR(h.end_j, h.start_j, 1e-9 * std::abs(h.start_j));
      EXPECT_GT(model.rotorKineticEnergy(start.omega_radps), 0.01);
      // The rotor changes the motion: its inertia is in the equations, not only in the energy.
      SimulatorOptions options;
      options.events = false;
      Simulator with(model, options), without(bare, options);
      with.reset(start);
      without.reset(start);
      with.advanceTo(0.3);
      without.advanceTo(0.3);
      EXPECT_GT((with.state().omega_radps - without.state().omega_radps).norm(), 0.01);
    }
}

TEST(HipRotor, ReflectedInertiaMatchesItsClosedForm) {
  // T_rotor = 1/2 n^2 J_r (theta2' - theta1')^2, so M gains n^2 J_r e e^T with e = (-1, 1, 0),
  // and (Sherman-Morrison) the hip's effective inertia 1 / (e^T M^-1 e), read off the relative
  // hip acceleration that a unit swing torque T2 causes, grows by exactly n^2 J_r, knee free or
  // locked (e = (-1, 1) in the locked coordinates).
  const double rotor = 3e-4, gear = 7.0, reflected = gear * gear * rotor;
  const WalkerModel bare(conservative(robotParameters()));
  const WalkerModel model(withRotor(conservative(robotParameters()), rotor, gear));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix3 e_et = Matrix3::Zero();
  e_et << 1, -1, 0, -1, 1, 0, 0, 0, 0;
  auto hipResponse = [](const WalkerModel& m, Leg stance, Phase phase, const Vector3& theta,
                        const Vector3& omega) {
    const double unit_t2 = WalkerModel::hipMotorTorque(stance, 1.0);
    const Vector3 a1 = m.accelerations(stance, phase, theta, omega, unit_t2);
    const Vector3 a0 = m.accelerations(stance, phase, theta, omega, 0.0);
    return (a1[1] - a1[0]) - (a0[1] - a0[0]);
  };
  for (Leg stance : {Leg::kInner, Leg::kOuter})
    for (int i = 0; i < 10; ++i) {
      const Vector3 theta(kPi + 0.2 * u(rng), 0.4 * u(rng), 0.6 * u(rng));
      const Vector3 omega(u(rng), 2.0 * u(rng), 3.0 * u(rng));
      const double hip_rate = omega[1] - omega[0];
      EXPECT_NEAR(
          model.kineticEnergy(stance, theta, omega) - bare.kineticEnergy(stance, theta, omega),
          0.5 * reflected * hip_rate * hip_rate, 1e-13);
      EXPECT_NEAR(model.rotorKineticEnergy(omega), 0.5 * reflected * hip_rate * hip_rate, 1e-15);
      const Matrix3 added = model.massMatrix(stance, theta) - bare.massMatrix(stance, theta);
      EXPECT_LT((added - reflected * e_et).cwiseAbs().maxCoeff(), 1e-15);
      for (Phase phase : {Phase::kKneeFree, Phase::kKneeLocked}) {
        const Vector3 w = phase == Phase::kKneeFree ? omega : Vector3(omega[0], omega[1], omega[1]);
        const double inertia = 1.0 / hipResponse(model, stance, phase, theta, w);
        const double inertia_bare = 1.0 / hipResponse(bare, stance, phase, theta, w);
        EXPECT_NEAR(inertia - inertia_bare, reflected, 1e-12);
      }
    }
}

TEST(HipRotor, ItsMomentumIsKeptThroughHeelAndKneeStrike) {
  // The generalized momenta the impacts keep include the rotor's n^2 J_r (theta2' - theta1') on
  // the thighs' coordinates; it carries no angular momentum (it turns with the relative hip rate
  // only), so the angular momentum about the new contact point is the bodies' alone.
  const double reflected = 100.0 * 5e-4;
  const WalkerModel model(withRotor(robotParameters(), 5e-4, 10.0));
  const WalkerModel bare(robotParameters());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.08, 0.3), rate(-0.5, 2.5);
  for (int i = 0; i < 20; ++i) {
    const Leg stance = i % 2 ? Leg::kOuter : Leg::kInner;
    const Leg new_stance = otherLeg(stance);
    const double a = angle(rng), off = model.parameters().leg(new_stance).knee_offset_rad;
    const Vector3 theta = footOnFloor(model, stance, Vector3(kPi + a, -a, -a - off));
    const double w2 = rate(rng);
    const Vector3 omega(0.5 + 0.4 * rate(rng), w2, w2);
    const Vector2 contact = model.swingTipPosition(stance, theta);
    const HeelStrikeResult r = model.heelStrike(stance, theta, omega);
    EXPECT_NEAR(model.angularMomentumAbout(new_stance, r.theta_rad, r.omega_conserved_radps,
                                           Vector2::Zero()),
                model.angularMomentumAbout(stance, theta, omega, contact), 1e-12);
    // The bodies' generalized momenta in the new coordinates at the pre-impact motion (the
    // rotor-free model's heel strike conserves them), plus the rotor's.
    const HeelStrikeResult rb = bare.heelStrike(stance, theta, omega);
    Vector3 momentum = bare.massMatrix(new_stance, rb.theta_rad) * rb.omega_conserved_radps;
    const double new_hip_rate = omega[0] - omega[1];  // new swing thigh minus new stance thigh
    momentum += reflected * new_hip_rate * Vector3(-1.0, 1.0, 0.0);
    const Vector3 after = model.massMatrix(new_stance, r.theta_rad) * r.omega_conserved_radps;
    EXPECT_LT((after - momentum).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT((r.omega_conserved_radps - rb.omega_conserved_radps).norm(), 1e-4);
    EXPECT_LE(model.kineticEnergy(new_stance, r.theta_rad, r.omega_conserved_radps),
              model.kineticEnergy(stance, theta, omega));

    // Knee strike: the momenta of theta1 and of the locked swing leg, the rotor's included.
    const Vector3 th(kPi + 0.1 * a, 0.2 - a, 0.2 - a - off);
    const Vector3 before(0.6, 1.0 + w2, -2.0 - w2);
    const Vector3 knee_after = model.kneeStrikeRates(stance, th, before);
    auto momenta = [&](const Vector3& w) {
      const Vector3 p =
          bare.massMatrix(stance, th) * w + reflected * (w[1] - w[0]) * Vector3(-1.0, 1.0, 0.0);
      return Vector2(p[0], p[1] + p[2]);
    };
    EXPECT_LT((momenta(knee_after) - momenta(before)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_GT((knee_after - bare.kneeStrikeRates(stance, th, before)).norm(), 1e-3);
  }
}

TEST(KneeStoppers, EachLegsOffsetAndDamperGoWithItsLeg) {
  // Equal legs but for their knees: swapping the inner and outer knees and the stance leg gives
  // the same walk (events, times, states); each knee locks at its own offset.
  WalkerParameters a = WalkerParameters::paperUniform();
  a.leg(Leg::kInner).knee_offset_rad = 0.03;
  a.leg(Leg::kOuter).knee_offset_rad = 0.01;
  a.leg(Leg::kInner).knee_damping_nms = 0.1;
  a.leg(Leg::kOuter).knee_damping_nms = 0.2;
  WalkerParameters b = a;
  std::swap(b.legs[0], b.legs[1]);
  struct Walk {
    std::vector<GaitEventRecord> events;
    std::vector<double> locked_knee_rad;  // theta3 - theta2 just after each knee strike
    std::vector<double> swing_offset_rad;
  };
  auto walk = [](const WalkerParameters& p, Leg stance) {
    const WalkerModel model(p);
    ShankFeedback law(6.0);
    Simulator sim(model);
    sim.setTorqueSource(&law);
    Walk w;
    sim.onEvent([&](const GaitEventRecord& e) {
      w.events.push_back(e);
      if (e.type != EventType::kKneeStrike) return;
      w.locked_knee_rad.push_back(sim.state().theta_rad[2] - sim.state().theta_rad[1]);
      w.swing_offset_rad.push_back(p.leg(otherLeg(e.stance)).knee_offset_rad);
    });
    sim.reset(paperInitialState(model, 0.22, stance));
    sim.advanceSteps(4);
    return w;
  };
  const Walk wa = walk(a, Leg::kInner);
  const Walk wb = walk(b, Leg::kOuter);
  int heel_strikes = 0;
  for (const GaitEventRecord& e : wa.events) heel_strikes += e.type == EventType::kHeelStrike;
  ASSERT_GE(heel_strikes, 2);
  ASSERT_EQ(wa.events.size(), wb.events.size());
  for (size_t i = 0; i < wa.events.size(); ++i) {
    EXPECT_EQ(wa.events[i].type, wb.events[i].type) << i;
    EXPECT_NE(wa.events[i].stance, wb.events[i].stance) << i;
    EXPECT_NEAR(wa.events[i].time_s, wb.events[i].time_s, 1e-12) << i;
    EXPECT_LT((wa.events[i].omega_after_radps - wb.events[i].omega_after_radps).norm(), 1e-10);
  }
  ASSERT_GE(wa.locked_knee_rad.size(), 2u);
  for (size_t i = 0; i < wa.locked_knee_rad.size(); ++i)
    EXPECT_NEAR(wa.locked_knee_rad[i], -wa.swing_offset_rad[i], 1e-15) << i;
  EXPECT_NE(wa.swing_offset_rad[0], wa.swing_offset_rad[1]);
}

}  // namespace walker_sim::test

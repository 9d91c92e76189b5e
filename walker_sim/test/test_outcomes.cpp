// Every outcome a user must be told about, each triggered by a constructed case and reported
// with its time and state; failures stop the walker until reset.
#include <gtest/gtest.h>

#include "test_support.h"

namespace walker_sim::test {
namespace {
struct Outcome {
  std::vector<GaitEventRecord> events;
  bool stopped = false;
  EventType reason = EventType::kHeelStrike;
  HybridState final_state;

  int count(EventType type) const {
    return static_cast<int>(std::count_if(
        events.begin(), events.end(), [type](const GaitEventRecord& e) { return e.type == type; }));
  }
  const GaitEventRecord* first(EventType type) const {
    for (const auto& e : events)
      if (e.type == type) return &e;
    return nullptr;
  }
};

Outcome simulate(const WalkerModel& model, const HybridState& start, TorqueSource* source,
                 double duration_s, SimulatorOptions options = SimulatorOptions()) {
  Simulator sim(model, options);
  sim.setTorqueSource(source);
  Outcome run;
  sim.onEvent([&](const GaitEventRecord& e) { run.events.push_back(e); });
  sim.reset(start);
  sim.advanceTo(duration_s);
  run.stopped = sim.stopped();
  run.reason = sim.stopReason();
  run.final_state = sim.state();
  return run;
}

HybridState lockedKnee(double theta1, double theta2, const Vector3& omega) {
  HybridState s;
  s.phase = Phase::kKneeLocked;
  s.theta_rad = Vector3(theta1, theta2, theta2);
  s.omega_radps = omega;
  return s;
}
}  // namespace

TEST(Outcomes, ScuffStopsTheWalker) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(3.0));
  const Outcome run = simulate(model, paperInitialState(model, 0.14), &law, 20.0);
  ASSERT_TRUE(run.stopped);
  EXPECT_EQ(run.reason, EventType::kScuff);
  const GaitEventRecord* scuff = run.first(EventType::kScuff);
  ASSERT_NE(scuff, nullptr);
  EXPECT_NEAR(model.swingTipPosition(scuff->stance, scuff->theta_rad).y(), 0.0, 1e-10);
  EXPECT_NEAR(run.final_state.time_s, scuff->time_s, 1e-15);
  // Stopped: advancing further changes nothing.
  EXPECT_EQ(run.count(EventType::kScuff), 1);
}

TEST(Outcomes, ScuffDetectionCanBeSwitchedOff) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(3.0));
  SimulatorOptions options;
  options.detect_scuff = false;
  const Outcome run = simulate(model, paperInitialState(model, 0.14), &law, 20.0, options);
  EXPECT_EQ(run.count(EventType::kScuff), 0);
  EXPECT_GE(run.count(EventType::kHeelStrike), 2);
}

TEST(Outcomes, FallForward) {
  const WalkerModel model(uniformParameters());
  const Outcome run =
      simulate(model, lockedKnee(kPi + 0.15, 0.6, Vector3(2.5, 6, 6)), nullptr, 5.0);
  ASSERT_TRUE(run.stopped);
  EXPECT_EQ(run.reason, EventType::kFallForward);
  const GaitEventRecord* fall = run.first(EventType::kFallForward);
  ASSERT_NE(fall, nullptr);
  EXPECT_NEAR(model.hipPosition(fall->stance, fall->theta_rad).y(), 0.7 * 0.8, 1e-9);
}

TEST(Outcomes, FallBackward) {
  const WalkerModel model(uniformParameters());
  const Outcome run =
      simulate(model, lockedKnee(kPi - 0.15, -0.6, Vector3(-2.5, -6, -6)), nullptr, 5.0);
  ASSERT_TRUE(run.stopped);
  EXPECT_EQ(run.reason, EventType::kFallBackward);
  EXPECT_EQ(run.count(EventType::kFallBackward), 1);
}

TEST(Outcomes, LiftingFootThatDoesNotLift) {
  const WalkerModel model(uniformParameters());
  // The front foot lands while the straight swing leg still swings backward and the stance leg
  // has stopped: the impulse drives the rear foot into the floor.
  const Outcome run =
      simulate(model, lockedKnee(kPi + 0.15, -0.16, Vector3(0.0, 2.0, 2.0)), nullptr, 1.0);
  ASSERT_TRUE(run.stopped);
  EXPECT_EQ(run.reason, EventType::kFootDidNotLift);
  EXPECT_EQ(run.count(EventType::kHeelStrike), 1);
  const GaitEventRecord* e = run.first(EventType::kFootDidNotLift);
  ASSERT_NE(e, nullptr);
  EXPECT_LE(model.swingTipVelocity(e->stance, e->theta_rad, e->omega_before_radps).y(), 0.0);
  EXPECT_NEAR(model.swingTipPosition(e->stance, e->theta_rad).y(), 0.0, 1e-10);
}

TEST(Outcomes, StepTimeout) {
  const WalkerModel model(uniformParameters());
  SimulatorOptions options;
  options.max_step_duration_s = 0.1;
  SelfExcitationTorque law(model, lawConfig(6.0));
  const Outcome run = simulate(model, paperInitialState(model, 0.22), &law, 5.0, options);
  ASSERT_TRUE(run.stopped);
  EXPECT_EQ(run.reason, EventType::kStepTimeout);
  EXPECT_NEAR(run.final_state.time_s, 0.1, 1e-12);
}

TEST(Outcomes, StanceKneeUnloadsBrieflyAfterHeelStrikeWithoutOffset) {
  // Fig. 7: with phi_off = 0 the support knee's torque is positive for < 0.1 s after heel strike.
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  const Outcome run = simulate(model, paperInitialState(model, 0.22), &law, 8.0);
  ASSERT_FALSE(run.stopped);
  int checked = 0;
  for (size_t i = 0; i + 1 < run.events.size(); ++i) {
    const GaitEventRecord& e = run.events[i];
    if (e.type != EventType::kStanceKneeUnload || e.step_index < 2) continue;
    const auto reload = std::find_if(
        run.events.begin() + i, run.events.end(),
        [](const GaitEventRecord& r) { return r.type == EventType::kStanceKneeReload; });
    ASSERT_NE(reload, run.events.end());
    EXPECT_GT(reload->time_s - e.time_s, 0.0);
    EXPECT_LT(reload->time_s - e.time_s, 0.1);
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Outcomes, KneeOffsetShiftsTheStanceKneeTorqueDown) {
  // Fig. 7: on the gait of the offset-free model, the support knee's stopper torque computed with a
  // 2 degree offset is lower everywhere than without it.
  const WalkerModel model(uniformParameters());
  WalkerParameters p = uniformParameters();
  for (auto& leg : p.legs) leg.knee_offset_rad = 2.0 * kPi / 180.0;
  const WalkerModel offset(p);
  SelfExcitationTorque law(model, lawConfig(6.0));
  Simulator sim(model);
  sim.setTorqueSource(&law);
  sim.reset(paperInitialState(model, 0.22));
  sim.advanceSteps(20);
  double max_without = -1e9, max_with = -1e9;
  int samples = 0;
  sim.onSample(0.002, [&](const HybridState& s, const SampleExtras& x) {
    // The same motion, with the stance shank 2 degrees past the thigh.
    const double with =
        offset.kneeTorques(s.stance, s.phase, s.theta_rad, s.omega_radps, x.hip_torque_nm)
            .stance_nm;
    EXPECT_LT(with, x.knee_torques.stance_nm);
    max_without = std::max(max_without, x.knee_torques.stance_nm);
    max_with = std::max(max_with, with);
    ++samples;
  });
  sim.advanceSteps(2);
  EXPECT_GT(samples, 500);
  EXPECT_GT(max_without, 0.0);  // unloads briefly without the offset
  EXPECT_LT(max_with, 0.0);     // loaded over the whole step with it
  RecordProperty("max_stance_knee_torque_offset0_nm", std::to_string(max_without));
  RecordProperty("max_stance_knee_torque_offset2deg_nm", std::to_string(max_with));
  std::printf("max stance knee torque: %.4f N m without offset, %.4f N m with 2 deg\n", max_without,
              max_with);
}

TEST(Outcomes, SwingKneeUnloadsUnderAHipTorqueInPhase2) {
  const WalkerModel model(uniformParameters());
  HeldTorque torque;
  torque.set(8.0);  // inner stance: T2 = -8 N m pulls the locked swing leg's thigh forward
  const Outcome run =
      simulate(model, lockedKnee(kPi - 0.1, -0.25, Vector3(0.8, 1.0, 1.0)), &torque, 0.2);
  ASSERT_GE(run.count(EventType::kSwingKneeUnload), 1);
  const GaitEventRecord* e = run.first(EventType::kSwingKneeUnload);
  EXPECT_GT(
      model.kneeTorques(e->stance, Phase::kKneeLocked, e->theta_rad, e->omega_before_radps, 8.0)
          .swing_nm,
      0.0);
  torque.set(0.0);
  const Outcome quiet =
      simulate(model, lockedKnee(kPi - 0.1, -0.25, Vector3(0.8, 1.0, 1.0)), &torque, 0.1);
  EXPECT_EQ(quiet.count(EventType::kSwingKneeUnload), 0);
}

TEST(Events, AreLocatedOnTheirSurfaces) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  SimulatorOptions options;
  const Outcome run = simulate(model, paperInitialState(model, 0.22), &law, 3.0, options);
  int knee = 0, heel = 0;
  for (const auto& e : run.events) {
    if (e.type == EventType::kHeelStrike) {
      EXPECT_NEAR(model.swingTipPosition(e.stance, e.theta_rad).y(), 0.0, 1e-10);
      ++heel;
    }
    if (e.type == EventType::kKneeStrike) {
      EXPECT_NEAR(e.omega_after_radps[1], e.omega_after_radps[2], 1e-15);
      EXPECT_NEAR(e.theta_rad[2] - e.theta_rad[1], 0.0, 1e-10);  // the knee angle at the event
      ++knee;
    }
  }
  EXPECT_GE(heel, 1);
  EXPECT_GE(knee, 1);
}

}  // namespace walker_sim::test

// The event table (events.h). On the k = 6 gait of the uniform model every event the simulator
// reports lies where its guard in the table crosses zero (within 1e-12 s, in the table's
// direction), and at the time the simulator located it before the table existed (HEAD fe65563's
// figures below, to 1e-12 s).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "test_support.h"

namespace walker_sim::test {
namespace {
struct Located {
  EventType type;
  double time_s;
};

// HEAD fe65563: paperInitialState(0.22), 20 steps, then the events of 2 more steps.
const std::vector<Located> kHeadAdaptive = {
    {EventType::kStanceKneeUnload, 13.018215586199505},
    {EventType::kStanceKneeReload, 13.073658463669984},
    {EventType::kKneeStrike, 13.425227874851021},
    {EventType::kHeelStrike, 13.673394724666881},
    {EventType::kStanceKneeUnload, 13.673394724666881},
    {EventType::kStanceKneeReload, 13.728816853869866},
    {EventType::kKneeStrike, 14.080391963919418},
    {EventType::kHeelStrike, 14.328407087954995},
};
const std::vector<Located> kHeadFixedStep = {
    {EventType::kStanceKneeUnload, 13.018215586709163},
    {EventType::kStanceKneeReload, 13.073658464178918},
    {EventType::kKneeStrike, 13.425227875358226},
    {EventType::kHeelStrike, 13.673394725199044},
    {EventType::kStanceKneeUnload, 13.673394725199044},
    {EventType::kStanceKneeReload, 13.728816854402293},
    {EventType::kKneeStrike, 14.080391964449495},
    {EventType::kHeelStrike, 14.328407088514213},
};

std::vector<GaitEventRecord> gaitEvents(const WalkerModel& model, SelfExcitationTorque* law,
                                        IntegratorKind kind) {
  SimulatorOptions options;
  options.integrator.kind = kind;
  Simulator sim(model, options);
  sim.setTorqueSource(law);
  sim.reset(paperInitialState(model, 0.22));
  sim.advanceSteps(20);
  std::vector<GaitEventRecord> events;
  sim.onEvent([&](const GaitEventRecord& e) { events.push_back(e); });
  EXPECT_EQ(sim.advanceSteps(2), 2);
  return events;
}

// The guards of the table at a state, and the state moved by dt along the flow (first order).
GuardValues guardsAt(const WalkerModel& model, SelfExcitationTorque* law, Leg stance, Phase phase,
                     double t, const Vector3& theta0, const Vector3& omega0, double dt) {
  const double tau0 = law->hipTorqueNm(TorqueQuery{t, phase, stance, theta0, omega0});
  const Vector3 accel = model.accelerations(stance, phase, theta0, omega0, tau0);
  const Vector3 theta = theta0 + dt * omega0;
  const Vector3 omega = omega0 + dt * accel;
  const double tau = law->hipTorqueNm(TorqueQuery{t + dt, phase, stance, theta, omega});
  const GuardContext context{stance, phase, 0.0, 0.7, 5.0};
  GuardValues g;
  guardValues(model, context, t + dt, theta, model.eventKinematics(stance, theta, omega),
              model.kneeTorques(stance, phase, theta, omega, tau), &g);
  return g;
}

void checkAgainstTable(IntegratorKind kind, const std::vector<Located>& head) {
  const WalkerModel model(uniformParameters());
  SelfExcitationTorque law(model, lawConfig(6.0));
  const std::vector<GaitEventRecord> events = gaitEvents(model, &law, kind);
  ASSERT_EQ(events.size(), head.size());
  Phase phase = Phase::kKneeFree;
  double phase_start = head.front().time_s;  // the state after 20 steps, just after heel strike
  int checked = 0;
  for (size_t i = 0; i < events.size(); ++i) {
    const GaitEventRecord& e = events[i];
    EXPECT_EQ(e.type, head[i].type) << i;
    EXPECT_NEAR(e.time_s, head[i].time_s, 1e-12) << i << " " << eventName(e.type);
    const EventGuard guard = guardOf(e.type);
    ASSERT_LT(guard, kGuardCount) << eventName(e.type);
    if (e.time_s == phase_start) {
      // Reported as the phase starts: the reset (heel strike, or the start state) left the
      // knee unloaded, so the guard is already past zero there.
      EXPECT_TRUE(e.type == EventType::kStanceKneeUnload || e.type == EventType::kSwingKneeUnload)
          << eventName(e.type) << " at " << e.time_s;
      const GuardValues at =
          guardsAt(model, &law, e.stance, phase, e.time_s, e.theta_rad, e.omega_before_radps, 0.0);
      EXPECT_GT(at[guard], 0.0) << eventName(e.type) << " at " << e.time_s;
      ++checked;
      continue;
    }
    const double dt = 1e-12;
    const GuardValues before =
        guardsAt(model, &law, e.stance, phase, e.time_s, e.theta_rad, e.omega_before_radps, -dt);
    const GuardValues after =
        guardsAt(model, &law, e.stance, phase, e.time_s, e.theta_rad, e.omega_before_radps, dt);
    EXPECT_TRUE(crosses(before[guard], after[guard], kGuards[guard].direction))
        << eventName(e.type) << " at " << e.time_s << ": " << kGuards[guard].name << " "
        << before[guard] << " -> " << after[guard];
    if (e.type == EventType::kStanceKneeUnload || e.type == EventType::kSwingKneeUnload)
      EXPECT_GT(after[guard], 0.0);
    if (e.type == EventType::kStanceKneeReload || e.type == EventType::kSwingKneeReload)
      EXPECT_LE(after[guard], 0.0);
    ++checked;
    if (e.type == EventType::kKneeStrike) phase = Phase::kKneeLocked;
    if (e.type == EventType::kHeelStrike) {
      phase = Phase::kKneeFree;
      phase_start = e.time_s;
    }
  }
  EXPECT_EQ(checked, 8);  // per step: knee strike, heel strike, stance knee unload and reload
}
}  // namespace

TEST(EventTable, GuardsCrossZeroWhereTheAdaptiveSimulatorLocatedTheEvents) {
  checkAgainstTable(IntegratorKind::kAdaptive, kHeadAdaptive);
}

TEST(EventTable, GuardsCrossZeroWhereTheFixedStepSimulatorLocatedTheEvents) {
  checkAgainstTable(IntegratorKind::kFixedStep, kHeadFixedStep);
}

TEST(EventTable, ImpactsAndFailuresHaveTheirGuards) {
  EXPECT_EQ(guardOf(EventType::kKneeStrike), kKneeGuard);
  EXPECT_EQ(guardOf(EventType::kHeelStrike), kTipGuard);
  EXPECT_EQ(guardOf(EventType::kScuff), kTipGuard);
  EXPECT_EQ(guardOf(EventType::kFallForward), kFallGuard);
  EXPECT_EQ(guardOf(EventType::kStepTimeout), kTimeoutGuard);
  for (int g = 0; g < kGuardCount; ++g) {
    // Impacts and failures end the continuous phase; the monitors do not.
    const bool monitor = g == kTipRateGuard || g == kStanceKneeGuard || g == kSwingKneeGuard;
    EXPECT_EQ(kGuards[g].terminal, !monitor) << kGuards[g].name;
  }
}

// Every event type has a name of its own, the failure set is the one the suite documents
// (GaitEvent.msg; walker_msgs.conventions.FAILURES in Python), and a value past the last type is
// "unknown" and no failure.
TEST(EventTable, EveryTypeIsNamedAndClassified) {
  std::set<std::string> names;
  for (int t = 0; t < kEventTypeCount; ++t) {
    const std::string name = eventName(static_cast<EventType>(t));
    EXPECT_NE(name, "unknown") << t;
    EXPECT_TRUE(names.insert(name).second) << name;
  }
  EXPECT_EQ(eventName(EventType::kIntegrationFailed), std::string("integration failed"));
  EXPECT_EQ(eventName(static_cast<EventType>(kEventTypeCount)), std::string("unknown"));
  const std::set<EventType> failures = {EventType::kScuff,        EventType::kFallForward,
                                        EventType::kFallBackward, EventType::kFootDidNotLift,
                                        EventType::kStepTimeout,  EventType::kIntegrationFailed};
  for (int t = 0; t <= kEventTypeCount; ++t) {
    const EventType type = static_cast<EventType>(t);
    EXPECT_EQ(isFailure(type), failures.count(type) == 1) << t;
  }
  static_assert(isFailure(EventType::kIntegrationFailed) && !isFailure(EventType::kHeelStrike));
}
}  // namespace walker_sim::test

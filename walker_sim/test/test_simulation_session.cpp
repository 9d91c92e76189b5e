// The simulation node's session without a master: its states (waiting for a command, walking,
// fallen, stopped; a pause on top), the command timeout, the plant's torque limit, a fall with
// and without the auto reset, a failed integration and a reset from each state. Every tick is
// driven by hand (no clock, no sleeps).
#include <gtest/gtest.h>
#include <walker_sim/simulation_session.h>
#include <walker_sim/urdf_loader.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

using namespace walker_sim;

namespace {
constexpr double kTick_s = 0.001;

class SessionTest : public testing::Test {
 protected:
  SessionTest()
      : model_(loadWalkerFromUrdfFile(std::string(WALKER_URDF_DIR) + "/walker_uniform.urdf")),
        start_(paperInitialState(model_, 0.22, Leg::kInner)) {}

  // A session as the node builds it (RK4 at 0.25 ms, 1 ms ticks), reset to the start, with its
  // tick 0 (the initial state) done.
  SimulationSession& make(SessionOptions options = SessionOptions()) {
    options.period_ns = 1000000;
    SimulatorOptions sim;
    sim.integrator.kind = IntegratorKind::kFixedStep;
    sim.integrator.fixed_step_s = 0.00025;
    session_ = std::make_unique<SimulationSession>(model_, sim, options, start_);
    std::string message;
    EXPECT_TRUE(session_->resetToInitialState(&message)) << message;
    session_->advance(TickCommand());
    return *session_;
  }

  static TickCommand command(double torque_nm, double age_s = 0.0) {
    TickCommand c;
    c.valid = true;
    c.torque_nm = torque_nm;
    c.age_s = age_s;
    return c;
  }

  // Ticks with a fresh zero command until the walker falls (the uniform model cannot walk on a
  // flat floor without a hip torque); the tick's outcome, or a failed test after 10 s.
  TickOutcome tickUntilFallen(SimulationSession& s) {
    for (int i = 0; i < 10000; ++i) {
      s.nextTick();
      const TickOutcome o = s.advance(command(0.0));
      if (s.state() == SessionState::kFallen) return o;
    }
    ADD_FAILURE() << "the walker did not fall within 10 s";
    return TickOutcome();
  }

  WalkerModel model_;
  HybridState start_;
  std::unique_ptr<SimulationSession> session_;
};

SessionOptions waitingForCommand() {
  SessionOptions o;
  o.wait_for_command = true;
  return o;
}
}  // namespace

TEST_F(SessionTest, WaitsForTheFirstFreshCommandThenWalks) {
  SimulationSession& s = make(waitingForCommand());
  EXPECT_EQ(s.state(), SessionState::kWaitingForCommand);
  EXPECT_TRUE(s.frozen());
  for (int i = 0; i < 5; ++i) {
    s.nextTick();
    const TickOutcome o = s.advance(TickCommand());  // no command yet
    EXPECT_FALSE(o.advanced);
    EXPECT_EQ(o.command, CommandStatus::kNotRead);
  }
  EXPECT_EQ(s.walkerState().time_s, 0.0);  // the start pose is held
  s.nextTick();
  const TickOutcome o = s.advance(command(1.5));
  EXPECT_EQ(s.state(), SessionState::kWalking);
  EXPECT_EQ(o.command, CommandStatus::kFresh);
  EXPECT_TRUE(o.advanced);
  EXPECT_EQ(o.torque_nm, 1.5);
  // The core starts where it waited: its clock runs behind the tick clock by the wait.
  EXPECT_NEAR(s.walkerState().time_s, kTick_s, 1e-12);
  EXPECT_NEAR(s.timeS(), 6 * kTick_s, 1e-12);
  EXPECT_NE(s.walkerState().theta_rad, start_.theta_rad);
}

TEST_F(SessionTest, WithoutWaitingItWalksFromTheStart) {
  SimulationSession& s = make();
  EXPECT_EQ(s.state(), SessionState::kWalking);
  EXPECT_FALSE(s.frozen());
  s.nextTick();
  EXPECT_TRUE(s.advance(TickCommand()).advanced);  // zero torque, but it moves
  EXPECT_NEAR(s.walkerState().time_s, kTick_s, 1e-12);
}

TEST_F(SessionTest, TheTickAfterAResetIgnoresTheCommand) {
  SimulationSession& s = make(waitingForCommand());
  std::string message;
  ASSERT_TRUE(s.reset(start_, &message)) << message;
  // An answer to a state before the reset must not act after it (nor end the wait).
  s.nextTick();
  const TickOutcome o = s.advance(command(3.0));
  EXPECT_EQ(o.command, CommandStatus::kNotRead);
  EXPECT_EQ(o.torque_nm, 0.0);
  EXPECT_EQ(s.state(), SessionState::kWaitingForCommand);
  s.nextTick();
  EXPECT_EQ(s.advance(command(3.0)).torque_nm, 3.0);
  EXPECT_EQ(s.state(), SessionState::kWalking);
}

TEST_F(SessionTest, PauseHoldsTheCoreAndResumeGoesOn) {
  SimulationSession& s = make();
  s.nextTick();
  s.advance(command(0.0));
  std::string message;
  EXPECT_FALSE(s.resume(&message));
  EXPECT_EQ(message, "was not paused");
  EXPECT_TRUE(s.pause(&message));
  EXPECT_EQ(message, "paused at t = 0.001000 s");
  EXPECT_FALSE(s.pause(&message));
  EXPECT_EQ(message, "already paused");
  EXPECT_TRUE(s.paused());
  EXPECT_EQ(s.state(), SessionState::kWalking);  // a hold on top of the state
  const HybridState held = s.walkerState();
  for (int i = 0; i < 3; ++i) {
    s.nextTick();
    const TickOutcome o = s.advance(command(2.0));
    EXPECT_FALSE(o.advanced);
    EXPECT_EQ(o.torque_nm, 2.0);  // the command is taken; the core does not move
  }
  EXPECT_EQ(s.walkerState().time_s, held.time_s);
  EXPECT_EQ(s.walkerState().theta_rad, held.theta_rad);
  EXPECT_TRUE(s.resume(&message));
  EXPECT_EQ(message, "resumed at t = 0.004000 s");
  s.nextTick();
  EXPECT_TRUE(s.advance(command(0.0)).advanced);
  // The core goes on from where it was held: one tick further, not four.
  EXPECT_NEAR(s.walkerState().time_s, held.time_s + kTick_s, 1e-12);
}

TEST_F(SessionTest, ACommandTimeoutGivesZeroTorqueUntilCommandsComeAgain) {
  SessionOptions options;
  options.command_timeout_s = 0.02;
  SimulationSession& s = make(options);
  s.nextTick();
  EXPECT_EQ(s.advance(command(4.0, 0.02)).torque_nm, 4.0);  // at the limit: still obeyed
  s.nextTick();
  TickOutcome o = s.advance(command(4.0, 0.021));
  EXPECT_EQ(o.torque_nm, 0.0);
  EXPECT_EQ(o.command, CommandStatus::kTimedOutNow);
  EXPECT_NEAR(o.command_age_s, 0.021, 1e-15);
  EXPECT_TRUE(s.commandTimedOut());
  EXPECT_TRUE(o.advanced);  // a timeout is no fall: the walker goes on without torque
  s.nextTick();
  o = s.advance(command(4.0, 0.022));
  EXPECT_EQ(o.command, CommandStatus::kTimedOut);
  EXPECT_EQ(o.torque_nm, 0.0);
  EXPECT_EQ(s.commandTimeouts(), 1u);  // one timeout, however long it lasts
  s.nextTick();
  o = s.advance(command(-4.0, 0.0));
  EXPECT_EQ(o.command, CommandStatus::kBack);
  EXPECT_EQ(o.torque_nm, -4.0);
  EXPECT_FALSE(s.commandTimedOut());
  EXPECT_EQ(s.state(), SessionState::kWalking);
}

TEST_F(SessionTest, ThePlantSaturatesAtItsTorqueLimit) {
  SessionOptions options;
  options.hip_torque_limit_nm = 20.0;
  SimulationSession& s = make(options);
  s.nextTick();
  EXPECT_EQ(s.advance(command(35.0)).torque_nm, 20.0);
  s.nextTick();
  EXPECT_EQ(s.advance(command(-35.0)).torque_nm, -20.0);
  s.nextTick();
  EXPECT_EQ(s.advance(command(19.0)).torque_nm, 19.0);
  EXPECT_EQ(s.torqueSaturatedTicks(), 2u);
}

TEST_F(SessionTest, AFallFreezesTheWalkerUntilAReset) {
  SimulationSession& s = make();
  const TickOutcome fell = tickUntilFallen(s);
  EXPECT_TRUE(fell.fell);
  EXPECT_TRUE(fell.advanced);  // the tick it fell in moved the core
  EXPECT_EQ(s.falls(), 1);
  EXPECT_FALSE(s.lastFall().reason.empty());
  EXPECT_NEAR(s.lastFall().time_s, s.timeS(), 1e-12);
  EXPECT_TRUE(s.frozen());
  EXPECT_NE(s.statusText().find("FELL: " + s.lastFall().reason), std::string::npos);
  const HybridState down = s.walkerState();
  for (int i = 0; i < 2000; ++i) {  // 2 s: without the auto reset it stays down
    s.nextTick();
    const TickOutcome o = s.advance(command(1.0));
    EXPECT_FALSE(o.advanced || o.fell || o.auto_reset);
  }
  EXPECT_EQ(s.state(), SessionState::kFallen);
  EXPECT_EQ(s.walkerState().theta_rad, down.theta_rad);
  EXPECT_EQ(s.falls(), 1);
}

TEST_F(SessionTest, AFallWithTheAutoResetRestartsAfterTheDelay) {
  SessionOptions options;
  options.auto_reset = true;
  options.auto_reset_delay_s = 0.1;
  SimulationSession& s = make(options);
  tickUntilFallen(s);
  const double fell_at = s.lastFall().time_s;
  int ticks = 0;
  TickOutcome o;
  do {
    s.nextTick();
    o = s.advance(command(0.0));
    ++ticks;
  } while (!o.auto_reset && ticks < 1000);
  ASSERT_TRUE(o.auto_reset);
  EXPECT_TRUE(o.auto_reset_succeeded);
  EXPECT_GE(s.timeS() - fell_at, 0.1 - 1e-9);
  EXPECT_LE(s.timeS() - fell_at, 0.1 + 1.5 * kTick_s);
  EXPECT_EQ(s.state(), SessionState::kWalking);
  EXPECT_EQ(s.autoResetMessage().rfind("reset: inner leg standing", 0), 0u);
  // Back at the initial state, on the tick clock.
  EXPECT_EQ(s.walkerState().theta_rad, start_.theta_rad);
  EXPECT_EQ(s.walkerState().step_index, 0);
  EXPECT_NEAR(s.walkerState().time_s, s.timeS(), 1e-12);
  EXPECT_EQ(s.falls(), 1);
  s.nextTick();
  EXPECT_TRUE(s.advance(command(0.0)).advanced);
}

TEST_F(SessionTest, AFailedIntegrationStopsAtTheLastGoodState) {
  SessionOptions options;
  options.hip_torque_limit_nm = 1000.0;
  SimulationSession& s = make(options);
  // A swing leg flung at 1000 N m leaves the integrable rates (50 rad/s) within a few ticks.
  HybridState last_good = s.walkerState();
  TickOutcome o;
  for (int i = 0; i < 200 && s.state() == SessionState::kWalking; ++i) {
    last_good = s.walkerState();
    s.nextTick();
    o = s.advance(command(1000.0));
  }
  ASSERT_TRUE(o.integration_failed)
      << "state " << sessionStateName(s.state()) << ", fall " << s.lastFall().reason;
  EXPECT_FALSE(o.fell);  // reported as the failure, not as a second fall
  EXPECT_EQ(s.state(), SessionState::kFallen);
  EXPECT_EQ(s.falls(), 1);
  EXPECT_EQ(s.lastFall().reason, "integration failed");
  const IntegrationFailure& failure = s.lastIntegrationFailure();
  EXPECT_NE(failure.why.find("omega_radps"), std::string::npos) << failure.why;
  EXPECT_GT(failure.bad.omega_radps.cwiseAbs().maxCoeff(), 50.0);
  EXPECT_EQ(failure.last_good.theta_rad, last_good.theta_rad);
  EXPECT_EQ(s.walkerState().theta_rad, last_good.theta_rad);
  EXPECT_NEAR(failure.time_s, s.timeS(), 1e-12);
  std::string message;
  EXPECT_TRUE(s.resetToInitialState(&message)) << message;
  EXPECT_EQ(s.state(), SessionState::kWalking);
}

TEST_F(SessionTest, AResetFromEachState) {
  std::string message;
  // Waiting: stays waiting (a reset is no command).
  SimulationSession& waiting = make(waitingForCommand());
  EXPECT_TRUE(waiting.reset(start_, &message));
  EXPECT_EQ(waiting.state(), SessionState::kWaitingForCommand);
  // Walking: walks again from the new state, on the tick clock.
  SimulationSession& walking = make();
  for (int i = 0; i < 50; ++i) {
    walking.nextTick();
    walking.advance(command(0.0));
  }
  EXPECT_TRUE(walking.reset(start_, &message));
  EXPECT_EQ(walking.state(), SessionState::kWalking);
  EXPECT_NEAR(walking.walkerState().time_s, 0.05, 1e-12);
  EXPECT_EQ(walking.steps().steps_since_reset, 0);
  // Paused: the pause stays.
  EXPECT_TRUE(walking.pause(&message));
  EXPECT_TRUE(walking.reset(start_, &message));
  EXPECT_TRUE(walking.paused());
  EXPECT_EQ(walking.state(), SessionState::kWalking);
  // Fallen: walks again.
  SimulationSession& fallen = make();
  tickUntilFallen(fallen);
  EXPECT_TRUE(fallen.reset(start_, &message));
  EXPECT_EQ(fallen.state(), SessionState::kWalking);
  EXPECT_EQ(fallen.statusText().find("FELL"), std::string::npos);
  // Stopped: the walker moves, the run stays over.
  fallen.stop("duration reached", false);
  EXPECT_EQ(fallen.state(), SessionState::kStopped);
  EXPECT_TRUE(fallen.reset(start_, &message));
  EXPECT_EQ(fallen.state(), SessionState::kStopped);
  EXPECT_EQ(fallen.stopReason(), "duration reached");
  EXPECT_FALSE(fallen.stoppedWithError());
}

TEST_F(SessionTest, ARefusedResetChangesNothing) {
  SimulationSession& s = make();
  s.nextTick();
  s.advance(command(0.0));
  const HybridState before = s.walkerState();
  HybridState absurd = start_;
  absurd.omega_radps[1] = 1e150;
  std::string message;
  EXPECT_FALSE(s.reset(absurd, &message));
  EXPECT_NE(message.find("omega_radps[1]"), std::string::npos) << message;
  EXPECT_EQ(s.state(), SessionState::kWalking);
  EXPECT_EQ(s.walkerState().theta_rad, before.theta_rad);
  EXPECT_EQ(s.walkerState().time_s, before.time_s);
}

TEST_F(SessionTest, AResetToAStateThatFailsAtOnceIsAFall) {
  SimulationSession& s = make(waitingForCommand());
  HybridState sinking = start_;
  sinking.omega_radps = -start_.omega_radps;  // the swing foot pushes into the floor
  std::string message;
  ASSERT_TRUE(s.reset(sinking, &message)) << message;
  EXPECT_EQ(s.state(), SessionState::kFallen);
  EXPECT_NE(message.find("the walker stops at once: " + s.lastFall().reason), std::string::npos)
      << message;
  EXPECT_EQ(s.falls(), 0);  // no walk fell
  // A good state again: still waiting for the first command.
  EXPECT_TRUE(s.reset(start_, &message));
  EXPECT_EQ(s.state(), SessionState::kWaitingForCommand);
}

TEST_F(SessionTest, GaitEventsCarryTheTickClock) {
  SimulationSession& s = make(waitingForCommand());
  std::vector<double> core_times, tick_times;
  s.onEvent([&](const GaitEventRecord& r, double t) {
    core_times.push_back(r.time_s);
    tick_times.push_back(t);
  });
  for (int i = 0; i < 100; ++i) {  // 0.1 s waiting: the core's clock stands still
    s.nextTick();
    s.advance(TickCommand());
  }
  for (int i = 0; i < 1500 && core_times.empty(); ++i) {
    s.nextTick();
    s.advance(command(0.0));
  }
  ASSERT_FALSE(core_times.empty());
  EXPECT_NEAR(tick_times[0] - core_times[0], 0.1, 1e-9);
}

TEST(SessionStateNames, EachStateHasAName) {
  EXPECT_STREQ(sessionStateName(SessionState::kWaitingForCommand), "waiting for a command");
  EXPECT_STREQ(sessionStateName(SessionState::kWalking), "walking");
  EXPECT_STREQ(sessionStateName(SessionState::kFallen), "fallen");
  EXPECT_STREQ(sessionStateName(SessionState::kStopped), "stopped");
}

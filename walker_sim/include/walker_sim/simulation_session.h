// The simulation node's session without ROS: the core driven tick by tick with a commanded hip
// torque, and what a command timeout, a fall, a failed integration, a reset, a pause and the end
// of the run do to it. The node (walker_sim/SimNodelet) paces the ticks, gates the commands and
// builds the messages; this class decides what the walker does. Not thread-safe: the node calls
// it under its loop's mutex.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "walker_sim/simulator.h"

namespace walker_sim {

// Where the walk stands. A pause is a hold on top of any of them (paused()): the core advances
// only in kWalking and not paused.
//
//   kWaitingForCommand --fresh command--> kWalking --fall / failed integration--> kFallen
//   kFallen --reset (or the auto reset)--> kWalking, or kWaitingForCommand before any command
//   any state --reset to a state that stops at once--> kFallen
//   any state --stop()--> kStopped (final: a reset still moves the walker, the state stays)
enum class SessionState : std::uint8_t {
  kWaitingForCommand,  // realtime with ~wait_for_command: the start pose until the first command
  kWalking,
  kFallen,   // frozen where it fell (or at the last integrable state) until a reset
  kStopped,  // the run is over (its duration, or an error)
};
const char* sessionStateName(SessionState state);

struct SessionOptions {
  long long period_ns = 1000000;  // one tick of simulated time
  bool wait_for_command = false;  // start in kWaitingForCommand
  bool start_paused = false;
  double command_timeout_s = 0.02;    // a command older than this gives zero torque
  double hip_torque_limit_nm = 20.0;  // the plant saturates here
  bool auto_reset = false;            // after a fall, reset to the initial state by itself
  double auto_reset_delay_s = 1.0;    // of tick time after the fall
};

// The command the node holds for a tick.
struct TickCommand {
  bool valid = false;  // a command came since the last reset
  double torque_nm = 0.0;
  double age_s = 0.0;  // since it arrived (lockstep: 0, each tick has its own answer)
};

enum class CommandStatus : std::uint8_t {
  kNotRead,  // no command this tick (none yet, or the tick right after a reset)
  kFresh,
  kBack,         // fresh again after a timeout
  kTimedOutNow,  // the first tick of a timeout
  kTimedOut,     // still timed out
};

// What one tick did, for the node to log and publish.
struct TickOutcome {
  double torque_nm = 0.0;  // acting over the tick, after the plant's limit
  double command_age_s = 0.0;
  CommandStatus command = CommandStatus::kNotRead;
  bool advanced = false;            // the core moved (not frozen when the tick began)
  bool fell = false;                // see lastFall()
  bool integration_failed = false;  // see lastIntegrationFailure()
  bool auto_reset = false;          // tried; see autoResetSucceeded / autoResetMessage()
  bool auto_reset_succeeded = false;
};

struct FallRecord {
  double time_s = 0.0;  // tick time
  std::string reason;
  int step_index = 0;
};

struct IntegrationFailure {
  double time_s = 0.0;
  std::string why;
  HybridState bad;        // where the integration went
  HybridState last_good;  // where the walker stays
};

// The steps since the last reset and the latest ones, for the node's diagnostics and rviz text
// (the statistics of a walk are walker_analysis' stepStatistics).
struct RecentSteps {
  int steps_since_reset = 0;
  double last_length_m = 0.0;
  double last_durations_s[2] = {0.0, 0.0};  // the last two
  double last_velocity_mps = 0.0;
};

class SimulationSession {
 public:
  // The event's record and its time on the tick clock (the core's time stands still while frozen).
  using EventCallback = std::function<void(const GaitEventRecord&, double tick_time_s)>;

  // Call reset() (or resetToInitialState()) before the first advance().
  SimulationSession(const WalkerModel& model, const SimulatorOptions& simulator_options,
                    const SessionOptions& options, const HybridState& initial_state);

  // Called for each of the core's gait events, inside advance() and reset().
  void onEvent(EventCallback callback) { on_event_ = std::move(callback); }

  // The physics of the current tick: the core to tick time with the command's torque.
  TickOutcome advance(const TickCommand& command);
  void nextTick() { ++tick_; }

  // A reset to s at the current tick (time, stance foot and step index are the session's).
  // false (and why) when the model cannot integrate s; nothing changes then.
  bool reset(HybridState s, std::string* message);
  bool resetToInitialState(std::string* message) { return reset(initial_state_, message); }
  // The service answers: true when it changed something.
  bool pause(std::string* message);
  bool resume(std::string* message);
  void stop(const std::string& reason, bool error);

  SessionState state() const { return state_; }
  bool paused() const { return paused_; }
  bool frozen() const { return paused_ || state_ != SessionState::kWalking; }
  bool commandTimedOut() const { return command_timed_out_; }
  std::uint64_t commandTimeouts() const { return command_timeouts_; }
  std::uint64_t torqueSaturatedTicks() const { return torque_saturated_ticks_; }
  int falls() const { return falls_; }
  const FallRecord& lastFall() const { return fall_; }
  const IntegrationFailure& lastIntegrationFailure() const { return integration_failure_; }
  const std::string& autoResetMessage() const { return auto_reset_message_; }
  const std::string& stopReason() const { return stop_reason_; }
  bool stoppedWithError() const { return stopped_with_error_; }
  const RecentSteps& steps() const { return steps_; }

  long long tick() const { return tick_; }
  double tickSeconds(long long tick) const {
    return static_cast<double>(tick) * options_.period_ns * 1e-9;
  }
  double timeS() const { return tickSeconds(tick_); }
  const HybridState& walkerState() const { return sim_.state(); }
  // The core's torque, powers and knee torques at the current state.
  SampleExtras coreExtras() { return sim_.extras(); }
  // The state in two or three lines (the rviz text).
  std::string statusText() const;

 private:
  double chooseTorque(const TickCommand& command, TickOutcome* outcome);
  void advanceCore(double t, TickOutcome* outcome);
  void integrationFailed(double t, const std::string& why);
  void onStep(const StepRecord& record);

  const WalkerModel& model_;
  SessionOptions options_;
  HybridState initial_state_;
  HeldTorque held_;
  Simulator sim_;
  EventCallback on_event_;

  SessionState state_ = SessionState::kWaitingForCommand;
  bool paused_ = false;
  bool commanded_ = false;       // a fresh command came (or none is awaited)
  bool zero_next_tick_ = false;  // after a reset: an answer to an older state must not act
  bool command_timed_out_ = false;
  long long tick_ = 0;           // the tick clock; the core's time is tick time - core_offset_s_
  double core_offset_s_ = 0.0;   // grows while the core is frozen
  HybridState last_good_state_;  // the last integrable state
  std::uint64_t command_timeouts_ = 0;
  std::uint64_t torque_saturated_ticks_ = 0;
  int falls_ = 0;
  FallRecord fall_;
  IntegrationFailure integration_failure_;
  std::string auto_reset_message_;
  std::string stop_reason_;
  bool stopped_with_error_ = false;
  RecentSteps steps_;
};

}  // namespace walker_sim

#include "walker_sim/simulation_session.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "walker_sim/state_checks.h"

namespace walker_sim {

const char* sessionStateName(SessionState state) {
  switch (state) {
    case SessionState::kWaitingForCommand:
      return "waiting for a command";
    case SessionState::kWalking:
      return "walking";
    case SessionState::kFallen:
      return "fallen";
    case SessionState::kStopped:
      return "stopped";
  }
  return "unknown";
}

SimulationSession::SimulationSession(const WalkerModel& model,
                                     const SimulatorOptions& simulator_options,
                                     const SessionOptions& options,
                                     const HybridState& initial_state)
    : model_(model),
      options_(options),
      initial_state_(initial_state),
      sim_(model, simulator_options),
      paused_(options.start_paused),
      commanded_(!options.wait_for_command) {
  state_ = commanded_ ? SessionState::kWalking : SessionState::kWaitingForCommand;
  sim_.setTorqueSource(&held_);
  sim_.onEvent([this](const GaitEventRecord& r) {
    // A failed integration is reported as the session's IntegrationFailure
    // (lastIntegrationFailure).
    if (on_event_ && r.type != EventType::kIntegrationFailed)
      on_event_(r, r.time_s + core_offset_s_);
  });
  sim_.onStep([this](const StepRecord& r) { onStep(r); });
}

TickOutcome SimulationSession::advance(const TickCommand& command) {
  const double t = timeS();
  TickOutcome outcome;
  outcome.torque_nm = chooseTorque(command, &outcome);
  held_.set(outcome.torque_nm);
  outcome.advanced = !frozen();
  if (outcome.advanced) advanceCore(t, &outcome);
  // While frozen, the core's time stands still and the tick clock goes on.
  core_offset_s_ = t - sim_.state().time_s;
  if (state_ == SessionState::kFallen && options_.auto_reset &&
      t - fall_.time_s >= options_.auto_reset_delay_s) {
    outcome.auto_reset = true;
    outcome.auto_reset_succeeded = resetToInitialState(&auto_reset_message_);
  }
  return outcome;
}

double SimulationSession::chooseTorque(const TickCommand& command, TickOutcome* outcome) {
  double torque = 0.0;
  if (zero_next_tick_) {
    zero_next_tick_ = false;
  } else if (command.valid) {
    outcome->command_age_s = command.age_s;
    if (command.age_s <= options_.command_timeout_s) {
      outcome->command = command_timed_out_ ? CommandStatus::kBack : CommandStatus::kFresh;
      command_timed_out_ = false;
      commanded_ = true;
      if (state_ == SessionState::kWaitingForCommand) state_ = SessionState::kWalking;
      torque = command.torque_nm;
    } else {
      outcome->command =
          command_timed_out_ ? CommandStatus::kTimedOut : CommandStatus::kTimedOutNow;
      if (!command_timed_out_) ++command_timeouts_;
      command_timed_out_ = true;
    }
  }
  if (std::abs(torque) > options_.hip_torque_limit_nm) {
    ++torque_saturated_ticks_;
    torque = std::copysign(options_.hip_torque_limit_nm, torque);
  }
  return torque;
}

void SimulationSession::advanceCore(double t, TickOutcome* outcome) {
  std::string failure;
  try {
    sim_.advanceTo(t - core_offset_s_);  // checks every state it accepts (state_checks.h)
    if (sim_.stopped() && sim_.stopReason() == EventType::kIntegrationFailed)
      failure = sim_.integrationFailure();
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (!failure.empty()) {
    integrationFailed(t, failure);
    outcome->integration_failed = true;
  } else {
    last_good_state_ = sim_.state();
  }
  if (sim_.stopped() && state_ != SessionState::kFallen) {
    state_ = SessionState::kFallen;
    ++falls_;
    fall_.time_s = t;
    fall_.reason = eventName(sim_.stopReason());
    fall_.step_index = sim_.state().step_index;
    outcome->fell = true;
  }
}

void SimulationSession::integrationFailed(double t, const std::string& why) {
  integration_failure_.time_s = t;
  integration_failure_.why = why;
  integration_failure_.bad = sim_.state();
  integration_failure_.last_good = last_good_state_;
  try {
    sim_.reset(last_good_state_);  // the walk stops where it last was integrable
  } catch (const std::exception&) {
  }
  state_ = SessionState::kFallen;
  ++falls_;
  fall_.time_s = t;
  fall_.reason = "integration failed";
  fall_.step_index = last_good_state_.step_index;
}

bool SimulationSession::reset(HybridState s, std::string* message) {
  s.time_s = timeS();
  s.stance_foot_m = 0.0;
  s.step_index = 0;
  {
    const std::string why = whyNotIntegrable(model_, s);
    if (!why.empty()) {
      *message = why;
      return false;
    }
  }
  try {
    sim_.reset(s);
  } catch (const std::exception& e) {
    *message = e.what();
    return false;
  }
  core_offset_s_ = 0.0;
  const bool stops_at_once = sim_.stopped();  // e.g. the foot cannot lift
  if (stops_at_once) {
    fall_.time_s = timeS();
    fall_.reason = eventName(sim_.stopReason());
    fall_.step_index = sim_.state().step_index;
  }
  if (state_ != SessionState::kStopped) {
    if (stops_at_once)
      state_ = SessionState::kFallen;
    else
      state_ = commanded_ ? SessionState::kWalking : SessionState::kWaitingForCommand;
  }
  held_.set(0.0);
  zero_next_tick_ = true;
  steps_.steps_since_reset = 0;
  last_good_state_ = sim_.state();
  const HybridState& now = sim_.state();
  std::ostringstream m;
  m << "reset: " << legName(now.stance) << " leg standing, theta = [" << now.theta_rad.transpose()
    << "] rad, omega = [" << now.omega_radps.transpose() << "] rad/s";
  if (stops_at_once) m << "; the walker stops at once: " << fall_.reason;
  *message = m.str();
  return true;
}

bool SimulationSession::pause(std::string* message) {
  const bool was_paused = paused_;
  *message = was_paused ? "already paused" : "paused at t = " + std::to_string(timeS()) + " s";
  paused_ = true;
  return !was_paused;
}

bool SimulationSession::resume(std::string* message) {
  const bool was_paused = paused_;
  *message = was_paused ? "resumed at t = " + std::to_string(timeS()) + " s" : "was not paused";
  paused_ = false;
  return was_paused;
}

void SimulationSession::stop(const std::string& reason, bool error) {
  state_ = SessionState::kStopped;
  stop_reason_ = reason;
  stopped_with_error_ = error;
}

void SimulationSession::onStep(const StepRecord& r) {
  ++steps_.steps_since_reset;
  steps_.last_length_m = r.length_m;
  steps_.last_durations_s[1] = steps_.last_durations_s[0];
  steps_.last_durations_s[0] = r.duration_s;
  steps_.last_velocity_mps = r.mean_velocity_mps;
}

std::string SimulationSession::statusText() const {
  const HybridState& s = sim_.state();
  char text[256];
  const char* phase =
      s.phase == Phase::kKneeFree ? "phase 1: swing knee free" : "phase 2: swing knee locked";
  std::string hold;
  if (state_ == SessionState::kFallen)
    hold = "\nFELL: " + fall_.reason + " (reset to restart)";
  else if (paused_)
    hold = "\npaused";
  else if (state_ == SessionState::kWaitingForCommand)
    hold = "\nwaiting for a command";
  std::snprintf(text, sizeof text, "%s | %s leg stands\nstep %d | %.3f m/s | t = %.1f s%s", phase,
                legName(s.stance), s.step_index, steps_.last_velocity_mps, timeS(), hold.c_str());
  return text;
}

}  // namespace walker_sim

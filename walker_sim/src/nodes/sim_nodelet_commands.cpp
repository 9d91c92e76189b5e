// SimNodelet's commands (the gate, the lockstep answer, the realtime hand-over and its latency)
// and its diagnostics.
#include <boost/make_shared.hpp>

#include "walker_sim/ros/sim_nodelet.h"

namespace walker_sim {

bool SimNodelet::commandCallback(const ros::MessageEvent<walker_msgs::HipTorque const>& event) {
  const SteadyClock::time_point now = SteadyClock::now();
  const ros::Time ros_now = options_.mode == SimMode::kRealtime ? ros::Time::now() : ros::Time();
  if (!admitCommand(event, ros_now, now)) return false;
  if (lockstep())
    takeLockstepAnswer(*event.getConstMessage(), now);
  else
    takeRealtimeCommand(*event.getConstMessage(), ros_now, now);
  return true;
}

bool SimNodelet::admitCommand(const ros::MessageEvent<walker_msgs::HipTorque const>& event,
                              const ros::Time& ros_now, SteadyClock::time_point now) {
  const walker_msgs::HipTorque& msg = *event.getConstMessage();
  CommandVerdict verdict;
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    verdict = checkCommand(msg, event.getPublisherName(), ros_now, command_checks_, &command_gate_);
    if (verdict == CommandVerdict::kForeignSource) {
      last_foreign_source_ = event.getPublisherName();
      last_foreign_at_ = now;
    }
  }
  switch (verdict) {
    case CommandVerdict::kAccepted:
      return true;
    case CommandVerdict::kNonFinite:
      ++commands_rejected_nan_;
      NODELET_WARN_THROTTLE(
          1.0, "walker_sim: rejected a HipTorque with torque_nm = %f (%llu so far)", msg.torque_nm,
          static_cast<unsigned long long>(commands_rejected_nan_.load()));
      return false;
    case CommandVerdict::kOutOfRange:
      ++commands_rejected_range_;
      NODELET_WARN_THROTTLE(
          1.0, "walker_sim: rejected a HipTorque of %.3f N m (limit ~max_hip_torque = %.3f N m)",
          msg.torque_nm, options_.max_hip_torque_nm);
      return false;
    case CommandVerdict::kStampOutOfRange:
      ++commands_rejected_stamp_;
      NODELET_WARN_THROTTLE(
          1.0, "walker_sim: rejected a HipTorque from %s: %s (%llu so far)",
          event.getPublisherName().c_str(),
          walker_ros_utils::describeStamp(
              msg.header.stamp, ros_now, command_checks_.stamp_window,
              walker_ros_utils::checkStamp(msg.header.stamp, ros_now, command_checks_.stamp_window))
              .c_str(),
          static_cast<unsigned long long>(commands_rejected_stamp_.load()));
      return false;
    case CommandVerdict::kForeignSource:
      ++commands_rejected_source_;
      NODELET_WARN_THROTTLE(1.0,
                            "walker_sim: rejected a HipTorque from %s: the command source is %s "
                            "(~command_source; %llu rejected so far)",
                            event.getPublisherName().c_str(), command_gate_.allowedText().c_str(),
                            static_cast<unsigned long long>(commands_rejected_source_.load()));
      return false;
  }
  return false;
}

void SimNodelet::takeLockstepAnswer(const walker_msgs::HipTorque& msg,
                                    SteadyClock::time_point now) {
  // Runs on the loop thread (it serves this queue).
  if (answered_ || msg.header.stamp != awaited_stamp_) {
    ++commands_stale_;
    last_stale_stamp_s_ = msg.header.stamp.toSec();
    return;
  }
  answered_ = true;
  lockstep_torque_nm_ = msg.torque_nm;
  latency_.add(std::chrono::duration<double>(now - state_sent_).count());
  ++commands_accepted_;
}

void SimNodelet::takeRealtimeCommand(const walker_msgs::HipTorque& msg, const ros::Time& ros_now,
                                     SteadyClock::time_point now) {
  Command c;
  c.torque_nm = msg.torque_nm;
  c.stamp = msg.header.stamp;
  c.received = now;
  c.valid = true;
  command_buffer_.writeFromNonRT(c);
  ++commands_accepted_;
  if (msg.header.stamp.isZero()) return;
  stamp_latency_.add(walker_ros_utils::secondsBetween(ros_now, msg.header.stamp));
  // From the moment its state was published (not the tick's nominal time).
  const long long stamp_ns = static_cast<long long>(msg.header.stamp.toNSec());
  const long long tick = (stamp_ns - epoch_ns_.load()) / period_ns_;
  if (tick < 0) return;
  const int slot = static_cast<int>(tick % kSentRing);
  const long long before = sent_stamp_ns_[slot].load(std::memory_order_acquire);
  const long long sent_at = sent_at_ns_[slot].load(std::memory_order_acquire);
  if (before == stamp_ns && sent_stamp_ns_[slot].load(std::memory_order_acquire) == stamp_ns)
    latency_.add(1e-9 * static_cast<double>(now.time_since_epoch().count() - sent_at));
}

void SimNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const LatencyStats::Summary latency = latency_.summary();  // sorts: outside the loop's mutex
  const auto now = SteadyClock::now();
  const std::uint64_t cycles = cycles_.load();
  const double dt = std::chrono::duration<double>(now - diag_time_).count();
  if (dt > 0.5) {
    diag_rate_ = (cycles - diag_cycles_) / dt;
    diag_cycles_ = cycles;
    diag_time_ = now;
  }
  // Connected publishers and those not connected (not the command source, or dropped).
  const std::vector<std::string> ignored = command_sub_.foreignPublishers();
  const walker_ros_utils::GuardedSubscriptionCounters bounds = command_sub_.counters();
  const int publishers = static_cast<int>(command_sub_.getNumPublishers() + ignored.size());
  std::string foreign_source, allowed_sources;
  bool foreign_recently = false;
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    foreign_source = last_foreign_source_;
    allowed_sources = command_gate_.allowedText();
    foreign_recently = !foreign_source.empty() && now - last_foreign_at_ < std::chrono::seconds(5);
  }
  std::string ignored_text;
  for (const auto& name : ignored) ignored_text += (ignored_text.empty() ? "" : ", ") + name;
  if (!ignored.empty()) {
    foreign_source = ignored_text;
    foreign_recently = true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  summarize(status, publishers, foreign_source, foreign_recently);
  const HybridState& s = session_->walkerState();
  const RecentSteps& steps = session_->steps();
  status.add("mode", lockstep() ? "lockstep" : "realtime");
  status.add("sim time (s)", session_->timeS());
  status.add("step index", s.step_index);
  status.add("steps since reset", steps.steps_since_reset);
  status.add("falls", session_->falls());
  status.add("last step length (m)", steps.last_length_m);
  status.add("last period (s)", steps.last_durations_s[0] + steps.last_durations_s[1]);
  status.add("last step velocity (m/s)", steps.last_velocity_mps);
  status.add("joint states published", joint_states_published_);
  status.add("commands accepted", commands_accepted_.load());
  status.add("commands rejected: non-finite", commands_rejected_nan_.load());
  status.add("commands rejected: out of range", commands_rejected_range_.load());
  status.add("commands ignored: stale stamp", commands_stale_.load());
  status.add("commands rejected: stamp out of range", commands_rejected_stamp_.load());
  status.add("commands rejected: not from the command source", commands_rejected_source_.load());
  status.add("command source", allowed_sources);
  status.add("command publishers", publishers);
  status.add("last foreign command source", foreign_source.empty() ? "none" : foreign_source);
  status.add("ignored command publishers (not connected)",
             ignored_text.empty() ? "none" : ignored_text);
  status.add("commands rejected: message too large", bounds.rejected_too_large);
  status.add("commands rejected: counts beyond the bytes", bounds.rejected_malformed);
  status.add("command connections dropped", bounds.dropped_connections);
  status.add("hip torque limit (N m)", options_.hip_torque_limit_nm);
  status.add("ticks with the hip torque saturated", session_->torqueSaturatedTicks());
  status.add("command timeouts", session_->commandTimeouts());
  status.add("command timed out", session_->commandTimedOut() ? "true" : "false");
  addPacingFields(status, latency, now, cycles);
}

void SimNodelet::addPacingFields(diagnostic_updater::DiagnosticStatusWrapper& status,
                                 const LatencyStats::Summary& latency, SteadyClock::time_point now,
                                 std::uint64_t cycles) {
  if (!lockstep()) {
    const LatencyStats::Summary from_stamp = stamp_latency_.summary();
    status.add("command latency from the stamp p50 (ms)", from_stamp.p50 * 1e3);
    status.add("command latency from the stamp p99 (ms)", from_stamp.p99 * 1e3);
  }
  status.add(lockstep() ? "round trip p50 (ms)" : "command latency p50 (ms)", latency.p50 * 1e3);
  status.add(lockstep() ? "round trip p99 (ms)" : "command latency p99 (ms)", latency.p99 * 1e3);
  status.add(lockstep() ? "round trip max (ms)" : "command latency max (ms)", latency.max * 1e3);
  status.add("latency samples", latency.count);
  if (lockstep()) {
    status.add("lockstep cycles", cycles);
    status.add("lockstep cycles/s (last interval)", diag_rate_);
    const double total = std::chrono::duration<double>(now - cycles_since_).count();
    status.add("lockstep cycles/s (since start)", total > 0 ? cycles / total : 0.0);
    status.add("lockstep resends", lockstep_resends_.load());
  } else {
    status.add("realtime late ticks", realtime_late_ticks_.load());
    status.add("realtime skips", realtime_overruns_.load());
  }
}

void SimNodelet::summarize(diagnostic_updater::DiagnosticStatusWrapper& status, int publishers,
                           const std::string& foreign_source, bool foreign_recently) {
  using diagnostic_msgs::DiagnosticStatus;
  const SessionState state = session_->state();
  if (state == SessionState::kStopped)
    status.summary(session_->stoppedWithError() ? DiagnosticStatus::ERROR : DiagnosticStatus::OK,
                   "stopped: " + session_->stopReason());
  else if (session_->commandTimedOut())
    status.summary(DiagnosticStatus::ERROR, "command timeout: hip torque is zero");
  else if (state == SessionState::kFallen)
    status.summary(DiagnosticStatus::WARN,
                   "fallen (" + session_->lastFall().reason + "): waiting for a reset");
  else if (session_->paused())
    status.summary(DiagnosticStatus::WARN, "paused");
  else if (state == SessionState::kWaitingForCommand)
    status.summary(DiagnosticStatus::WARN, "waiting for the first HipTorque");
  else if (publishers > 1 || foreign_recently)
    status.summary(DiagnosticStatus::WARN,
                   std::to_string(publishers) + " publishers on " + command_sub_.getTopic() +
                       (foreign_source.empty() ? std::string()
                                               : ": ignoring the commands of " + foreign_source));
  else
    status.summary(DiagnosticStatus::OK, "walking");
}

void SimNodelet::logRunFigures() const {
  // The run's figures, for the log and the benchmarks.
  const LatencyStats::Summary l = latency_.summary();
  const double wall = std::chrono::duration<double>(SteadyClock::now() - cycles_since_).count();
  NODELET_INFO(
      "walker_sim: summary: %s, %llu ticks, %llu cycles in %.3f s wall (%.1f cycles/s), "
      "%s p50 %.4f ms p99 %.4f ms max %.4f ms over %zu samples",
      lockstep() ? "lockstep" : "realtime", static_cast<unsigned long long>(session_->tick()),
      static_cast<unsigned long long>(cycles_.load()), wall, wall > 0 ? cycles_.load() / wall : 0.0,
      lockstep() ? "round trip" : "command latency", l.p50 * 1e3, l.p99 * 1e3, l.max * 1e3,
      l.count);
  if (!lockstep()) {
    const LatencyStats::Summary s = stamp_latency_.summary();
    NODELET_INFO(
        "walker_sim: summary: command latency from the state's stamp (its tick's nominal time) "
        "p50 %.4f ms p99 %.4f ms max %.4f ms",
        s.p50 * 1e3, s.p99 * 1e3, s.max * 1e3);
  }
}

}  // namespace walker_sim

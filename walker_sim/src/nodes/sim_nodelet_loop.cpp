// SimNodelet's loop: the pacing (lockstep: a state, its answer, the next tick; realtime: the wall
// clock), the tick (the session's physics, its report, the messages) and publishing.
#include <rosgraph_msgs/Clock.h>
#include <sys/prctl.h>

#include <boost/make_shared.hpp>
#include <sstream>

#include "walker_sim/ros/ros_messages.h"
#include "walker_sim/ros/sim_nodelet.h"

namespace walker_sim {
namespace {
// realtime: a loop that falls further behind than this skips ahead instead of racing to catch up.
constexpr double kMaxLag_s = 0.25;

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}
}  // namespace

void SimNodelet::loop() {
  prctl(PR_SET_TIMERSLACK, 1UL);  // wake-ups to the microsecond, not the default 50 us
  if (lockstep() && !waitForPeers()) return;
  auto start = SteadyClock::now();
  cycles_since_ = start;
  diag_time_ = start;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!lockstep()) epoch_ = ros::Time::now();
    epoch_ns_ = static_cast<long long>(epoch_.toNSec());
    advanceTick();  // tick 0: the initial state
  }
  while (running_) {
    if (lockstep()) {
      if (!lockstepCycle(&start)) break;
    } else {
      realtimeTick(&start);
    }
    if (durationReached()) break;
  }
}

bool SimNodelet::lockstepCycle(SteadyClock::time_point* start) {
  awaited_stamp_ = joint_state_msg_->header.stamp;
  answered_ = false;
  publishTick();
  if (!waitForAnswer(awaited_stamp_)) return false;
  ++cycles_;
  if (options_.max_speed > 0.0) {
    // At most max_speed times real time (e.g. so that a recorder keeps up).
    const auto due =
        *start + seconds(session_->tickSeconds(session_->tick() + 1) / options_.max_speed);
    if (SteadyClock::now() < due) std::this_thread::sleep_until(due);
  }
  std::unique_lock<std::mutex> lock(mutex_);
  const auto paused_at = SteadyClock::now();
  resume_cv_.wait(lock, [this] { return !session_->paused() || !running_; });
  *start += SteadyClock::now() - paused_at;  // a pause does not count against max_speed
  if (!running_) return false;
  session_->nextTick();
  advanceTick();
  return true;
}

void SimNodelet::realtimeTick(SteadyClock::time_point* start) {
  const auto period = std::chrono::nanoseconds(period_ns_);
  publishTick();
  auto next = *start + period * (session_->tick() + 1);
  const auto now = SteadyClock::now();
  if (now > next + seconds(kMaxLag_s)) {
    // Far behind (the machine stalled): skip ahead instead of racing through the backlog.
    ++realtime_overruns_;
    const long long behind = (now - next) / period;
    NODELET_WARN("walker_sim: the real-time loop is %.3f s behind: skipping %lld ticks",
                 std::chrono::duration<double>(now - next).count(), behind);
    *start += period * behind;
    next = *start + period * (session_->tick() + 1);
    std::lock_guard<std::mutex> lock(mutex_);
    ros::Duration skipped;
    skipped.fromNSec(behind * period_ns_);
    epoch_ += skipped;  // stamps stay on the wall clock
    epoch_ns_ = static_cast<long long>(epoch_.toNSec());
  } else if (now > next)
    ++realtime_late_ticks_;
  std::this_thread::sleep_until(next);
  std::lock_guard<std::mutex> lock(mutex_);
  session_->nextTick();
  ++cycles_;
  advanceTick();
}

bool SimNodelet::durationReached() {
  if (!(options_.duration_s > 0.0 && session_->timeS() >= options_.duration_s - 1e-12))
    return false;
  publishTick();
  std::ostringstream s;
  s << "duration " << options_.duration_s << " s of simulated time reached after "
    << session_->walkerState().step_index << " steps in this walk, " << session_->falls()
    << " falls, " << joint_states_published_ << " joint states published";
  stop(s.str(), false);
  return true;
}

bool SimNodelet::waitForPeers() {
  const auto deadline =
      SteadyClock::now() + std::chrono::duration<double>(options_.startup_timeout_s);
  auto clock = boost::make_shared<rosgraph_msgs::Clock>();
  clock->clock = stampOf(0);
  auto next_clock = SteadyClock::now();
  while (running_ && ros::ok()) {
    if (SteadyClock::now() >= next_clock) {
      // Nodes on sim time need a valid clock before they subscribe (rosbag record waits for it).
      clock_pub_.publish(clock);
      next_clock += std::chrono::milliseconds(100);
    }
    const int subscribers = static_cast<int>(joint_state_pub_.getNumSubscribers());
    const int publishers = static_cast<int>(command_sub_.getNumPublishers());
    if (subscribers >= options_.start_subscribers && publishers >= 1) {
      NODELET_INFO(
          "walker_sim: lockstep: %d subscribers of %s and %d publishers of %s connected: "
          "walking",
          subscribers, joint_state_pub_.getTopic().c_str(), publishers,
          command_sub_.getTopic().c_str());
      return true;
    }
    if (SteadyClock::now() > deadline) {
      std::ostringstream s;
      s << "lockstep: after " << options_.startup_timeout_s << " s (~startup_timeout) "
        << joint_state_pub_.getTopic() << " has " << subscribers << " of the "
        << options_.start_subscribers << " subscribers needed (~start_subscribers) and "
        << command_sub_.getTopic() << " has " << publishers
        << " publishers (1 needed): is walker_control running?";
      stop(s.str(), true);
      return false;
    }
    command_queue_.callAvailable(SteadyClock::now() + std::chrono::milliseconds(10));
  }
  return false;
}

bool SimNodelet::waitForAnswer(const ros::Time& stamp) {
  const auto start = SteadyClock::now();
  const SteadyClock::time_point deadline = start + seconds(options_.lockstep_command_wait_s);
  const auto resend_every = seconds(options_.lockstep_resend_s);
  SteadyClock::time_point next_resend = start + resend_every;
  const std::uint64_t stale_before = commands_stale_.load();
  lockstep_resends_since_ = 0;
  while (running_) {
    if (answered_) return true;
    const auto now = SteadyClock::now();
    if (now >= deadline) {
      std::ostringstream s;
      s.precision(9);
      s << "lockstep: no HipTorque on " << command_sub_.getTopic() << " answered the state stamped "
        << stamp.toSec() << " s within " << options_.lockstep_command_wait_s
        << " s (~lockstep_command_wait; " << command_sub_.getNumPublishers()
        << " publishers connected, " << lockstep_resends_since_ << " resends of the state)";
      const std::uint64_t stale = commands_stale_.load() - stale_before;
      if (command_sub_.getNumPublishers() == 0)
        s << ": the command source (" << command_sub_.sourcesText() << ") is gone";
      else if (stale > 0)
        s << ": " << stale << " HipTorques with other stamps came meanwhile, the last stamped "
          << last_stale_stamp_s_.load() << " s: the controller does not echo this state's stamp";
      else
        s << ": the controller is connected but answered nothing (it rejects the state: see its "
             "log and diagnostics)";
      stop(s.str(), true);
      return false;
    }
    if (now >= next_resend) {
      ++lockstep_resends_;
      ++lockstep_resends_since_;
      NODELET_WARN(
          "walker_sim: lockstep: no answer to the state stamped %.6f s after %.2f s; sending it "
          "again, with /clock at its stamp",
          stamp.toSec(), std::chrono::duration<double>(now - start).count());
      // The clock first: a node that saw /clock moved by someone else (a rosbag play --clock, a
      // stray publisher) is back on the simulator's time before the state comes again.
      auto clock = boost::make_shared<rosgraph_msgs::Clock>();
      clock->clock = stamp;
      clock_pub_.publish(clock);
      walker_state_pub_.publish(walker_state_msg_);
      joint_state_pub_.publish(joint_state_msg_);
      next_resend = now + resend_every;
    }
    // Poll a while before sleeping (~busy_poll): in one process the answer comes within
    // microseconds, and waking a sleeping thread takes tens of them.
    command_queue_.callAvailable(std::min(deadline, next_resend), busy_poll_);
  }
  return false;
}

void SimNodelet::advanceTick() {
  const TickOutcome outcome = session_->advance(commandForTick());
  reportTick(outcome);
  buildMessages(outcome);
}

TickCommand SimNodelet::commandForTick() {
  TickCommand command;
  if (lockstep()) {
    command.valid = true;  // each tick waited for its answer
    command.torque_nm = lockstep_torque_nm_;
    return command;
  }
  const Command& c = command_buffer_.readFromRT();
  command.valid = c.valid;
  command.torque_nm = c.torque_nm;
  if (c.valid)
    command.age_s = std::chrono::duration<double>(SteadyClock::now() - c.received).count();
  return command;
}

void SimNodelet::reportTick(const TickOutcome& outcome) {
  switch (outcome.command) {
    case CommandStatus::kBack:
      NODELET_INFO("walker_sim: commands are back");
      break;
    case CommandStatus::kTimedOutNow:
      NODELET_WARN(
          "walker_sim: the last HipTorque is %.3f s old (command_timeout %.3f s): "
          "zero torque until commands come again",
          outcome.command_age_s, options_.command_timeout_s);
      [[fallthrough]];
    case CommandStatus::kTimedOut:
      NODELET_WARN_THROTTLE(2.0, "walker_sim: no HipTorque for %.3f s: hip torque is zero",
                            outcome.command_age_s);
      break;
    default:
      break;
  }
  if (outcome.integration_failed) reportIntegrationFailure();
  if (outcome.fell) {
    const FallRecord& fall = session_->lastFall();
    NODELET_ERROR(
        "walker_sim: the walker fell (%s) at t = %.4f s in step %d; it stays down until "
        "%s (service %s)",
        fall.reason.c_str(), fall.time_s, fall.step_index,
        options_.auto_reset ? "the automatic reset" : "a reset", reset_srv_.getService().c_str());
  }
  if (outcome.auto_reset) {
    if (outcome.auto_reset_succeeded) {
      afterReset();
      NODELET_WARN("walker_sim: auto reset after the fall: %s",
                   session_->autoResetMessage().c_str());
    } else {
      NODELET_ERROR("walker_sim: auto reset failed: %s", session_->autoResetMessage().c_str());
    }
  }
}

void SimNodelet::reportIntegrationFailure() {
  const IntegrationFailure& failure = session_->lastIntegrationFailure();
  const HybridState& good = failure.last_good;
  auto msg = boost::make_shared<walker_msgs::GaitEvent>();
  msg->header.frame_id = options_.world_frame;
  msg->header.stamp = stampOf(session_->tick());
  msg->type = toGaitEventType(EventType::kIntegrationFailed);
  msg->stance_leg = good.stance == Leg::kInner ? walker_msgs::WalkerState::LEG_INNER
                                               : walker_msgs::WalkerState::LEG_OUTER;
  msg->step_index = static_cast<std::uint32_t>(good.step_index);
  for (int i = 0; i < 3; ++i) {
    msg->theta_rad[i] = good.theta_rad[i];
    msg->omega_before_radps[i] = msg->omega_after_radps[i] = good.omega_radps[i];
  }
  msg->description = "integration failed at t = " + std::to_string(failure.time_s) +
                     " s: " + failure.why + "; the walker stops at the last good state until reset";
  pending_events_.push_back(msg);
  std::ostringstream bad_text;
  bad_text << "theta = [" << failure.bad.theta_rad.transpose() << "] rad, omega = ["
           << failure.bad.omega_radps.transpose() << "] rad/s";
  NODELET_ERROR(
      "walker_sim: integration failed at t = %.4f s (%s; %s): the walker stops at the "
      "last integrable state until %s",
      failure.time_s, failure.why.c_str(), bad_text.str().c_str(),
      options_.auto_reset ? "the automatic reset" : "a reset");
}

void SimNodelet::onGaitEvent(const GaitEventRecord& r, double tick_time_s) {
  auto msg = boost::make_shared<walker_msgs::GaitEvent>();
  msg->header.frame_id = options_.world_frame;
  ros::Duration d;
  d.fromSec(tick_time_s);
  msg->header.stamp = epoch_ + d;
  fillGaitEvent(r, msg.get());
  pending_events_.push_back(msg);
  if (r.type == EventType::kHeelStrike) {
    const HybridState& s = session_->walkerState();  // already after the impact
    markers_->addFootprint(s.stance_foot_m, footprintLeg(s.stance));
  }
}

void SimNodelet::buildMessages(const TickOutcome& outcome) {
  const long long tick = session_->tick();
  const HybridState& s = session_->walkerState();
  const ros::Time stamp = stampOf(tick);
  joint_state_msg_ = boost::make_shared<sensor_msgs::JointState>();
  joint_state_msg_->header.stamp = stamp;
  joint_state_msg_->header.seq = joint_state_seq_++;
  fillJointState(*model_, s, outcome.advanced ? outcome.torque_nm : 0.0, joint_state_msg_.get());

  // Built every tick (a controller on ground truth may connect at any time; a resend needs it).
  walker_state_msg_ = boost::make_shared<walker_msgs::WalkerState>();
  walker_state_msg_->header.stamp = stamp;
  walker_state_msg_->header.frame_id = options_.world_frame;
  SampleExtras extras = session_->coreExtras();
  if (!outcome.advanced) extras = SampleExtras();
  fillWalkerState(*model_, *world_, s, extras, walker_state_msg_.get());

  send_tf_ = tf_every_ > 0 && tick % tf_every_ == 0;
  if (send_tf_) {
    base_tf_.header.stamp = stamp;
    base_tf_.header.frame_id = options_.odom_frame;  // world -> odom: identity
    base_tf_.child_frame_id = options_.base_frame;
    base_tf_.transform = toTransform(world_->basePose(s));
  }
  if (s.time_s >= next_path_sample_s_ && outcome.advanced) {
    markers_->addSample(toPoint(world_->hip(s)), toPoint(world_->swingTip(s)), s.step_index);
    next_path_sample_s_ = s.time_s + options_.path_sample_period_s;
  }
  marker_msg_.reset();
  if (marker_every_ > 0 && tick % marker_every_ == 0 && marker_pub_.getNumSubscribers() > 0)
    marker_msg_ = boost::make_shared<visualization_msgs::MarkerArray>(
        markers_->build(toPoint(world_->hip(s)), s.stance_foot_m, stamp, session_->statusText()));
  send_clock_ = lockstep() && clock_every_ > 0 && tick % clock_every_ == 0;
}

void SimNodelet::publishTick() {
  const ros::Time stamp = joint_state_msg_->header.stamp;
  if (send_clock_) {
    auto clock = boost::make_shared<rosgraph_msgs::Clock>();
    clock->clock = stamp;
    clock_pub_.publish(clock);
  }
  for (const auto& e : pending_events_) event_pub_.publish(e);
  pending_events_.clear();
  if (walker_state_pub_.getNumSubscribers() > 0) walker_state_pub_.publish(walker_state_msg_);
  // The joint state last: a controller pairing it with walker/state finds that one first.
  state_sent_ = SteadyClock::now();
  {
    const int slot = static_cast<int>(session_->tick() % kSentRing);
    sent_stamp_ns_[slot].store(-1, std::memory_order_release);
    sent_at_ns_[slot].store(state_sent_.time_since_epoch().count(), std::memory_order_release);
    sent_stamp_ns_[slot].store(static_cast<long long>(stamp.toNSec()), std::memory_order_release);
  }
  joint_state_pub_.publish(joint_state_msg_);
  ++joint_states_published_;
  if (send_tf_) tf_broadcaster_->sendTransform(base_tf_);
  if (marker_msg_) marker_pub_.publish(marker_msg_);
}

}  // namespace walker_sim

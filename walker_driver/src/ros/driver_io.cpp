// walker_driver_node: the commands' way in (roscpp's poll thread) and the I/O thread, which owns
// the link and the DriverCore.
#include <walker_ros_utils/stamp_checks.h>

#include "driver_node.h"
#include "walker_driver/driver_diagnostics.h"

namespace walker_driver {

// roscpp's poll thread (inline). Only the command source is obeyed; a stamp out of its
// window (or malformed) is counted and not applied. Never throws: the stamp arithmetic is on
// 64-bit nanoseconds (stamp_checks.h), not ros::Duration.
bool DriverNode::onCommand(const CommandEvent& event) {
  const double now = steadyNow();
  const ros::Time ros_now = ros::Time::now();
  const walker_msgs::HipTorque::ConstPtr msg = event.getConstMessage();
  const std::string& source = event.getPublisherName();
  double age_s = 0.0;
  const walker_ros_utils::StampVerdict verdict = walker_ros_utils::checkStamp(
      msg->header.stamp, ros_now, options_.command_stamp_window, &age_s);
  bool foreign = false;
  bool bad_stamp = false;
  std::uint64_t foreign_count = 0;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    if (!source_gate_.accept(source)) {
      foreign = true;
      foreign_count = source_gate_.rejected();
    } else if (!walker_ros_utils::stampAccepted(verdict)) {
      bad_stamp = true;
      commands_.push_back({0.0, now, true});
    } else {
      commands_.push_back({msg->torque_nm, now, false});
      if (verdict == walker_ros_utils::StampVerdict::kInWindow && age_s >= 0.0 && age_s < 1.0) {
        controller_loop_.add(age_s);  // JointState stamp (frame arrival) -> command arrival
      }
    }
  }
  if (foreign) {
    ROS_WARN_THROTTLE(1.0,
                      "walker_driver: rejected a %s command from %s (obeying only %s: "
                      "~command_source); %llu rejected so far",
                      command_sub_.getTopic().c_str(), source.c_str(),
                      source_gate_.allowedText().c_str(),
                      static_cast<unsigned long long>(foreign_count));
    return false;
  }
  if (bad_stamp) {
    ROS_WARN_THROTTLE(1.0, "walker_driver: rejected a %s command from %s (not applied): %s",
                      command_sub_.getTopic().c_str(), source.c_str(),
                      walker_ros_utils::describeStamp(msg->header.stamp, ros_now,
                                                      options_.command_stamp_window, verdict)
                          .c_str());
  }
  link_.wake();
  return !bad_stamp;
}

void DriverNode::drainMailbox(double now) {
  std::vector<std::function<void(double)>> jobs;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    for (const auto& c : commands_) {
      if (c.stamp_rejected) {
        core_.onCommandStampRejected();
      } else {
        core_.onCommand(c.torque_nm, c.received_s);
      }
    }
    commands_.clear();
    jobs.swap(jobs_);
  }
  for (auto& job : jobs) {
    job(now);
  }
}

void DriverNode::publishJoints(const JointSample& s, const ros::Time& stamp) {
  joint_msg_.header.stamp = stamp;
  for (int j = 0; j < kJointCount; ++j) {
    joint_msg_.position[j] = s.position_rad[j];
    joint_msg_.velocity[j] = s.velocity_radps[j];
    joint_msg_.effort[j] = 0.0;
  }
  joint_msg_.effort[kHip] = s.hip_effort_nm;
  joint_pub_.publish(joint_msg_);
}

void DriverNode::ioLoop() {
  std::vector<std::uint8_t> tx(DriverCore::kPollBufferSize);
  Reported last{core_.state(), 0, 0};
  while (running_) {
    double now = steadyNow();
    openPortIfDue(now);
    const double wake_at = link_.isOpen() ? core_.nextWakeup(now) : link_.nextOpenS();
    const SerialLink::Events events = link_.wait(now, wake_at, 0.1);
    now = steadyNow();
    drainMailbox(now);
    std::string err;
    bool lost = events.readable && !readPort(now, &err);
    if (!lost && link_.isOpen()) {
      lost = !writePort(now, &tx, &err);
    }
    if (lost) {
      onPortLost(now, err);
    }
    reportChanges(&last);
  }
  if (link_.isOpen()) {
    link_.close();
    core_.onPortClosed(steadyNow());
  }
}

void DriverNode::openPortIfDue(double now) {
  std::string err;
  switch (link_.openIfDue(now, &err)) {
    case SerialLink::Opening::kOpened:
      core_.onPortOpened(now);
      ROS_INFO("walker_driver: opened %s", options_.port.c_str());
      setPortError("");
      break;
    case SerialLink::Opening::kFailed:
      setPortError(err);
      break;
    case SerialLink::Opening::kNone:
      break;
  }
}

// Every byte there is, to the core (which publishes a JointState per State frame, all stamped
// with this arrival). False: the port is lost (*err).
bool DriverNode::readPort(double now, std::string* err) {
  const ros::Time stamp = ros::Time::now();
  return link_.readAll(
      now,
      [&](const std::uint8_t* data, std::size_t n) {
        core_.onBytes(data, n, now, [&](const JointSample& s) { publishJoints(s, stamp); });
      },
      err);
}

// What the core has to send now. False: the port is lost (*err).
bool DriverNode::writePort(double now, std::vector<std::uint8_t>* tx, std::string* err) {
  const std::size_t k = core_.poll(now, tx->data(), tx->size());
  if (k == 0) {
    return true;
  }
  const long w = link_.write(now, tx->data(), k, err);
  if (w < 0) {
    return false;
  }
  if (static_cast<std::size_t>(w) < k) {
    ++tx_overflows_;
  }
  return true;
}

// The link closed itself (SerialLink: reopened after reconnect_period).
void DriverNode::onPortLost(double now, const std::string& err) {
  core_.onPortClosed(now);
  ROS_ERROR("walker_driver: lost %s (%s): torque zero, reconnecting every %.2f s",
            options_.port.c_str(), err.c_str(), options_.reconnect_period_s);
  setPortError("lost: " + err);
}

void DriverNode::reportChanges(Reported* last) {
  if (core_.counters().command_timeouts != last->command_timeouts) {
    last->command_timeouts = core_.counters().command_timeouts;
    ROS_WARN(
        "walker_driver: command timeout: no walker/hip_torque for %.1f ms, holding zero "
        "torque (episode %llu)",
        (options_.core.command_timeout_s - kCommandLinkMarginS) * 1e3,
        static_cast<unsigned long long>(last->command_timeouts));
    force_diagnostics_ = true;
  }
  const DriverState state = core_.state();
  if (core_.counters().reading_faults != last->reading_faults) {
    // One line for the fault and the transition it made.
    last->reading_faults = core_.counters().reading_faults;
    const DriverSnapshot s = core_.snapshot(steadyNow());
    ROS_ERROR(
        "walker_driver: %s -> fault: implausible reading: %s; torque zero, Disable sent; "
        "~enable clears it once the readings are plausible",
        stateName(last->state), describeReading(s.latched_reading).c_str());
    last->state = state;
    force_diagnostics_ = true;
  }
  if (state != last->state) {
    logTransition(last->state, state);
    last->state = state;
    force_diagnostics_ = true;
  }
}

void DriverNode::setPortError(const std::string& err) {
  std::lock_guard<std::mutex> lock(mailbox_mutex_);
  if (!err.empty() && err != port_error_) {
    ROS_WARN("walker_driver: cannot open %s: %s (retrying every %.2f s)", options_.port.c_str(),
             err.c_str(), options_.reconnect_period_s);
  }
  port_error_ = err;
}

void DriverNode::logTransition(DriverState from, DriverState to) {
  const DriverSnapshot s = core_.snapshot(steadyNow());
  if (to == DriverState::kEnabled || to == DriverState::kConnectedDisabled) {
    ROS_INFO("walker_driver: %s -> %s", stateName(from), stateName(to));
  } else if (to == DriverState::kFault) {
    ROS_ERROR("walker_driver: %s -> fault (%s): torque zero; call ~enable to clear",
              stateName(from), diagnostics::faultNames(s.device_faults).c_str());
  } else {
    ROS_WARN("walker_driver: %s -> %s: torque zero", stateName(from), stateName(to));
  }
}

}  // namespace walker_driver

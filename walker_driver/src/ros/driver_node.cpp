// walker_driver_node: the wiring (topics, services, diagnostics, the I/O thread) and main. The
// class and the threads: driver_node.h.
#include "driver_node.h"

#include <walker_ros_utils/master_watch.h>
#include <walker_ros_utils/param_checks.h>

#include "walker_control/joint_names.h"

namespace walker_driver {

DriverNode::DriverNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeOptions& options)
    : nh_(nh),
      pnh_(pnh),
      options_(options),
      core_(options.core),
      port_end_(options.port, options.baud),
      link_(&port_end_, options.reconnect_period_s),
      updater_(nh, pnh),
      source_gate_(options.command_sources) {}

bool DriverNode::start(std::string* error) {
  if (!link_.canWake()) {
    *error = "eventfd failed";
    return false;
  }
  advertiseTopics();
  advertiseServices();
  startDiagnostics();
  running_ = true;
  io_thread_ = std::thread([this] { ioLoop(); });
  service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
  service_spinner_->start();
  logStart();
  return true;
}

void DriverNode::stop() {
  command_queue_.disable();
  if (service_spinner_) service_spinner_->stop();
  if (running_.exchange(false)) {
    link_.wake();
    io_thread_.join();
  }
}

void DriverNode::advertiseTopics() {
  joint_msg_.name.assign(walker_control::kWalkerJointNames.begin(),
                         walker_control::kWalkerJointNames.end());
  joint_msg_.position.resize(joint_msg_.name.size());
  joint_msg_.velocity.resize(joint_msg_.name.size());
  joint_msg_.effort.resize(joint_msg_.name.size());
  joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);

  // From the command source only (no other publisher is connected, walker_ros_utils/
  // guarded_subscriber.h), each message's bytes checked before it is built; the caller id is
  // checked again for each command (source_gate_).
  walker_ros_utils::GuardedSubscriptionOptions guarded;
  guarded.topic = "walker/hip_torque";
  guarded.sources = options_.command_sources;
  guarded.queue = &command_queue_;
  guarded.queue_size = 10;
  command_sub_ = walker_ros_utils::GuardedSubscriber<walker_msgs::HipTorque>(
      nh_, guarded, [this](const CommandEvent& e) { return onCommand(e); });
}

void DriverNode::advertiseService(const std::string& name, TriggerHandler handler) {
  ros::AdvertiseServiceOptions ao;
  ao.init<std_srvs::Trigger>(
      name, [handler](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
        handler(&res);
        return true;
      });
  ao.callback_queue = &service_queue_;
  services_.push_back(pnh_.advertiseService(ao));
}

void DriverNode::advertiseServices() {
  advertiseService("enable", [this](std_srvs::Trigger::Response* r) { enableService(r); });
  advertiseService("disable", [this](std_srvs::Trigger::Response* r) { disableService(r); });
  advertiseService("estop", [this](std_srvs::Trigger::Response* r) { estopService(r); });
  advertiseService("reset_estop", [this](std_srvs::Trigger::Response* r) { resetEstopService(r); });
  advertiseService("calibrate", [this](std_srvs::Trigger::Response* r) { calibrateService(r); });
}

void DriverNode::startDiagnostics() {
  updater_.setHardwareID("walker serial device at " + options_.port);
  updater_.add("safety", this, &DriverNode::diagnoseSafety);
  updater_.add("link", this, &DriverNode::diagnoseLink);
  diag_timer_ =
      nh_.createSteadyTimer(ros::WallDuration(0.05), [this](const ros::SteadyTimerEvent&) {
        if (force_diagnostics_.exchange(false)) {
          updater_.force_update();
        } else {
          updater_.update();
        }
      });
}

void DriverNode::logStart() const {
  ROS_INFO(
      "walker_driver: port %s at %d baud; command timeout %.3f s, device timeout %.3f s, max "
      "torque %.2f N m, rate limit %.0f N m/s, gear %.1f, Kt %.3f N m/A, auto_enable %s",
      options_.port.c_str(), options_.baud, options_.core.command_timeout_s,
      options_.core.device_timeout_s, options_.core.max_torque_nm,
      options_.core.max_torque_rate_nm_per_s, options_.core.units.gear_ratio,
      options_.core.units.torque_constant_nm_per_a, options_.core.auto_enable ? "on" : "off");
  if (options_.command_sources.empty()) {
    ROS_WARN(
        "walker_driver: %s is '': commands from EVERY publisher of %s are obeyed (unsafe: a "
        "second publisher drives the hip)",
        pnh_.resolveName("command_source").c_str(), command_sub_.getTopic().c_str());
  } else {
    ROS_INFO(
        "walker_driver: obeying %s from %s only; command stamps from %.3f s old to %.3f s "
        "ahead",
        command_sub_.getTopic().c_str(), source_gate_.allowedText().c_str(),
        options_.command_stamp_window.max_age_s, options_.command_stamp_window.max_ahead_s);
  }
}

// ---- services (service thread)

void DriverNode::waitForRequest(std::uint32_t id, std_srvs::Trigger::Response* res) {
  const double deadline = steadyNow() + 1.0;
  while (steadyNow() < deadline) {
    const RequestStatus st = inLoop<RequestStatus>(
        [this, id](double) { return core_.requestStatus(id); },
        RequestStatus{RequestOutcome::kFailed, "the driver is shutting down"});
    if (st.outcome == RequestOutcome::kSucceeded || st.outcome == RequestOutcome::kFailed) {
      res->success = st.outcome == RequestOutcome::kSucceeded;
      res->message = st.message;
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  res->success = false;
  res->message = "no answer from the device within 1 s";
}

void DriverNode::enableService(std_srvs::Trigger::Response* res) {
  std::string why;
  const std::uint32_t id =
      inLoop<std::uint32_t>([this, &why](double now) { return core_.requestEnable(now, &why); }, 0);
  if (id == 0) {
    res->success = false;
    res->message = why.empty() ? "the driver is shutting down" : why;
  } else {
    waitForRequest(id, res);
  }
  ROS_INFO("walker_driver: enable: %s", res->message.c_str());
}

void DriverNode::disableService(std_srvs::Trigger::Response* res) {
  const std::uint32_t id =
      inLoop<std::uint32_t>([this](double now) { return core_.requestDisable(now); }, 0);
  waitForRequest(id, res);
  ROS_INFO("walker_driver: disable: %s", res->message.c_str());
}

void DriverNode::estopService(std_srvs::Trigger::Response* res) {
  inLoop<bool>(
      [this](double now) {
        core_.estop(now);
        return true;
      },
      false);
  res->success = true;
  res->message = "e-stop latched: torque zero, Disable sent; ~reset_estop, then ~enable, to resume";
  ROS_WARN("walker_driver: %s", res->message.c_str());
}

void DriverNode::resetEstopService(std_srvs::Trigger::Response* res) {
  std::string why;
  res->success = inLoop<bool>([this, &why](double) { return core_.resetEstop(&why); }, false);
  res->message = why;
  ROS_INFO("walker_driver: reset_estop: %s", why.c_str());
}

void DriverNode::calibrateService(std_srvs::Trigger::Response* res) {
  std::string why;
  JointCalibration cal;
  res->success = inLoop<bool>(
      [this, &why, &cal](double) {
        const bool ok = core_.calibrate(&why);
        cal = core_.config().calibration;
        return ok;
      },
      false);
  res->message = why;
  if (!res->success) {
    ROS_WARN("walker_driver: calibrate refused: %s", why.c_str());
    return;
  }
  pnh_.setParam("calibration/hip_counts", cal.counts_at_pose[kHip]);
  pnh_.setParam("calibration/inner_knee_counts", cal.counts_at_pose[kInnerKnee]);
  pnh_.setParam("calibration/outer_knee_counts", cal.counts_at_pose[kOuterKnee]);
  ROS_INFO("walker_driver: %s (pose: hip %.4f, knees %.4f / %.4f rad; stored in %s)", why.c_str(),
           cal.pose_rad[kHip], cal.pose_rad[kInnerKnee], cal.pose_rad[kOuterKnee],
           pnh_.resolveName("calibration").c_str());
}

}  // namespace walker_driver

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_driver");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  walker_driver::NodeOptions options;
  std::string error;
  if (!walker_driver::loadOptions(nh, pnh, &options, &error)) {
    ROS_FATAL("%s", walker_ros_utils::notStartingBecause("walker_driver", error).c_str());
    return 1;
  }
  walker_driver::DriverNode node(nh, pnh, options);
  if (!node.start(&error)) {
    ROS_FATAL("walker_driver: %s", error.c_str());
    return 1;
  }
  walker_ros_utils::MasterWatch::instance();  // reports a lost master, registers again
  ros::spin();
  node.stop();
  return 0;
}

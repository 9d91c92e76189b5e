// walker_driver_node: the hardware servo driver. A thin roscpp wrapper of DriverCore (which
// holds every safety behaviour and is unit-tested without ROS): the serial port (termios, raw;
// a pseudo-terminal works the same), /joint_states with the simulator's names and units, the
// HipTorque commands the simulator takes, std_srvs services, diagnostics.
//
// Threads: one I/O thread owns the port and the DriverCore; the command callback runs inline on
// roscpp's poll thread (walker_control's InlineCallbackQueue: no spinner hand-over on the way
// to the device), the services on a callback queue of their own; both hand their work to the
// I/O thread through a mailbox (a mutex-guarded queue and an eventfd that wakes the I/O thread's
// ppoll), so the core is never shared; diagnostics run on the global queue and ask the I/O thread
// for a snapshot.
//
// Commands are obeyed from one source (command_source, by default the controller: walker_control
// resolved in the driver's namespace; walker_ros_utils/command_source.h), the others are
// rejected and counted; a command's stamp is judged with total arithmetic
// (walker_ros_utils/stamp_checks.h: no ros::Duration, which throws beyond 32-bit seconds), and
// one out of its window is counted and never applied.
#include <diagnostic_updater/diagnostic_updater.h>
#include <poll.h>
#include <pthread.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sched.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <sys/eventfd.h>
#include <unistd.h>
#include <walker_control/knee_stoppers.h>
#include <walker_msgs/HipTorque.h>
#include <walker_ros_utils/callback_queues.h>
#include <walker_ros_utils/command_source.h>
#include <walker_ros_utils/master_watch.h>
#include <walker_ros_utils/param_checks.h>
#include <walker_ros_utils/stamp_checks.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <future>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "driver_params.h"
#include "walker_driver/driver_core.h"
#include "walker_driver/serial_port.h"

namespace walker_driver {
namespace {

double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string faultNames(std::uint16_t faults) {
  namespace f = protocol::fault;
  static const std::pair<std::uint16_t, const char*> kNames[] = {
      {f::kOvercurrent, "overcurrent"},
      {f::kMotorEncoder, "motor_encoder"},
      {f::kInnerKneeEncoder, "inner_knee_encoder"},
      {f::kOuterKneeEncoder, "outer_knee_encoder"},
      {f::kCommandTimeout, "command_timeout"},
      {f::kAmplifierAlarm, "amplifier_alarm"},
      {f::kSupplyVoltage, "supply_voltage"},
      {f::kOverTemperature, "over_temperature"},
  };
  std::string s;
  for (const auto& n : kNames) {
    if (faults & n.first) {
      s += (s.empty() ? "" : ", ") + std::string(n.second);
    }
  }
  if (faults & ~f::kDefinedMask) {
    s += (s.empty() ? "" : ", ") + std::string("reserved bits");
  }
  return s.empty() ? "none" : s;
}

std::string statusNames(std::uint16_t st) {
  namespace s = protocol::status;
  std::string r;
  auto add = [&r](const char* n) { r += (r.empty() ? "" : ", ") + std::string(n); };
  if (st & s::kEnabled) add("enabled");
  if (st & s::kEstop) add("estop");
  if (st & s::kFault) add("fault");
  if (st & s::kCommandValid) add("command_valid");
  if (st & s::kCurrentLimited) add("current_limited");
  return r.empty() ? "none" : r;
}

std::string ms(double seconds) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << seconds * 1e3;
  return s.str();
}

}  // namespace

struct NodeOptions {
  std::string port;
  int baud = protocol::kDefaultBaudRate;
  double reconnect_period_s = 0.5;
  bool publish_outer_knee_right = true;
  // The caller ids obeyed on walker/hip_torque; empty: every publisher (unsafe).
  std::vector<std::string> command_sources;
  walker_ros_utils::StampWindow command_stamp_window;
  DriverConfig core;
};

// command_source: a node name, a list of node names (resolved in the driver's namespace, as
// caller ids are full names), or '' for every publisher. Default: walker_control.
std::vector<std::string> loadCommandSources(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                                            walker_ros_utils::ParamChecker* p) {
  const std::string kName = "command_source";
  std::vector<std::string> names;
  XmlRpc::XmlRpcValue v;
  if (!pnh.hasParam(kName)) {
    names.push_back("walker_control");
  } else if (pnh.getParam(kName, v)) {
    const char* kUse = "must be a node name, a list of node names, or '' (every publisher)";
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      const std::string x = static_cast<std::string>(v);
      if (!x.empty()) {
        names.push_back(x);
      }
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      if (v.size() == 0) {
        p->fail(kName,
                "is an empty list, which would obey no publisher: name the controller, or "
                "'' for every publisher");
      }
      for (int i = 0; i < v.size(); ++i) {
        if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString ||
            static_cast<std::string>(v[i]).empty()) {
          p->fail(kName, std::string("[") + std::to_string(i) + "] " + kUse);
        } else {
          names.push_back(static_cast<std::string>(v[i]));
        }
      }
    } else {
      p->fail(kName, kUse);
    }
  }
  std::vector<std::string> resolved;
  for (const auto& n : names) {
    try {
      resolved.push_back(nh.resolveName(n));
    } catch (const ros::InvalidNameException& e) {
      p->fail(kName, "names '" + n + "', which is not a valid node name: " + e.what());
    }
  }
  return resolved;
}

// Reads and checks every private parameter (walker_ros_utils::ParamChecker: the resolved name,
// the value and the allowed range for each bad one). False: *error has one line per problem.
bool loadOptions(ros::NodeHandle& nh, ros::NodeHandle& pnh, NodeOptions* o, std::string* error) {
  using walker_ros_utils::ParamChecker;
  const walker_ros_utils::ParamTable& table = driverParams();
  auto spec = [&table](const char* name) -> const walker_ros_utils::ParamSpec& {
    return walker_ros_utils::findParam(table, name);
  };
  ParamChecker p(pnh);
  o->port = p.text(spec("port"));
  if (o->port.empty()) {
    p.fail("port", "is empty: name the serial device, e.g. /dev/ttyUSB0");
  }
  o->baud = p.integer(spec("baud"));
  if (!isSupportedBaud(o->baud)) {
    p.fail("baud", "= " + std::to_string(o->baud) + " is not a supported rate: use one of " +
                       supportedBaudList());
  }
  o->reconnect_period_s = p.number(spec("reconnect_period"));
  o->publish_outer_knee_right = p.boolean(spec("publish_outer_knee_right"));
  (void)spec("command_source");  // a string or a list: loadCommandSources
  o->command_sources = loadCommandSources(nh, pnh, &p);
  o->command_stamp_window.max_age_s = p.number(spec("max_command_stamp_age"));
  o->command_stamp_window.max_ahead_s = p.number(spec("max_command_stamp_ahead"));

  DriverConfig& c = o->core;
  c.command_timeout_s = p.number(spec("command_timeout"));
  c.device_timeout_s = p.number(spec("device_timeout"));
  c.heartbeat_period_s = p.number(spec("heartbeat_period"));
  c.ack_timeout_s = p.number(spec("ack_timeout"));
  c.request_attempts = p.integer(spec("request_attempts"));
  c.reject_torque_nm = p.number(spec("reject_torque"));
  c.max_torque_nm = p.number(spec("max_torque"));
  if (p.ok() && !(c.max_torque_nm <= c.reject_torque_nm)) {
    p.fail("max_torque", "= " + std::to_string(c.max_torque_nm) + " N m must not exceed " +
                             p.resolved("reject_torque") + " = " +
                             std::to_string(c.reject_torque_nm) + " N m");
  }
  c.max_torque_rate_nm_per_s = p.number(spec("max_torque_rate"));
  c.units.gear_ratio = p.number(spec("gear_ratio"));
  c.units.motor_counts_per_rev = p.number(spec("motor_counts_per_rev"));
  c.units.knee_counts_per_rev = p.number(spec("knee_counts_per_rev"));
  c.units.torque_constant_nm_per_a = p.number(spec("torque_constant"));
  const char* sign_names[kJointCount] = {"hip_sign", "inner_knee_sign", "outer_knee_sign"};
  for (int j = 0; j < kJointCount; ++j) {
    c.signs[j] = p.integer(spec(sign_names[j]));
    if (c.signs[j] == 0) {
      p.fail(sign_names[j], "= 0 is not allowed: use 1 or -1");
      c.signs[j] = 1;
    }
  }
  c.current_sign = p.integer(spec("current_sign"));
  if (c.current_sign == 0) {
    p.fail("current_sign", "= 0 is not allowed: use 1 or -1");
    c.current_sign = 1;
  }
  c.velocity_cutoff_hz = p.number(spec("velocity_cutoff"));
  c.auto_enable = p.boolean(spec("auto_enable"));

  // The calibration pose: hip 0 and the knees on their stoppers, whose angles (-phi_off) are
  // the URDF's lower limits of inner_knee and outer_knee (walker_control::kneeStoppersFromUrdf,
  // the controller's reading of them).
  double inner_stopper = 0.0;
  double outer_stopper = 0.0;
  const std::string description_param = p.text(spec("robot_description_param"));
  std::string urdf;
  if (nh.getParam(description_param, urdf)) {
    const std::string why =
        walker_control::kneeStoppersFromUrdf(urdf, &inner_stopper, &outer_stopper);
    if (!why.empty()) {
      inner_stopper = outer_stopper = 0.0;
      p.fail(description_param, "is not a usable walker URDF: " + why);
    }
  } else {
    ROS_WARN("walker_driver: %s is not set: the calibration pose takes the knee stoppers at 0 rad",
             nh.resolveName(description_param).c_str());
  }
  const char* count_names[kJointCount] = {"calibration/hip_counts", "calibration/inner_knee_counts",
                                          "calibration/outer_knee_counts"};
  const char* pose_names[kJointCount] = {"calibration/hip_rad", "calibration/inner_knee_rad",
                                         "calibration/outer_knee_rad"};
  const double pose_defaults[kJointCount] = {0.0, inner_stopper, outer_stopper};
  for (int j = 0; j < kJointCount; ++j) {
    c.calibration.counts_at_pose[j] = p.integer(spec(count_names[j]));
    c.calibration.pose_rad[j] = p.number(spec(pose_names[j]), pose_defaults[j]);
  }
  if (p.ok()) {
    const std::string why = c.validate();
    if (!why.empty()) {
      p.fail("(driver)", why);
    }
  }
  for (const auto& name : p.unknownParameters()) {
    if (name == pnh.resolveName("command_source")) {
      continue;  // read by loadCommandSources (a string or a list)
    }
    ROS_WARN("walker_driver: unknown parameter %s (ignored; a typo?)", name.c_str());
  }
  *error = p.errorText();
  return p.ok();
}

class DriverNode {
 public:
  DriverNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeOptions& options)
      : nh_(nh),
        pnh_(pnh),
        options_(options),
        core_(options.core),
        updater_(nh, pnh),
        source_gate_(options.command_sources) {}

  ~DriverNode() { stop(); }

  bool start(std::string* error) {
    event_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (event_fd_ < 0) {
      *error = "eventfd failed";
      return false;
    }
    joint_msg_.name = {"hip", "inner_knee", "outer_knee"};
    if (options_.publish_outer_knee_right) {
      joint_msg_.name.push_back("outer_knee_right");  // the mimic of outer_knee (linked shanks)
    }
    joint_msg_.position.resize(joint_msg_.name.size());
    joint_msg_.velocity.resize(joint_msg_.name.size());
    joint_msg_.effort.resize(joint_msg_.name.size());
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);

    // A MessageEvent callback: the publisher's caller id decides whether the command is obeyed.
    ros::SubscribeOptions so;
    so.initByFullCallbackType<const CommandEvent&>("walker/hip_torque", 10,
                                                   [this](const CommandEvent& e) { onCommand(e); });
    so.callback_queue = &command_queue_;
    so.transport_hints = ros::TransportHints().tcpNoDelay();
    command_sub_ = nh_.subscribe(so);

    auto service = [this](const std::string& name,
                          std::function<void(std_srvs::Trigger::Response&)> f) {
      ros::AdvertiseServiceOptions ao;
      ao.init<std_srvs::Trigger>(
          name, [f](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
            f(res);
            return true;
          });
      ao.callback_queue = &service_queue_;
      services_.push_back(pnh_.advertiseService(ao));
    };
    service("enable", [this](std_srvs::Trigger::Response& r) { enableService(&r); });
    service("disable", [this](std_srvs::Trigger::Response& r) { disableService(&r); });
    service("estop", [this](std_srvs::Trigger::Response& r) { estopService(&r); });
    service("reset_estop", [this](std_srvs::Trigger::Response& r) { resetEstopService(&r); });
    service("calibrate", [this](std_srvs::Trigger::Response& r) { calibrateService(&r); });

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

    running_ = true;
    io_thread_ = std::thread([this] { ioLoop(); });
    service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
    service_spinner_->start();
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
    return true;
  }

  void stop() {
    command_queue_.disable();
    if (service_spinner_) service_spinner_->stop();
    if (running_.exchange(false)) {
      wake();
      io_thread_.join();
    }
    if (event_fd_ >= 0) {
      ::close(event_fd_);
      event_fd_ = -1;
    }
  }

 private:
  using CommandEvent = ros::MessageEvent<walker_msgs::HipTorque const>;

  struct PendingCommand {
    double torque_nm;
    double received_s;
    bool stamp_rejected;  // counted by the core, not applied
  };

  void wake() {
    const std::uint64_t one = 1;
    if (event_fd_ >= 0) {
      (void)!::write(event_fd_, &one, sizeof(one));
    }
  }

  // Runs f(now) in the I/O thread (it owns the core) and returns its result; a default value
  // when the I/O thread does not answer within a second (shutting down).
  template <typename R>
  R inLoop(std::function<R(double)> f, R fallback) {
    auto task = std::make_shared<std::packaged_task<R(double)>>(f);
    std::future<R> result = task->get_future();
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      jobs_.push_back([task](double now) { (*task)(now); });
    }
    wake();
    if (result.wait_for(std::chrono::seconds(1)) != std::future_status::ready) {
      return fallback;
    }
    return result.get();
  }

  // roscpp's poll thread (inline). Only the command source is obeyed; a stamp out of its
  // window (or malformed) is counted and not applied. Never throws: the stamp arithmetic is on
  // 64-bit nanoseconds (stamp_checks.h), not ros::Duration.
  void onCommand(const CommandEvent& event) {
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
      return;
    }
    if (bad_stamp) {
      ROS_WARN_THROTTLE(1.0, "walker_driver: rejected a %s command from %s (not applied): %s",
                        command_sub_.getTopic().c_str(), source.c_str(),
                        walker_ros_utils::describeStamp(msg->header.stamp, ros_now,
                                                        options_.command_stamp_window, verdict)
                            .c_str());
    }
    wake();
  }

  void drainMailbox(double now) {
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

  void publishJoints(const JointSample& s, const ros::Time& stamp) {
    joint_msg_.header.stamp = stamp;
    for (int j = 0; j < kJointCount; ++j) {
      joint_msg_.position[j] = s.position_rad[j];
      joint_msg_.velocity[j] = s.velocity_radps[j];
      joint_msg_.effort[j] = 0.0;
    }
    joint_msg_.effort[kHip] = s.hip_effort_nm;
    if (options_.publish_outer_knee_right) {
      joint_msg_.position[3] = s.position_rad[kOuterKnee];
      joint_msg_.velocity[3] = s.velocity_radps[kOuterKnee];
      joint_msg_.effort[3] = 0.0;
    }
    joint_pub_.publish(joint_msg_);
  }

  void ioLoop() {
    std::vector<std::uint8_t> rx(4096);
    std::vector<std::uint8_t> tx(DriverCore::kPollBufferSize);
    double next_open_s = 0.0;
    DriverState last_state = core_.state();
    std::uint64_t last_command_timeouts = 0;
    while (running_) {
      double now = steadyNow();
      if (!port_.isOpen() && now >= next_open_s) {
        std::string err;
        if (port_.open(options_.port, options_.baud, &err)) {
          core_.onPortOpened(now);
          ROS_INFO("walker_driver: opened %s", options_.port.c_str());
          setPortError("");
        } else {
          next_open_s = now + options_.reconnect_period_s;
          setPortError(err);
        }
      }
      const double wake_at = port_.isOpen() ? core_.nextWakeup(now) : next_open_s;
      const double wait = std::clamp(wake_at - now, 0.0, 0.1);
      timespec ts;
      ts.tv_sec = static_cast<time_t>(wait);
      ts.tv_nsec = static_cast<long>((wait - static_cast<double>(ts.tv_sec)) * 1e9);
      pollfd fds[2] = {{event_fd_, POLLIN, 0}, {port_.fd(), POLLIN, 0}};
      ppoll(fds, port_.isOpen() ? 2 : 1, &ts, nullptr);
      now = steadyNow();
      if (fds[0].revents & POLLIN) {
        std::uint64_t v;
        (void)!::read(event_fd_, &v, sizeof(v));
      }
      drainMailbox(now);

      bool lost = false;
      std::string err;
      if (port_.isOpen() && (fds[1].revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL))) {
        const ros::Time stamp = ros::Time::now();
        for (;;) {
          const long n = port_.read(rx.data(), rx.size(), &err);
          if (n < 0) {
            lost = true;
            break;
          }
          if (n == 0) {
            break;
          }
          core_.onBytes(rx.data(), static_cast<std::size_t>(n), now,
                        [&](const JointSample& s) { publishJoints(s, stamp); });
          if (static_cast<std::size_t>(n) < rx.size()) {
            break;
          }
        }
      }
      if (!lost && port_.isOpen()) {
        const std::size_t k = core_.poll(now, tx.data(), tx.size());
        if (k > 0) {
          const long w = port_.write(tx.data(), k, &err);
          if (w < 0) {
            lost = true;
          } else if (static_cast<std::size_t>(w) < k) {
            ++tx_overflows_;
          }
        }
      }
      if (lost) {
        port_.close();
        core_.onPortClosed(now);
        next_open_s = now + options_.reconnect_period_s;
        ROS_ERROR("walker_driver: lost %s (%s): torque zero, reconnecting every %.2f s",
                  options_.port.c_str(), err.c_str(), options_.reconnect_period_s);
        setPortError("lost: " + err);
      }
      if (core_.counters().command_timeouts != last_command_timeouts) {
        last_command_timeouts = core_.counters().command_timeouts;
        ROS_WARN(
            "walker_driver: command timeout: no walker/hip_torque for %.1f ms, holding zero "
            "torque (episode %llu)",
            (options_.core.command_timeout_s - kCommandLinkMarginS) * 1e3,
            static_cast<unsigned long long>(last_command_timeouts));
        force_diagnostics_ = true;
      }
      const DriverState state = core_.state();
      if (state != last_state) {
        logTransition(last_state, state);
        last_state = state;
        force_diagnostics_ = true;
      }
    }
    if (port_.isOpen()) {
      port_.close();
      core_.onPortClosed(steadyNow());
    }
  }

  void setPortError(const std::string& err) {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    if (!err.empty() && err != port_error_) {
      ROS_WARN("walker_driver: cannot open %s: %s (retrying every %.2f s)", options_.port.c_str(),
               err.c_str(), options_.reconnect_period_s);
    }
    port_error_ = err;
  }

  void logTransition(DriverState from, DriverState to) {
    const DriverSnapshot s = core_.snapshot(steadyNow());
    if (to == DriverState::kEnabled || to == DriverState::kConnectedDisabled) {
      ROS_INFO("walker_driver: %s -> %s", stateName(from), stateName(to));
    } else if (to == DriverState::kFault) {
      ROS_ERROR("walker_driver: %s -> fault (%s): torque zero; call ~enable to clear",
                stateName(from), faultNames(s.device_faults).c_str());
    } else {
      ROS_WARN("walker_driver: %s -> %s: torque zero", stateName(from), stateName(to));
    }
  }

  // ---- services (service thread)

  void waitForRequest(std::uint32_t id, std_srvs::Trigger::Response* res) {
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

  void enableService(std_srvs::Trigger::Response* res) {
    std::string why;
    const std::uint32_t id = inLoop<std::uint32_t>(
        [this, &why](double now) { return core_.requestEnable(now, &why); }, 0);
    if (id == 0) {
      res->success = false;
      res->message = why.empty() ? "the driver is shutting down" : why;
    } else {
      waitForRequest(id, res);
    }
    ROS_INFO("walker_driver: enable: %s", res->message.c_str());
  }

  void disableService(std_srvs::Trigger::Response* res) {
    const std::uint32_t id =
        inLoop<std::uint32_t>([this](double now) { return core_.requestDisable(now); }, 0);
    waitForRequest(id, res);
    ROS_INFO("walker_driver: disable: %s", res->message.c_str());
  }

  void estopService(std_srvs::Trigger::Response* res) {
    inLoop<bool>(
        [this](double now) {
          core_.estop(now);
          return true;
        },
        false);
    res->success = true;
    res->message =
        "e-stop latched: torque zero, Disable sent; ~reset_estop, then ~enable, to resume";
    ROS_WARN("walker_driver: %s", res->message.c_str());
  }

  void resetEstopService(std_srvs::Trigger::Response* res) {
    std::string why;
    res->success = inLoop<bool>([this, &why](double) { return core_.resetEstop(&why); }, false);
    res->message = why;
    ROS_INFO("walker_driver: reset_estop: %s", why.c_str());
  }

  void calibrateService(std_srvs::Trigger::Response* res) {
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
    if (res->success) {
      pnh_.setParam("calibration/hip_counts", cal.counts_at_pose[kHip]);
      pnh_.setParam("calibration/inner_knee_counts", cal.counts_at_pose[kInnerKnee]);
      pnh_.setParam("calibration/outer_knee_counts", cal.counts_at_pose[kOuterKnee]);
      ROS_INFO("walker_driver: %s (pose: hip %.4f, knees %.4f / %.4f rad; stored in %s)",
               why.c_str(), cal.pose_rad[kHip], cal.pose_rad[kInnerKnee], cal.pose_rad[kOuterKnee],
               pnh_.resolveName("calibration").c_str());
    } else {
      ROS_WARN("walker_driver: calibrate refused: %s", why.c_str());
    }
  }

  // ---- diagnostics (global queue)

  struct DiagData {
    DriverSnapshot snap;
    LatencyWindow::Summary rtt;
    LatencyWindow::Summary line;
    bool valid = false;
  };

  DiagData diagData() {
    DiagData d = inLoop<DiagData>(
        [this](double now) {
          DiagData r;
          r.snap = core_.snapshot(now);
          r.rtt = core_.roundTrip().summary();
          r.line = core_.lineTime().summary();
          r.valid = true;
          return r;
        },
        DiagData{});
    return d;
  }

  void diagnoseSafety(diagnostic_updater::DiagnosticStatusWrapper& st) {
    using diagnostic_msgs::DiagnosticStatus;
    const DiagData d = diagData();
    if (!d.valid) {
      st.summary(DiagnosticStatus::ERROR, "the I/O thread does not answer");
      return;
    }
    const DriverSnapshot& s = d.snap;
    const DriverCounters& c = s.counters;
    std::string port_error;
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      port_error = port_error_;
    }
    const std::string timeout_ms = ms(options_.core.command_timeout_s);
    switch (s.state) {
      case DriverState::kDisconnected:
        st.summary(DiagnosticStatus::ERROR,
                   !s.port_open
                       ? "disconnected: " + (port_error.empty() ? "port closed" : port_error) +
                             "; torque zero"
                       : "disconnected: no State frames from the device; torque zero");
        break;
      case DriverState::kEstop:
        st.summary(DiagnosticStatus::ERROR,
                   s.host_estop ? "e-stop latched (host): torque zero; ~reset_estop, then ~enable"
                                : "e-stop: the device's e-stop circuit is open; torque zero");
        break;
      case DriverState::kFault:
        st.summary(DiagnosticStatus::ERROR, "device fault (" + faultNames(s.device_faults) +
                                                "): torque zero; ~enable clears it");
        break;
      case DriverState::kEnabled:
        if (!s.have_command) {
          st.summary(DiagnosticStatus::WARN, "enabled, waiting for walker/hip_torque: torque zero");
        } else if (!s.command_fresh) {
          st.summary(DiagnosticStatus::WARN,
                     "command timeout: no walker/hip_torque for more than " + timeout_ms +
                         " ms, holding zero torque");
        } else {
          st.summary(DiagnosticStatus::OK, "enabled");
        }
        break;
      case DriverState::kConnectedDisabled:
        st.summary(DiagnosticStatus::OK,
                   s.request_pending ? "connected, disabled (request pending)"
                   : s.enable_required && options_.core.auto_enable
                       ? "connected, disabled (~enable: after an e-stop or ~disable auto_enable "
                         "waits for it)"
                       : "connected, disabled (~enable)");
        break;
    }
    if (c.commands_nan + c.commands_out_of_range > last_rejected_) {
      st.mergeSummary(DiagnosticStatus::WARN, "rejected NaN or out-of-range commands (zeroed)");
    }
    last_rejected_ = c.commands_nan + c.commands_out_of_range;
    if (c.commands_bad_stamp > last_bad_stamps_) {
      st.mergeSummary(DiagnosticStatus::WARN,
                      "rejected commands with a stamp out of range (not applied)");
    }
    last_bad_stamps_ = c.commands_bad_stamp;
    // The command source: a second publisher, and commands from a foreign one.
    const std::uint32_t publishers = command_sub_.getNumPublishers();
    std::uint64_t foreign = 0;
    std::string last_foreign;
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      foreign = source_gate_.rejected();
      last_foreign = source_gate_.lastForeignSource();
    }
    if (publishers > 1) {
      st.mergeSummary(DiagnosticStatus::WARN, std::to_string(publishers) + " publishers on " +
                                                  command_sub_.getTopic() + " (obeying only " +
                                                  source_gate_.allowedText() + ")");
      ROS_WARN_THROTTLE(10.0, "walker_driver: %u publishers on %s (obeying only %s)", publishers,
                        command_sub_.getTopic().c_str(), source_gate_.allowedText().c_str());
    }
    if (foreign > last_foreign_) {
      st.mergeSummary(DiagnosticStatus::WARN,
                      "rejected commands from a foreign source (" + last_foreign + ")");
    }
    last_foreign_ = foreign;
    st.add("state", stateName(s.state));
    st.add("host e-stop latched", s.host_estop);
    st.add("enable required (after an e-stop or disable)", s.enable_required);
    st.add("device status", statusNames(s.device_status));
    st.add("device faults", faultNames(s.device_faults));
    st.add("command fresh", s.command_fresh);
    st.add("command timeout (ms)", timeout_ms);
    st.add("command timeouts", c.command_timeouts);
    st.add("commands received", c.commands);
    st.add("commands rejected: NaN", c.commands_nan);
    st.add("commands rejected: out of range", c.commands_out_of_range);
    st.add("commands rejected: stamp out of range", c.commands_bad_stamp);
    st.add("commands rejected: foreign source", foreign);
    st.add("last foreign source", last_foreign.empty() ? std::string("none") : last_foreign);
    st.add("command source", source_gate_.allowedText());
    st.add("command publishers", publishers);
    st.add("max command stamp age (s)", options_.command_stamp_window.max_age_s);
    st.add("max command stamp ahead (s)", options_.command_stamp_window.max_ahead_s);
    st.add("commands clamped at max_torque", c.commands_clamped);
    st.add("torque frames rate-limited", c.commands_rate_limited);
    st.add("max torque (N m)", options_.core.max_torque_nm);
    st.add("max torque rate (N m/s)", options_.core.max_torque_rate_nm_per_s);
    st.add("torque sent (N m)", s.output_torque_nm);
    st.add("current sent (mA)", s.sent_current_ma);
    st.add("current applied by the device (mA)", s.applied_current_ma);
    st.add("current measured (mA)", s.measured_current_ma);
    st.add("device faults seen", c.device_faults);
    st.add("enable frames sent", c.enable_attempts);
    st.add("disable frames sent", c.disable_attempts);
    st.add("enables refused", c.enables_rejected);
    st.add("calibration counts (hip, inner, outer)",
           std::to_string(s.calibration.counts_at_pose[0]) + ", " +
               std::to_string(s.calibration.counts_at_pose[1]) + ", " +
               std::to_string(s.calibration.counts_at_pose[2]));
  }

  void diagnoseLink(diagnostic_updater::DiagnosticStatusWrapper& st) {
    using diagnostic_msgs::DiagnosticStatus;
    const DiagData d = diagData();
    if (!d.valid) {
      st.summary(DiagnosticStatus::ERROR, "the I/O thread does not answer");
      return;
    }
    const DriverSnapshot& s = d.snap;
    const protocol::DecoderStats& l = s.link;
    const DriverCounters& c = s.counters;
    // Link quality over the last period: accepted frames among those the device sent.
    const std::uint64_t ok = l.frames_ok - last_link_.frames_ok;
    const std::uint64_t lost =
        (l.dropped_frames - last_link_.dropped_frames) + (l.rejected() - last_link_.rejected());
    last_link_ = l;
    const double quality = ok + lost > 0 ? 100.0 * static_cast<double>(ok) / (ok + lost) : 0.0;
    if (!s.port_open) {
      st.summary(DiagnosticStatus::ERROR, "port closed");
    } else if (!s.device_alive) {
      st.summary(DiagnosticStatus::ERROR, "no State frames from the device");
    } else if (quality < 95.0) {
      std::ostringstream m;
      m.precision(3);
      m << "link degraded: " << quality << " % of the frames arrive intact";
      st.summary(DiagnosticStatus::WARN, m.str());
    } else {
      st.summary(DiagnosticStatus::OK, "link OK");
    }
    st.add("port", options_.port);
    st.add("baud", options_.baud);
    st.add("connections", c.connections);
    st.add("device timeouts", c.device_timeouts);
    st.add("link quality (%)", quality);
    st.add("state rate (Hz)", s.state_period_s > 0.0 ? 1.0 / s.state_period_s : 0.0);
    st.add("state frames", c.state_frames);
    st.add("frames ok", l.frames_ok);
    st.add("crc errors", l.crc_errors);
    st.add("cobs errors", l.cobs_errors);
    st.add("truncated", l.truncated);
    st.add("oversized", l.oversized);
    st.add("bad version", l.bad_version);
    st.add("unknown type", l.unknown_type);
    st.add("bad length", l.bad_length);
    st.add("late or duplicate frames (sequence)", l.out_of_order);
    st.add("dropped frames (sequence gaps)", l.dropped_frames);
    st.add("sequence resyncs", l.sequence_resyncs);
    st.add("late state frames (> 2 periods)", c.late_state_frames);
    st.add("bytes received", l.bytes_received);
    st.add("bytes discarded", l.bytes_discarded);
    st.add("bytes sent", c.bytes_sent);
    st.add("write overflows", tx_overflows_.load());
    st.add("device rx errors", s.device_rx_errors);
    st.add("round trip p50 (ms)", ms(d.rtt.p50));
    st.add("round trip p99 (ms)", ms(d.rtt.p99));
    st.add("round trip max (ms)", ms(d.rtt.max));
    st.add("line time p50 (ms)", ms(d.line.p50));
    st.add("line time p99 (ms)", ms(d.line.p99));
    LatencyWindow::Summary loop;
    {
      std::lock_guard<std::mutex> lock(mailbox_mutex_);
      loop = controller_loop_.summary();
    }
    st.add("controller loop p50 (ms)", ms(loop.p50));
    st.add("controller loop p99 (ms)", ms(loop.p99));
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  NodeOptions options_;
  DriverCore core_;  // the I/O thread's
  SerialPort port_;  // the I/O thread's
  diagnostic_updater::Updater updater_;

  walker_ros_utils::InlineCallbackQueue command_queue_;
  ros::CallbackQueue service_queue_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;
  ros::Publisher joint_pub_;
  ros::Subscriber command_sub_;
  std::vector<ros::ServiceServer> services_;
  ros::SteadyTimer diag_timer_;
  sensor_msgs::JointState joint_msg_;

  std::thread io_thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> force_diagnostics_{false};
  std::atomic<std::uint64_t> tx_overflows_{0};
  int event_fd_ = -1;

  std::mutex mailbox_mutex_;  // guards the five below
  std::vector<PendingCommand> commands_;
  std::vector<std::function<void(double)>> jobs_;
  std::string port_error_;
  LatencyWindow controller_loop_;
  walker_ros_utils::CommandSourceGate source_gate_;  // its allowed list is constant

  // diagnostics thread only
  protocol::DecoderStats last_link_;
  std::uint64_t last_rejected_ = 0;
  std::uint64_t last_bad_stamps_ = 0;
  std::uint64_t last_foreign_ = 0;
};

}  // namespace walker_driver

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_driver");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  walker_driver::NodeOptions options;
  std::string error;
  if (!walker_driver::loadOptions(nh, pnh, &options, &error)) {
    ROS_FATAL("walker_driver: bad parameters, not starting:\n%s", error.c_str());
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

// walker_driver_node: the hardware servo driver. A thin roscpp wrapper of DriverCore (which
// holds every safety behaviour and is unit-tested without ROS): the serial port (SerialLink:
// termios, raw; a pseudo-terminal works the same), /joint_states with the simulator's names and
// units, the HipTorque commands the simulator takes, std_srvs services, diagnostics.
//
// Threads: one I/O thread owns the link and the DriverCore (driver_io.cpp); the command callback
// runs inline on roscpp's poll thread (walker_ros_utils' InlineCallbackQueue: no spinner
// hand-over on the way to the device), the services on a callback queue of their own; both hand
// their work to the I/O thread through a mailbox (a mutex-guarded queue, then SerialLink::wake()
// ends the I/O thread's ppoll), so the core is never shared; diagnostics (driver_diagnostics.cpp)
// run on the global queue and ask the I/O thread for a snapshot.
//
// Commands are obeyed from one source (command_source, by default the controller: walker_control
// resolved in the driver's namespace; walker_ros_utils/command_source.h), the others are
// rejected and counted; a command's stamp is judged with total arithmetic
// (walker_ros_utils/stamp_checks.h: no ros::Duration, which throws beyond 32-bit seconds), and
// one out of its window is counted and never applied.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <walker_msgs/HipTorque.h>
#include <walker_ros_utils/callback_queues.h>
#include <walker_ros_utils/command_source.h>
#include <walker_ros_utils/guarded_subscriber.h>
#include <walker_ros_utils/stamp_checks.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "driver_params.h"  // NodeOptions
#include "walker_driver/driver_core.h"
#include "walker_driver/latency_window.h"
#include "walker_driver/serial_link.h"

namespace walker_driver {

inline double steadyNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Reads and checks every private parameter from the table of driver_params.h into NodeOptions
// (defined there; walker_ros_utils::ParamChecker: the resolved name, the value and the allowed
// range for each bad one). False: *error has one line per problem. driver_options.cpp.
bool loadOptions(ros::NodeHandle& nh, ros::NodeHandle& pnh, NodeOptions* o, std::string* error);

class DriverNode {
 public:
  DriverNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeOptions& options);
  ~DriverNode() { stop(); }

  bool start(std::string* error);
  void stop();

 private:
  using CommandEvent = ros::MessageEvent<walker_msgs::HipTorque const>;
  using TriggerHandler = std::function<void(std_srvs::Trigger::Response*)>;

  struct PendingCommand {
    double torque_nm;
    double received_s;
    bool stamp_rejected;  // counted by the core, not applied
  };
  // What the I/O thread last reported, to log and force diagnostics on a change.
  struct Reported {
    DriverState state;
    std::uint64_t command_timeouts;
    std::uint64_t reading_faults;
  };
  struct DiagData {
    DriverSnapshot snap;
    LatencyWindow::Summary rtt;
    LatencyWindow::Summary line;
    bool valid = false;
  };
  // The command source as the diagnostics show it.
  struct SourceReport {
    std::uint32_t publishers = 0;
    std::uint64_t foreign = 0;  // commands rejected from another publisher
    std::string last_foreign;
    std::vector<std::string> ignored;  // publishers not connected (not the command source)
    walker_ros_utils::GuardedSubscriptionCounters bounds;
  };

  // wiring (driver_node.cpp)
  void advertiseTopics();
  void advertiseService(const std::string& name, TriggerHandler handler);
  void advertiseServices();
  void startDiagnostics();
  void logStart() const;

  // services (driver_node.cpp, the service thread)
  void waitForRequest(std::uint32_t id, std_srvs::Trigger::Response* res);
  void enableService(std_srvs::Trigger::Response* res);
  void disableService(std_srvs::Trigger::Response* res);
  void estopService(std_srvs::Trigger::Response* res);
  void resetEstopService(std_srvs::Trigger::Response* res);
  void calibrateService(std_srvs::Trigger::Response* res);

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
    link_.wake();
    if (result.wait_for(std::chrono::seconds(1)) != std::future_status::ready) {
      return fallback;
    }
    return result.get();
  }

  // commands and the I/O thread (driver_io.cpp)
  bool onCommand(const CommandEvent& event);
  void drainMailbox(double now);
  void publishJoints(const JointSample& s, const ros::Time& stamp);
  void ioLoop();
  void openPortIfDue(double now);
  bool readPort(double now, std::string* err);
  bool writePort(double now, std::vector<std::uint8_t>* tx, std::string* err);
  void onPortLost(double now, const std::string& err);
  void reportChanges(Reported* last);
  void setPortError(const std::string& err);
  void logTransition(DriverState from, DriverState to);

  // diagnostics (driver_diagnostics.cpp, the global queue)
  DiagData diagData();
  void diagnoseSafety(diagnostic_updater::DiagnosticStatusWrapper& st);
  SourceReport sourceReport();
  void summarizeSafety(const DriverSnapshot& s, diagnostic_updater::DiagnosticStatusWrapper& st);
  void warnOfRejections(const DriverSnapshot& s, const SourceReport& r,
                        diagnostic_updater::DiagnosticStatusWrapper& st);
  void addSafetyValues(const DriverSnapshot& s, const SourceReport& r,
                       diagnostic_updater::DiagnosticStatusWrapper& st);
  void diagnoseLink(diagnostic_updater::DiagnosticStatusWrapper& st);
  void addLinkValues(const DiagData& d, double quality,
                     diagnostic_updater::DiagnosticStatusWrapper& st);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  NodeOptions options_;
  DriverCore core_;           // the I/O thread's
  SerialDeviceEnd port_end_;  // the I/O thread's, through link_
  SerialLink link_;           // the I/O thread's; wake() from any thread
  diagnostic_updater::Updater updater_;

  walker_ros_utils::InlineCallbackQueue command_queue_;
  ros::CallbackQueue service_queue_;
  std::unique_ptr<ros::AsyncSpinner> service_spinner_;
  ros::Publisher joint_pub_;
  walker_ros_utils::GuardedSubscriber<walker_msgs::HipTorque> command_sub_;
  std::vector<ros::ServiceServer> services_;
  ros::SteadyTimer diag_timer_;
  sensor_msgs::JointState joint_msg_;

  std::thread io_thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> force_diagnostics_{false};
  std::atomic<std::uint64_t> tx_overflows_{0};

  std::mutex mailbox_mutex_;  // guards the five below
  std::vector<PendingCommand> commands_;
  std::vector<std::function<void(double)>> jobs_;
  std::string port_error_;
  LatencyWindow controller_loop_;
  walker_ros_utils::CommandSourceGate source_gate_;  // its allowed list is constant

  // diagnostics thread only
  protocol::DecoderStats last_link_;
  DriverCounters last_counters_;
  std::uint64_t last_foreign_ = 0;
};

}  // namespace walker_driver

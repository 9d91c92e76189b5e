// walker_control/ControllerNodelet: the self-excitation hip controller on ROS (the node
// walker_control_node is a nodelet::Loader of this class).
//
// Subscribes  joint_states        sensor_msgs/JointState (tcpNoDelay)
//             walker/state        walker_msgs/WalkerState (only with theta3_source: ground_truth)
//             both from ~state_source only (walker_ros_utils/guarded_subscriber.h: no other
//             publisher is connected; every message's bytes checked before it is built)
// Publishes   walker/hip_torque   walker_msgs/HipTorque, stamped with the JointState it answers,
//                                 from the state's callback, which runs inline on the thread
//                                 that delivers the state (InlineCallbackQueue: roscpp's poll
//                                 thread, or the simulator's own thread in one nodelet manager)
//             diagnostics         diagnostic_msgs/DiagnosticArray (1 Hz, wall clock)
// Parameters (private, checked at start; an out-of-range value stops the node with its resolved
// name and the allowed range): the table in controller_params.h, documented in
// walker_control/README.md. The URDF (~robot_description_param) gives the knee stoppers (the
// lower limits of inner_knee and outer_knee) and the joints' ranges and velocity limits, which
// bound the joint states accepted.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <walker_msgs/WalkerState.h>

#include <boost/thread/recursive_mutex.hpp>
#include <memory>
#include <mutex>

#include "walker_control/ControllerConfig.h"
#include "walker_control/ros/controller_logic.h"
#include "walker_ros_utils/callback_queues.h"
#include "walker_ros_utils/guarded_subscriber.h"

namespace walker_control {
class ControllerNodelet : public nodelet::Nodelet {
 public:
  ControllerNodelet() = default;
  ~ControllerNodelet() override;

 private:
  void onInit() override;
  void start();  // onInit's work; throws why the controller cannot start
  bool loadOptions(ControllerOptions* options, std::string* error);
  bool jointStateCallback(const ros::MessageEvent<sensor_msgs::JointState const>& event);
  bool walkerStateCallback(const ros::MessageEvent<walker_msgs::WalkerState const>& event);
  void reconfigure(ControllerConfig& config, uint32_t level);
  void watchdog(const ros::SteadyTimerEvent& event);
  void publish(const HipCommand& command);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::mutex mutex_;  // the logic, between the subscriber, reconfigure and watchdog callbacks
  std::unique_ptr<ControllerLogic> logic_;
  double state_timeout_s_ = 0.05;
  ros::SteadyTime last_state_time_;
  bool stale_ = false;
  std::uint64_t stale_count_ = 0;
  std::uint64_t last_rejected_ = 0;
  std::uint64_t last_non_finite_ = 0;
  // dynamic_reconfigure requests refused (non-finite or out of range): the summary warns for
  // kRefusalShownS after each.
  static constexpr double kRefusalShownS = 10.0;
  std::uint64_t reconfigure_refusals_ = 0;
  std::string last_refusal_;
  ros::SteadyTime last_refusal_time_;

  // The state subscriptions answer at once, on the delivering thread: no hand-over to a
  // spinner between the transport and the law.
  walker_ros_utils::InlineCallbackQueue state_queue_;
  std::vector<std::string> state_sources_;  // resolved; empty: every publisher
  walker_ros_utils::GuardedSubscriber<sensor_msgs::JointState> joint_state_sub_;
  walker_ros_utils::GuardedSubscriber<walker_msgs::WalkerState> walker_state_sub_;
  ros::Publisher command_pub_;
  ros::SteadyTimer watchdog_timer_;
  ros::SteadyTimer diagnostics_timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ControllerConfig>> reconfigure_server_;
};

}  // namespace walker_control

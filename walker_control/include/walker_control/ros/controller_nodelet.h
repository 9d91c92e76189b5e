// walker_control/ControllerNodelet: the self-excitation hip controller on ROS (the node
// walker_control_node is a nodelet::Loader of this class).
//
// Subscribes  joint_states        sensor_msgs/JointState (tcpNoDelay)
//             walker/state        walker_msgs/WalkerState (only with theta3_source: ground_truth)
// Publishes   walker/hip_torque   walker_msgs/HipTorque, stamped with the JointState it answers,
//                                 from the state's callback, which runs inline on the thread
//                                 that delivers the state (InlineCallbackQueue: roscpp's poll
//                                 thread, or the simulator's own thread in one nodelet manager)
//             diagnostics         diagnostic_msgs/DiagnosticArray (1 Hz, wall clock)
// Parameters (private, checked at start; an out-of-range value stops the node with its resolved
// name and the allowed range):
//   ~k                  N m/rad, [0, 15], default 6 (live: dynamic_reconfigure)
//   ~max_torque         N m, (0, 100], default 20 (live: dynamic_reconfigure; a request that is
//                       non-finite or out of range is refused whole, logged, shown in the
//                       diagnostics, and the old values stay)
//   ~theta3_source      estimate (eq. 10 from the joint angles, default) | ground_truth
//   ~state_timeout      s (wall), (0, 10], default 0.05: no JointState for this long -> one
//                       zero command (stamped with the last state's stamp) and a warning
//   ~max_stamp_ahead    s, (0, 3600], default 10: a JointState stamped further ahead of the
//                       controller's clock is rejected and counted (its stamp is echoed)
//                       (no age limit: a lockstep simulator without /clock stamps from 1 s)
//   ~knee_free_above    rad, (0, 0.5], default 0.02: the phase estimator's hysteresis
//   ~knee_locked_below  rad, [0, knee_free_above), default 0.005
//   /robot_description  the URDF: the knee stoppers are the lower limits of inner_knee and
//                       outer_knee (the parameter's name is ~robot_description_param)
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

namespace walker_control {
class ControllerNodelet : public nodelet::Nodelet {
 public:
  ControllerNodelet() = default;
  ~ControllerNodelet() override;

 private:
  void onInit() override;
  bool loadOptions(ControllerOptions* options, std::string* error);
  void jointStateCallback(const sensor_msgs::JointState::ConstPtr& msg);
  void walkerStateCallback(const walker_msgs::WalkerState::ConstPtr& msg);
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
  // dynamic_reconfigure requests refused (non-finite or out of range): the summary warns for
  // kRefusalShownS after each.
  static constexpr double kRefusalShownS = 10.0;
  std::uint64_t reconfigure_refusals_ = 0;
  std::string last_refusal_;
  ros::SteadyTime last_refusal_time_;

  // The state subscriptions answer at once, on the delivering thread: no hand-over to a
  // spinner between the transport and the law.
  walker_ros_utils::InlineCallbackQueue state_queue_;
  ros::Subscriber joint_state_sub_;
  ros::Subscriber walker_state_sub_;
  ros::Publisher command_pub_;
  ros::SteadyTimer watchdog_timer_;
  ros::SteadyTimer diagnostics_timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ControllerConfig>> reconfigure_server_;
};

}  // namespace walker_control

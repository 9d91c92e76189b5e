// walker_sim/SimNodelet: the simulation node, a thin wrapper over the ROS-free core (the node
// walker_sim_node is a nodelet::Loader of this class). Names are relative to the node's
// namespace (the defaults below are for the root namespace):
//
// Publishes   /joint_states        sensor_msgs/JointState: hip, inner_knee, outer_knee (rad,
//                                  rad/s; effort: the hip motor torque acting, N m), every tick
//             /walker/state        walker_msgs/WalkerState (ground truth), every tick
//             /walker/gait_event   walker_msgs/GaitEvent, when one happens
//             /walker/markers      visualization_msgs/MarkerArray (frame odom), ~marker_rate
//             /tf                  odom -> base_link (the ground truth), ~tf_rate
//             /tf_static           world -> odom (identity: REP 105 as on the robot)
//             /clock               rosgraph_msgs/Clock (lockstep only)
//             /diagnostics         1 Hz (wall)
// Subscribes  /walker/hip_torque   walker_msgs/HipTorque (tcpNoDelay)
// Services    /walker/reset        walker_msgs/Reset (step length, state, limit cycle)
//             /walker/pause        std_srvs/Trigger
//             /walker/resume       std_srvs/Trigger
// Parameters: sim_options.h and config/sim.yaml; the robot from /robot_description.
//
// Threads: the loop thread owns the physics; in realtime mode the command callback runs inline
// on the thread that delivers it (roscpp's poll thread, or the controller's publish inside one
// nodelet manager) and crosses to the loop through a RealtimeBuffer; in lockstep mode the loop
// thread itself serves the command queue while it waits for the answer to its state.
// Services and diagnostics run on the nodelet's callback queue and take the loop's mutex.
//
// What the walker does (the session's states: waiting for a command, walking, fallen, stopped;
// a pause on top; timeouts, falls, resets) is walker_sim::SimulationSession's, ROS-free. The node
// paces it, gates the commands, builds and publishes the messages and ends its process.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/HipTorque.h>
#include <walker_msgs/Reset.h>
#include <walker_msgs/WalkerState.h>
#include <walker_ros_utils/callback_queues.h>
#include <walker_ros_utils/gait_markers.h>
#include <walker_ros_utils/guarded_subscriber.h>
#include <walker_ros_utils/realtime_buffer.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "walker_sim/gait/gait.h"
#include "walker_sim/ros/command_checks.h"
#include "walker_sim/ros/latency_stats.h"
#include "walker_sim/ros/sim_options.h"
#include "walker_sim/ros/world_geometry.h"
#include "walker_sim/simulation_session.h"
#include "walker_sim/simulator.h"

namespace walker_sim {
class SimNodelet : public nodelet::Nodelet {
 public:
  SimNodelet() = default;
  ~SimNodelet() override;

 private:
  using SteadyClock = std::chrono::steady_clock;

  // A command as it crosses from the subscriber to the loop (realtime mode).
  struct Command {
    double torque_nm = 0.0;
    ros::Time stamp;
    SteadyClock::time_point received;
    bool valid = false;
  };

  // ---- Start, services, the end (sim_nodelet.cpp).
  void onInit() override;
  void readOptions();
  void buildModel();
  void buildSession();
  void advertise();
  void logStart() const;
  // Under mutex_. A reset to s at the current tick; message on failure.
  bool resetTo(const HybridState& s, std::string* message);
  // Under mutex_: the node's side of a reset (commands, markers).
  void afterReset();
  bool resetService(walker_msgs::Reset::Request& req, walker_msgs::Reset::Response& res);
  // The state a reset request asks for; false and why when the request is refused.
  bool requestedState(const walker_msgs::Reset::Request& req, HybridState* s, std::string* why);
  // MODE_LIMIT_CYCLE: the reference cycle's start (found on first use); false and why if none.
  bool limitCycleStart(Leg stance, HybridState* s, std::string* why);
  bool pauseService(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  bool resumeService(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void stop(const std::string& why, bool error);
  void endProcess(bool error);

  // ---- Pacing and the tick (sim_nodelet_loop.cpp).
  void loop();
  // One lockstep cycle / realtime tick; false: the loop ends.
  bool lockstepCycle(SteadyClock::time_point* start);
  void realtimeTick(SteadyClock::time_point* start);
  bool durationReached();
  bool waitForPeers();
  // Lockstep: serve the command queue until the answer to stamp arrives. false: it did not.
  bool waitForAnswer(const ros::Time& stamp);
  // One tick: physics to the session's tick (with the command chosen for it), messages built.
  // Under mutex_.
  void advanceTick();
  TickCommand commandForTick();
  void reportTick(const TickOutcome& outcome);
  void reportIntegrationFailure();
  void buildMessages(const TickOutcome& outcome);
  void publishTick();
  void onGaitEvent(const GaitEventRecord& record, double tick_time_s);

  // ---- Commands, diagnostics and the run's figures (sim_nodelet_commands.cpp).
  bool commandCallback(const ros::MessageEvent<walker_msgs::HipTorque const>& event);
  // The gate's verdict, counted and logged; true when the command is to be obeyed.
  bool admitCommand(const ros::MessageEvent<walker_msgs::HipTorque const>& event,
                    const ros::Time& ros_now, SteadyClock::time_point now);
  void takeLockstepAnswer(const walker_msgs::HipTorque& msg, SteadyClock::time_point now);
  void takeRealtimeCommand(const walker_msgs::HipTorque& msg, const ros::Time& ros_now,
                           SteadyClock::time_point now);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  // Under mutex_: the status line, most urgent first.
  void summarize(diagnostic_updater::DiagnosticStatusWrapper& status, int publishers,
                 const std::string& foreign_source, bool foreign_recently);
  // Under mutex_: latencies, the lockstep throughput or the realtime loop's lateness.
  void addPacingFields(diagnostic_updater::DiagnosticStatusWrapper& status,
                       const LatencyStats::Summary& latency, SteadyClock::time_point now,
                       std::uint64_t cycles);
  void logRunFigures() const;

  ros::Time stampOf(long long tick) const;
  bool lockstep() const { return options_.mode == SimMode::kLockstep; }

  SimNodeOptions options_;
  long long period_ns_ = 1000000;
  std::unique_ptr<WalkerModel> model_;
  std::unique_ptr<WorldGeometry> world_;
  std::unique_ptr<SimulationSession> session_;  // under mutex_
  std::unique_ptr<walker_ros_utils::GaitMarkers> markers_;

  // ---- The loop's state; mutex_ guards it (and session_) against services and diagnostics.
  mutable std::mutex mutex_;
  std::condition_variable resume_cv_;
  std::atomic<bool> running_{false};
  std::atomic<bool> unloading_{false};
  std::thread thread_;
  SteadyClock::time_point init_done_;   // the end of onInit() (endProcess waits for the loader)
  ros::Time epoch_;                     // the ROS clock is epoch_ + tick * period
  std::atomic<long long> epoch_ns_{0};  // epoch_ for the command callback's thread
  double next_path_sample_s_ = 0.0;
  long long tf_every_ = 0, marker_every_ = 0, clock_every_ = 0;

  // Messages built in advanceTick() and sent by publishTick() outside the lock.
  std::vector<walker_msgs::GaitEventPtr> pending_events_;
  sensor_msgs::JointStatePtr joint_state_msg_;
  walker_msgs::WalkerStatePtr walker_state_msg_;
  geometry_msgs::TransformStamped base_tf_;
  bool send_tf_ = false;
  visualization_msgs::MarkerArrayPtr marker_msg_;
  bool send_clock_ = false;
  std::uint32_t joint_state_seq_ = 0;
  std::uint64_t joint_states_published_ = 0;

  // ---- Commands.
  walker_ros_utils::PollingCallbackQueue command_queue_;        // lockstep: the loop serves it
  walker_ros_utils::InlineCallbackQueue inline_command_queue_;  // realtime
  walker_ros_utils::RealtimeBuffer<Command> command_buffer_;
  // Lockstep (touched by the loop thread only: it runs the callbacks).
  ros::Time awaited_stamp_;
  bool answered_ = false;
  double lockstep_torque_nm_ = 0.0;
  SteadyClock::time_point state_sent_;
  SteadyClock::duration busy_poll_{};
  std::atomic<std::uint64_t> commands_accepted_{0};
  std::atomic<std::uint64_t> commands_rejected_nan_{0};
  std::atomic<std::uint64_t> commands_rejected_range_{0};
  std::atomic<std::uint64_t> commands_stale_{0};
  std::atomic<double> last_stale_stamp_s_{0.0};  // of the last command with another stamp
  std::atomic<std::uint64_t> commands_rejected_stamp_{0};
  std::atomic<std::uint64_t> commands_rejected_source_{0};
  CommandChecks command_checks_;
  std::mutex gate_mutex_;  // the gate: realtime commands may come on two threads (nodelets)
  walker_ros_utils::CommandSourceGate command_gate_;
  std::string last_foreign_source_;  // under gate_mutex_
  SteadyClock::time_point last_foreign_at_{};
  std::atomic<std::uint64_t> lockstep_resends_{0};
  std::uint64_t lockstep_resends_since_ = 0;  // of the state now awaited (loop thread)
  std::atomic<std::uint64_t> realtime_overruns_{0};
  std::atomic<std::uint64_t> realtime_late_ticks_{0};
  LatencyStats latency_;  // realtime: state published -> command arrived; lockstep: round trip
  LatencyStats stamp_latency_;  // realtime: the state's stamp (its tick) -> command arrived
  // realtime: when each recent state was published, by tick (a seqlock-like pair of atomics:
  // the loop writes, the command callback reads).
  static constexpr int kSentRing = 256;
  std::array<std::atomic<long long>, kSentRing> sent_stamp_ns_{};
  std::array<std::atomic<long long>, kSentRing> sent_at_ns_{};
  // Lockstep throughput.
  std::atomic<std::uint64_t> cycles_{0};
  SteadyClock::time_point cycles_since_;
  std::uint64_t diag_cycles_ = 0;
  SteadyClock::time_point diag_time_;
  double diag_rate_ = 0.0;

  // Limit cycle for MODE_LIMIT_CYCLE (walker_sim_gait's Newton fixed point, on first use).
  std::mutex limit_cycle_mutex_;
  std::unique_ptr<analysis::LimitCycle> limit_cycle_;

  // ---- ROS.
  ros::Publisher joint_state_pub_, walker_state_pub_, event_pub_, marker_pub_, clock_pub_;
  walker_ros_utils::GuardedSubscriber<walker_msgs::HipTorque> command_sub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_tf_broadcaster_;
  ros::ServiceServer reset_srv_, pause_srv_, resume_srv_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::SteadyTimer diagnostics_timer_;
};

}  // namespace walker_sim

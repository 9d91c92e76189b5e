#include "walker_sim/ros/sim_nodelet.h"

#include <ros/master.h>
#include <ros/network.h>
#include <rosgraph_msgs/Clock.h>
#include <walker_ros_utils/master_watch.h>
#include <walker_ros_utils/param_checks.h>
#include <walker_ros_utils/process_exit.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <pluginlib/class_list_macros.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "walker_sim/constants.h"
#include "walker_sim/ros/ros_messages.h"
#include "walker_sim/urdf_loader.h"

namespace walker_sim {

SimNodelet::~SimNodelet() {
  unloading_ = true;
  running_ = false;
  resume_cv_.notify_all();
  command_queue_.disable();         // wakes the loop if it waits for a command
  inline_command_queue_.disable();  // no callback after this (it waits for one running)
  if (thread_.joinable()) thread_.join();
  diagnostics_timer_.stop();
}

ros::Time SimNodelet::stampOf(long long tick) const {
  ros::Duration d;
  d.fromNSec(tick * period_ns_);
  return epoch_ + d;
}

void SimNodelet::onInit() {
  // Whatever stops the start is said here, in one FATAL line: once this throws, the nodelet's
  // NodeHandles are gone, and with the last of them roscpp (walker_sim_node has no other), so
  // the loader's process can print nothing more.
  try {
    readOptions();
    buildModel();
    buildSession();
    advertise();
    logStart();
    running_ = true;
    init_done_ = SteadyClock::now();
    thread_ = std::thread(&SimNodelet::loop, this);
  } catch (const std::exception& e) {
    NODELET_FATAL("%s", e.what());
    throw;
  }
}

void SimNodelet::readOptions() {
  ros::NodeHandle& nh = getNodeHandle();
  std::string error;
  if (!loadSimNodeOptions(getPrivateNodeHandle(), &options_, &error))
    throw std::runtime_error(walker_ros_utils::notStartingBecause("walker_sim", error));
  period_ns_ = options_.periodNs();
  std::vector<std::string> sources;
  for (const auto& name : options_.command_sources) sources.push_back(nh.resolveName(name));
  // Inside a nodelet manager a nodelet's intra-process messages carry the manager's name.
  if (!sources.empty() && ros::this_node::getName() != getName())
    sources.push_back(ros::this_node::getName());
  command_gate_ = walker_ros_utils::CommandSourceGate(sources);
  command_checks_.reject_above_nm = options_.max_hip_torque_nm;
  command_checks_.check_stamp = options_.mode == SimMode::kRealtime;
  command_checks_.stamp_window.max_ahead_s = options_.max_stamp_ahead_s;
  command_checks_.stamp_window.max_age_s = options_.max_stamp_age_s;
  busy_poll_ = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(options_.busy_poll_s));
}

void SimNodelet::buildModel() {
  ros::NodeHandle& nh = getNodeHandle();
  std::string urdf;
  const std::string description = nh.resolveName(options_.robot_description_param);
  if (!nh.getParam(options_.robot_description_param, urdf))
    throw std::runtime_error("walker_sim: parameter " + description +
                             " (the robot's URDF) is not set or not a string; walker_control "
                             "common.launch loads it");
  try {
    WalkerParameters parameters = loadWalkerFromUrdfString(urdf);
    applyModelOptions(options_, &parameters);
    model_ = std::make_unique<WalkerModel>(parameters);
    // The initial step must be possible for this robot.
    const double leg = parameters.leg(options_.initial_stance).length_m();
    if (!(options_.initial_step_length_m < 1.5 * leg))
      throw std::invalid_argument(
          "parameter " + getPrivateNodeHandle().resolveName("initial_step_length") + " = " +
          std::to_string(options_.initial_step_length_m) +
          " m is out of range for this robot: allowed (0, " + std::to_string(1.5 * leg) + ") m");
  } catch (const std::exception& e) {
    throw std::runtime_error("walker_sim: cannot build the walker from " + description + ": " +
                             e.what());
  }
}

void SimNodelet::buildSession() {
  SimulatorOptions sim_options;
  sim_options.integrator.kind = IntegratorKind::kFixedStep;
  sim_options.integrator.fixed_step_s = options_.integration_step_s;
  SessionOptions session;
  session.period_ns = period_ns_;
  session.wait_for_command = !lockstep() && options_.wait_for_command;
  session.start_paused = options_.start_paused;
  session.command_timeout_s = options_.command_timeout_s;
  session.hip_torque_limit_nm = options_.hip_torque_limit_nm;
  session.auto_reset = options_.auto_reset;
  session.auto_reset_delay_s = options_.auto_reset_delay_s;
  const HybridState initial =
      paperInitialState(*model_, options_.initial_step_length_m, options_.initial_stance);
  world_ = std::make_unique<WorldGeometry>(*model_);
  session_ = std::make_unique<SimulationSession>(*model_, sim_options, session, initial);
  session_->onEvent([this](const GaitEventRecord& r, double t) { onGaitEvent(r, t); });
  markers_ = std::make_unique<walker_ros_utils::GaitMarkers>(
      options_.odom_frame, options_.path_points, options_.footprints, world_->slope());

  epoch_ = lockstep() ? ros::Time(1.0) : ros::Time::now();
  epoch_ns_ = static_cast<long long>(epoch_.toNSec());
  auto every = [this](double rate_hz) -> long long {
    if (!(rate_hz > 0.0)) return 0;
    return std::max<long long>(1, std::llround(1e9 / rate_hz / period_ns_));
  };
  tf_every_ = every(options_.tf_rate_hz);
  marker_every_ = every(options_.marker_rate_hz);
  clock_every_ = options_.clock_period_s > 0.0 ? every(1.0 / options_.clock_period_s) : 1;
  std::string message;
  if (!resetTo(initial, &message))
    throw std::runtime_error("walker_sim: the initial state is not valid: " + message);
}

void SimNodelet::advertise() {
  ros::NodeHandle& nh = getNodeHandle();
  // Publishers: queues long enough that a recorder or the controller never loses a state.
  joint_state_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 2000);
  walker_state_pub_ = nh.advertise<walker_msgs::WalkerState>("walker/state", 2000);
  event_pub_ = nh.advertise<walker_msgs::GaitEvent>("walker/gait_event", 100);
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("walker/markers", 10);
  if (lockstep()) clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 100);
  tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  // REP 105 as on the robot: odom -> base_link places the walker (here: the ground truth, so
  // odom is the world), world -> odom fixed.
  static_tf_broadcaster_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  geometry_msgs::TransformStamped world_to_odom;
  world_to_odom.header.stamp = epoch_;
  world_to_odom.header.frame_id = options_.world_frame;
  world_to_odom.child_frame_id = options_.odom_frame;
  world_to_odom.transform.rotation.w = 1.0;
  static_tf_broadcaster_->sendTransform(world_to_odom);

  // Commands on a queue of their own: served by the loop (lockstep) or called inline (realtime).
  ros::NodeHandle command_nh(nh);
  command_nh.setCallbackQueue(lockstep()
                                  ? static_cast<ros::CallbackQueueInterface*>(&command_queue_)
                                  : &inline_command_queue_);
  // From the command source only (no other publisher is connected), each message's bytes
  // checked before it is built.
  walker_ros_utils::GuardedSubscriptionOptions guarded;
  guarded.topic = "walker/hip_torque";
  guarded.sources = command_gate_.allowed();
  guarded.queue = command_nh.getCallbackQueue();
  guarded.queue_size = 100;
  command_sub_ = walker_ros_utils::GuardedSubscriber<walker_msgs::HipTorque>(
      command_nh, guarded, [this](const auto& e) { return commandCallback(e); });

  reset_srv_ = nh.advertiseService("walker/reset", &SimNodelet::resetService, this);
  pause_srv_ = nh.advertiseService("walker/pause", &SimNodelet::pauseService, this);
  resume_srv_ = nh.advertiseService("walker/resume", &SimNodelet::resumeService, this);

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, getPrivateNodeHandle(), getName());
  updater_->setHardwareID("walker_sim");
  updater_->add("simulation", this, &SimNodelet::diagnose);
  diagnostics_timer_ = nh.createSteadyTimer(
      ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->force_update(); });
  walker_ros_utils::MasterWatch::instance();  // reports a lost master, registers again
}

void SimNodelet::logStart() const {
  const WalkerParameters& p = model_->parameters();
  NODELET_INFO(
      "walker_sim: %s mode, %s %.6g, RK4 step %.6g s, leg lengths inner %.3f / outer %.3f m, "
      "slope %.3f deg, start: step %.3f m on the %s leg%s",
      lockstep() ? "lockstep" : "realtime", lockstep() ? "control period (s)" : "publish rate (Hz)",
      lockstep() ? options_.control_period_s : options_.publish_rate_hz,
      options_.integration_step_s, p.leg(Leg::kInner).length_m(), p.leg(Leg::kOuter).length_m(),
      settingValue(options_.model, "slope_deg"), options_.initial_step_length_m,
      legName(options_.initial_stance), options_.start_paused ? " (paused)" : "");
}

bool SimNodelet::resetTo(const HybridState& s, std::string* message) {
  if (!session_->reset(s, message)) return false;
  afterReset();
  return true;
}

void SimNodelet::afterReset() {
  command_buffer_.initRT(Command());
  next_path_sample_s_ = session_->timeS();
  markers_->clear();
  const HybridState& now = session_->walkerState();
  markers_->addFootprint(now.stance_foot_m, footprintLeg(now.stance));
  // The swing foot's place along the floor, where it starts on the floor.
  const Vector2 tip = model_->swingTipPosition(now.stance, now.theta_rad);
  if (std::abs(tip.y()) < 1e-6)
    markers_->addFootprint(now.stance_foot_m - tip.x(), footprintLeg(now.swing()));
}

bool SimNodelet::resetService(walker_msgs::Reset::Request& req, walker_msgs::Reset::Response& res) {
  HybridState s;
  res.success = false;
  if (!requestedState(req, &s, &res.message)) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = resetTo(s, &res.message);
  if (res.success)
    NODELET_INFO("walker_sim: %s", res.message.c_str());
  else
    res.message = "the state was refused: " + res.message;
  return true;
}

bool SimNodelet::requestedState(const walker_msgs::Reset::Request& req, HybridState* s,
                                std::string* why) {
  const Leg stance =
      req.stance_leg == walker_msgs::WalkerState::LEG_OUTER ? Leg::kOuter : Leg::kInner;
  if (req.stance_leg > walker_msgs::WalkerState::LEG_OUTER) {
    *why =
        "stance_leg must be LEG_INNER (0) or LEG_OUTER (1), got " + std::to_string(req.stance_leg);
    return false;
  }
  switch (req.mode) {
    case walker_msgs::Reset::Request::MODE_STEP_LENGTH: {
      const double leg = model_->parameters().leg(stance).length_m();
      if (!(req.step_length_m > 0.0 && req.step_length_m < 1.5 * leg)) {
        *why = "step_length_m = " + std::to_string(req.step_length_m) +
               " m is out of range: allowed (0, " + std::to_string(1.5 * leg) + ") m";
        return false;
      }
      *s = paperInitialState(*model_, req.step_length_m, stance);
      return true;
    }
    case walker_msgs::Reset::Request::MODE_STATE:
      s->phase = Phase::kKneeFree;
      s->stance = stance;
      for (int i = 0; i < 3; ++i) {
        s->theta_rad[i] = req.theta_rad[i];
        s->omega_radps[i] = req.omega_radps[i];
      }
      return true;
    case walker_msgs::Reset::Request::MODE_LIMIT_CYCLE:
      return limitCycleStart(stance, s, why);
    default:
      *why = "unknown mode " + std::to_string(req.mode) +
             ": use MODE_STEP_LENGTH (0), MODE_STATE (1) "
             "or MODE_LIMIT_CYCLE (2)";
      return false;
  }
}

bool SimNodelet::limitCycleStart(Leg stance, HybridState* s, std::string* why) {
  std::lock_guard<std::mutex> lock(limit_cycle_mutex_);
  if (!limit_cycle_) {
    walker_control::SelfExcitationConfig law;
    law.gain_nm_per_rad = options_.reference_gain_nm_per_rad;
    law.theta3_source = walker_control::Theta3Source::kGroundTruth;
    analysis::GaitSystem system(model_->parameters(), law);
    limit_cycle_ = std::make_unique<analysis::LimitCycle>(
        analysis::findLimitCycle(system, analysis::LimitCycleOptions()));
    if (limit_cycle_->found)
      NODELET_INFO(
          "walker_sim: limit cycle at k = %.3f N m/rad: period %.4f s, step length %.4f m, "
          "%s (largest Floquet multiplier %.3f)",
          options_.reference_gain_nm_per_rad, limit_cycle_->period_s, limit_cycle_->step_length_m,
          limit_cycle_->stable ? "stable" : "unstable",
          limit_cycle_->multipliers.empty() ? 0.0 : std::abs(limit_cycle_->multipliers[0]));
  }
  if (!limit_cycle_->found) {
    *why =
        "no limit cycle at ~reference_k = " + std::to_string(options_.reference_gain_nm_per_rad) +
        " N m/rad: " + limit_cycle_->failure;
    return false;
  }
  *s = limit_cycle_->startWith(stance);
  return true;
}

bool SimNodelet::pauseService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = session_->pause(&res.message);
  return true;
}

bool SimNodelet::resumeService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    res.success = session_->resume(&res.message);
  }
  resume_cv_.notify_all();
  return true;
}

void SimNodelet::stop(const std::string& why, bool error) {
  logRunFigures();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    session_->stop(why, error);
  }
  running_ = false;
  if (error)
    NODELET_ERROR("walker_sim: %s", why.c_str());
  else
    NODELET_INFO("walker_sim: %s", why.c_str());
  if (updater_) updater_->force_update();
  if ((error && options_.shutdown_on_error) || (!error && options_.shutdown_after_duration))
    endProcess(error);
}

void SimNodelet::endProcess(bool error) {
  if (ros::this_node::getName() == getName()) {
    // Our own process (walker_sim_node): shut it down, with status 1 after an error.
    NODELET_INFO("walker_sim: shutting down%s",
                 error ? " (exit status 1: the run ended on an error)" : "");
    if (error) walker_ros_utils::setProcessExitStatus(1);
    ros::requestShutdown();
    return;
  }
  if (error) {
    // In a nodelet manager, whose own exit status is always 0 (and its load client's too): the
    // run ended on an error, so end the manager with 1, which roslaunch reports and
    // walker_roslaunch returns. The other nodelets of this manager end with it.
    NODELET_FATAL("walker_sim: ending the nodelet manager %s with exit status 1: %s",
                  ros::this_node::getName().c_str(), session_->stopReason().c_str());
    std::fflush(nullptr);
    std::_Exit(1);
  }
  // In a nodelet manager: ask our load client (the node of our name) to shut down; it unloads
  // us, and roslaunch (required="true") ends the rest in order. Shutting the manager down
  // itself would tear down the other nodelets' bonds under them.
  // The load client takes over its "shutdown" call only once our onInit() has returned through
  // the manager's load service to it; asked before that, roscpp's own handler ends its ROS side
  // and the client waits forever for a flag that never comes (a lockstep run of a few simulated
  // seconds can be over within milliseconds). So a run this short waits out the hand-over.
  const auto handed_over = init_done_ + std::chrono::milliseconds(500);
  if (SteadyClock::now() < handed_over) std::this_thread::sleep_until(handed_over);
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = getName();
  args[1] = getName();
  std::string host;
  uint32_t port = 0;
  if (!ros::master::execute("lookupNode", args, result, payload, false) ||
      !ros::network::splitURI(static_cast<std::string>(payload), host, port)) {
    NODELET_ERROR(
        "walker_sim: cannot find the load client %s to end the run; shutting the manager down",
        getName().c_str());
    ros::requestShutdown();
    return;
  }
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue request, response;
  request[0] = getName();
  request[1] = std::string("walker_sim finished: ") + session_->stopReason();
  NODELET_INFO("walker_sim: asking the load client %s to shut down", getName().c_str());
  if (!client.execute("shutdown", request, response))
    NODELET_ERROR("walker_sim: the load client %s did not take the shutdown request",
                  getName().c_str());
  client.close();
}

}  // namespace walker_sim

PLUGINLIB_EXPORT_CLASS(walker_sim::SimNodelet, nodelet::Nodelet)

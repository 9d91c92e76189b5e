#include "walker_control/ros/controller_nodelet.h"

#include <walker_msgs/HipTorque.h>
#include <pluginlib/class_list_macros.hpp>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "walker_control/ros/controller_params.h"
#include "walker_ros_utils/master_watch.h"
#include "walker_ros_utils/param_checks.h"

namespace walker_control {
ControllerNodelet::~ControllerNodelet() {
  state_queue_.disable();
  joint_state_sub_.shutdown();
  walker_state_sub_.shutdown();
  watchdog_timer_.stop();
  diagnostics_timer_.stop();
}

bool ControllerNodelet::loadOptions(ControllerOptions* options, std::string* error) {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  walker_ros_utils::ParamChecker p(pnh);
  ControllerNodeOptions read;  // every row of the table goes to its field
  read.logic = *options;
  // No age limit: a lockstep simulator without /clock (sim_time:=false) stamps its states from
  // 1 s while this clock reads the wall time; an old stamp harms nobody downstream.
  read.logic.stamp_window.max_age_s = std::numeric_limits<double>::infinity();
  // Each check right after its row, as the errors come in the table's order (the hysteresis is
  // judged only when every row before it is good).
  const walker_ros_utils::ParamHooks checks = {
      {"knee_locked_below",
       [&] {
         const PhaseEstimatorConfig& phase = read.logic.phase;
         if (p.ok() && !(phase.locked_below_rad < phase.free_above_rad))
           p.fail("knee_locked_below", "must be below ~knee_free_above (" +
                                           std::to_string(phase.free_above_rad) + " rad)");
       }},
      {"state_source",
       [&] {
         state_sources_ = walker_ros_utils::readSourceNodes(p, getNodeHandle(), "state_source",
                                                            read.state_source, getName());
       }},
  };
  walker_ros_utils::readTable(p, controllerParams(), &read, checks);
  state_timeout_s_ = read.state_timeout_s;
  const std::string& description_param = read.robot_description_param;
  // Named as the public handle resolves it: the URDF lives there.
  const std::string description = getNodeHandle().resolveName(
      description_param.empty() ? "robot_description" : description_param);
  std::string urdf;
  if (!getNodeHandle().getParam(description_param, urdf))
    p.fail(description,
           "(the URDF, whose knee lower limits are the stoppers) is not set or not a string; "
           "walker_control common.launch loads it");
  else {
    // resolveName through the public handle, as the URDF lives there.
    std::string why = kneeStoppersFromUrdf(urdf, &read.logic.phase.inner_stopper_rad,
                                           &read.logic.phase.outer_stopper_rad);
    WalkerJointLimits limits;
    if (why.empty()) why = jointLimitsFromUrdf(urdf, &limits);
    if (!why.empty())
      p.fail(description, "is not a usable walker URDF: " + why);
    else
      read.logic.plausibility = JointPlausibility(limits, read.margins);
  }
  const std::string law_error = SelfExcitationLaw::validate(read.logic.law);
  if (p.ok() && !law_error.empty()) p.fail("k", law_error);
  for (const auto& name : p.unknownParameters())
    NODELET_WARN("unknown parameter %s (ignored; typo?)", name.c_str());
  *options = read.logic;
  *error = p.errorText();
  return p.ok();
}

void ControllerNodelet::onInit() {
  // Whatever stops the start is said here, in one FATAL line: once this throws, the nodelet's
  // NodeHandles are gone, and with the last of them roscpp (walker_control_node has no other), so
  // the loader's process can print nothing more.
  try {
    start();
  } catch (const std::exception& e) {
    NODELET_FATAL("%s", e.what());
    throw;
  }
}

void ControllerNodelet::start() {
  ControllerOptions options;
  std::string error;
  if (!loadOptions(&options, &error))
    throw std::runtime_error(walker_ros_utils::notStartingBecause("walker_control", error));
  logic_ = std::make_unique<ControllerLogic>(options);
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();

  command_pub_ = nh.advertise<walker_msgs::HipTorque>("walker/hip_torque", 10);
  // Every state gets an answer (lockstep waits for it): a queue long enough for bursts. Both
  // topics from ~state_source only; each message's bytes checked before it is built.
  walker_ros_utils::GuardedSubscriptionOptions guarded;
  guarded.sources = state_sources_;
  guarded.queue = &state_queue_;
  guarded.queue_size = 100;
  guarded.topic = "joint_states";
  joint_state_sub_ = walker_ros_utils::GuardedSubscriber<sensor_msgs::JointState>(
      nh, guarded, [this](const auto& e) { return jointStateCallback(e); });
  if (options.law.theta3_source == Theta3Source::kGroundTruth) {
    guarded.topic = "walker/state";
    walker_state_sub_ = walker_ros_utils::GuardedSubscriber<walker_msgs::WalkerState>(
        nh, guarded, [this](const auto& e) { return walkerStateCallback(e); });
  }

  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<ControllerConfig>>(reconfigure_mutex_, pnh);
  ControllerConfig initial;
  initial.k = options.law.gain_nm_per_rad;
  initial.max_torque = options.law.max_torque_nm;
  reconfigure_server_->updateConfig(initial);
  reconfigure_server_->setCallback(
      [this](ControllerConfig& config, uint32_t level) { reconfigure(config, level); });

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("walker_control");
  updater_->add("self-excitation controller", this, &ControllerNodelet::diagnose);
  last_state_time_ = ros::SteadyTime::now();
  watchdog_timer_ = nh.createSteadyTimer(ros::WallDuration(std::min(0.01, state_timeout_s_ / 2.0)),
                                         &ControllerNodelet::watchdog, this);
  diagnostics_timer_ = nh.createSteadyTimer(
      ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->force_update(); });
  walker_ros_utils::MasterWatch::instance();  // reports a lost master, registers again

  NODELET_INFO(
      "walker_control: k = %.3f N m/rad, max torque %.2f N m, theta3 from %s, knee stoppers "
      "inner %.4f / outer %.4f rad, state timeout %.3f s",
      options.law.gain_nm_per_rad, options.law.max_torque_nm,
      options.law.theta3_source == Theta3Source::kGroundTruth ? "ground truth (walker/state)"
                                                              : "eq. (10) estimate",
      options.phase.inner_stopper_rad, options.phase.outer_stopper_rad, state_timeout_s_);
}

void ControllerNodelet::publish(const HipCommand& command) {
  auto msg = boost::make_shared<walker_msgs::HipTorque>();
  msg->header.stamp = command.stamp;
  msg->torque_nm = command.torque_nm;
  command_pub_.publish(msg);
}

bool ControllerNodelet::jointStateCallback(
    const ros::MessageEvent<sensor_msgs::JointState const>& event) {
  const sensor_msgs::JointState& msg = *event.getConstMessage();
  HipCommand command;
  std::string why;
  bool due;
  bool refused_answer;
  std::uint64_t refused_answers, rejected;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Judged against the source's own time too: a /clock another node moves back cannot make
    // the source's next states look ahead (walker_ros_utils::stampReference).
    const ros::Time reference = walker_ros_utils::stampReference(
        ros::Time::now(), logic_->haveState() ? logic_->lastStamp() : ros::Time());
    const std::uint64_t refused_before = logic_->counters().non_finite_torques;
    due = logic_->onJointState(msg, reference, &command, &why);
    refused_answers = logic_->counters().non_finite_torques;
    refused_answer = refused_answers != refused_before;
    rejected = logic_->counters().rejectedTotal();
    if (why.empty()) {
      last_state_time_ = ros::SteadyTime::now();
      if (stale_) NODELET_INFO("walker_control: joint states are back");
      stale_ = false;
    }
  }
  if (refused_answer)
    NODELET_WARN_THROTTLE(1.0, "walker_control: %s (%llu refused so far)", why.c_str(),
                          static_cast<unsigned long long>(refused_answers));
  else if (!why.empty())
    NODELET_WARN_THROTTLE(
        1.0, "walker_control: rejected a JointState from %s: %s (%llu rejected so far)",
        event.getPublisherName().c_str(), why.c_str(), static_cast<unsigned long long>(rejected));
  if (due) publish(command);
  return why.empty();
}

bool ControllerNodelet::walkerStateCallback(
    const ros::MessageEvent<walker_msgs::WalkerState const>& event) {
  HipCommand command;
  std::string why;
  bool due;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    due = logic_->onWalkerState(*event.getConstMessage(), &command, &why);
  }
  if (!why.empty())
    NODELET_WARN_THROTTLE(1.0, "walker_control: rejected a WalkerState from %s: %s",
                          event.getPublisherName().c_str(), why.c_str());
  if (due) publish(command);
  return why.empty();
}

void ControllerNodelet::reconfigure(ControllerConfig& config, uint32_t) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string why = checkTunables(config.k, config.max_torque);
  if (!why.empty()) {
    // Refused whole: the old values stay, and the server reports them back as the config.
    const SelfExcitationConfig& law = logic_->law().config();
    ++reconfigure_refusals_;
    last_refusal_ = why;
    last_refusal_time_ = ros::SteadyTime::now();
    NODELET_ERROR(
        "walker_control: reconfigure refused (%s): k stays %.3f N m/rad, max torque %.2f N m",
        why.c_str(), law.gain_nm_per_rad, law.max_torque_nm);
    config.k = law.gain_nm_per_rad;
    config.max_torque = law.max_torque_nm;
    return;
  }
  logic_->setGain(config.k);
  logic_->setMaxTorque(config.max_torque);
  config.k = logic_->law().config().gain_nm_per_rad;  // -0.0 reads 0
  NODELET_INFO("walker_control: k = %.3f N m/rad, max torque %.2f N m", config.k,
               config.max_torque);
}

void ControllerNodelet::watchdog(const ros::SteadyTimerEvent&) {
  HipCommand zero;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stale_ || !logic_->haveState()) return;
    const double age = (ros::SteadyTime::now() - last_state_time_).toSec();
    if (age <= state_timeout_s_) return;
    stale_ = true;
    ++stale_count_;
    // Stamped with the last state already answered: a lockstep simulator has that answer and
    // ignores this one (so a stall never changes a deterministic run); a real-time simulator
    // or the driver applies the zero at once.
    zero.stamp = logic_->lastAnsweredStamp();
    zero.torque_nm = 0.0;
  }
  NODELET_WARN("walker_control: no JointState for more than %.3f s: commanding zero torque",
               state_timeout_s_);
  publish(zero);
}

void ControllerNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  // The subscriptions' own counts (they lock their own mutex: read before ours).
  std::vector<std::string> foreign = joint_state_sub_.foreignPublishers();
  for (const auto& f : walker_state_sub_.foreignPublishers())
    if (std::find(foreign.begin(), foreign.end(), f) == foreign.end()) foreign.push_back(f);
  walker_ros_utils::GuardedSubscriptionCounters bounds = joint_state_sub_.counters();
  const walker_ros_utils::GuardedSubscriptionCounters truth_bounds = walker_state_sub_.counters();
  bounds.rejected_too_large += truth_bounds.rejected_too_large;
  bounds.rejected_malformed += truth_bounds.rejected_malformed;
  bounds.dropped_connections += truth_bounds.dropped_connections;
  if (bounds.last_rejection.empty()) bounds.last_rejection = truth_bounds.last_rejection;
  std::lock_guard<std::mutex> lock(mutex_);
  const ControllerCounters& c = logic_->counters();
  const std::uint64_t rejected =
      c.rejectedTotal() + bounds.rejected_too_large + bounds.rejected_malformed;
  if (stale_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "joint states stale: commanding zero torque");
  else if (!logic_->haveState())
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for joint states");
  else if (c.non_finite_torques > last_non_finite_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "refusing non-finite torques (eq. (10) overflowed)");
  else if (rejected > last_rejected_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "rejecting malformed or implausible inputs");
  else if (!foreign.empty())
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "ignoring " + foreign.front() + " on " + joint_state_sub_.getTopic() +
                       (foreign.size() > 1 ? " and " + std::to_string(foreign.size() - 1) + " more"
                                           : std::string()) +
                       ": not a state source");
  else if (reconfigure_refusals_ > 0 &&
           (ros::SteadyTime::now() - last_refusal_time_).toSec() < kRefusalShownS)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "reconfigure refused: " + last_refusal_);
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
  last_rejected_ = rejected;
  last_non_finite_ = c.non_finite_torques;
  const SelfExcitationConfig& law = logic_->law().config();
  status.add("k (N m/rad)", law.gain_nm_per_rad);
  status.add("max torque (N m)", law.max_torque_nm);
  status.add("theta3 source",
             law.theta3_source == Theta3Source::kGroundTruth ? "ground_truth" : "estimate");
  status.add("swing leg", logic_->phase().swingLeg() == SwingLeg::kInner ? "inner" : "outer");
  status.add("swing knee", logic_->phase().swingKneeFree() ? "free" : "locked");
  status.add("joint states accepted", c.joint_states);
  status.add("walker states accepted", c.walker_states);
  status.add("commands published", c.commands);
  status.add("rejected total", rejected);
  for (int e = 1; e < static_cast<int>(JointStateError::kCount); ++e)
    status.add(std::string("rejected: ") + jointStateErrorName(static_cast<JointStateError>(e)),
               c.rejected[e]);
  status.add("rejected: walker state", c.rejected_walker_states);
  status.add("rejected: message too large", bounds.rejected_too_large);
  status.add("rejected: counts beyond the bytes", bounds.rejected_malformed);
  status.add("last message refused unread",
             bounds.last_rejection.empty() ? "none" : bounds.last_rejection);
  status.add("state source", joint_state_sub_.sourcesText());
  std::string foreign_text;
  for (const auto& f : foreign) foreign_text += (foreign_text.empty() ? "" : ", ") + f;
  status.add("ignored publishers (not connected)", foreign_text.empty() ? "none" : foreign_text);
  status.add("connections dropped", bounds.dropped_connections);
  status.add("unpaired joint states (ground truth)", c.unpaired);
  status.add("commands refused: non-finite torque", c.non_finite_torques);
  status.add("joint limits", logic_->options().plausibility.describeLimits());
  status.add("stale episodes", stale_count_);
  status.add("reconfigure refusals", reconfigure_refusals_);
  status.add("last reconfigure refusal", last_refusal_.empty() ? "none" : last_refusal_);
}

}  // namespace walker_control

PLUGINLIB_EXPORT_CLASS(walker_control::ControllerNodelet, nodelet::Nodelet)

#include "walker_sim/ros/sim_nodelet.h"

#include <ros/master.h>
#include <ros/network.h>
#include <rosgraph_msgs/Clock.h>
#include <sys/prctl.h>
#include <walker_ros_utils/master_watch.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <pluginlib/class_list_macros.hpp>

#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "walker_sim/constants.h"
#include "walker_sim/ros/ros_messages.h"
#include "walker_sim/state_checks.h"
#include "walker_sim/urdf_loader.h"

namespace walker_sim {
namespace {
// realtime: a loop that falls further behind than this skips ahead instead of racing to catch up.
constexpr double kMaxLag_s = 0.25;
}  // namespace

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

HybridState SimNodelet::initialState() const {
  return paperInitialState(*model_, options_.initial_step_length_m, options_.initial_stance);
}

void SimNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  std::string error;
  if (!loadSimNodeOptions(pnh, &options_, &error)) {
    NODELET_FATAL("walker_sim: bad parameters, not starting:\n%s", error.c_str());
    throw std::runtime_error("walker_sim: " + error);
  }
  period_ns_ = options_.periodNs();
  {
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
  }
  busy_poll_ = std::chrono::duration_cast<SteadyClock::duration>(
      std::chrono::duration<double>(options_.busy_poll_s));

  std::string urdf;
  const std::string description = nh.resolveName(options_.robot_description_param);
  if (!nh.getParam(options_.robot_description_param, urdf)) {
    const std::string why = "parameter " + description +
                            " (the robot's URDF) is not set or not a string; walker_launch "
                            "common.launch loads it";
    NODELET_FATAL("walker_sim: %s", why.c_str());
    throw std::runtime_error("walker_sim: " + why);
  }
  try {
    WalkerParameters parameters = loadWalkerFromUrdfString(urdf);
    parameters.slope_rad = options_.slope_deg * kPi / 180.0;
    parameters.heel_strike_velocity_factor = options_.heel_strike_velocity_factor;
    model_ = std::make_unique<WalkerModel>(parameters);
    // The initial step must be possible for this robot.
    const double leg = parameters.leg(options_.initial_stance).length_m();
    if (!(options_.initial_step_length_m < 1.5 * leg))
      throw std::invalid_argument("parameter " + pnh.resolveName("initial_step_length") + " = " +
                                  std::to_string(options_.initial_step_length_m) +
                                  " m is out of range for this robot: allowed (0, " +
                                  std::to_string(1.5 * leg) + ") m");
  } catch (const std::exception& e) {
    NODELET_FATAL("walker_sim: cannot build the walker from %s: %s", description.c_str(), e.what());
    throw std::runtime_error(std::string("walker_sim: ") + e.what());
  }

  SimulatorOptions sim_options;
  sim_options.integrator.kind = IntegratorKind::kFixedStep;
  sim_options.integrator.fixed_step_s = options_.integration_step_s;
  world_ = std::make_unique<WorldGeometry>(*model_);
  sim_ = std::make_unique<Simulator>(*model_, sim_options);
  sim_->setTorqueSource(&held_);
  sim_->onEvent([this](const GaitEventRecord& r) { onCoreEvent(r); });
  sim_->onStep([this](const StepRecord& r) { onCoreStep(r); });
  markers_ = std::make_unique<GaitMarkers>(*world_, options_.world_frame, options_.path_points,
                                           options_.footprints);

  const bool lockstep = options_.mode == SimMode::kLockstep;
  epoch_ = lockstep ? ros::Time(1.0) : ros::Time::now();
  epoch_ns_ = static_cast<long long>(epoch_.toNSec());
  auto every = [this](double rate_hz) -> long long {
    if (!(rate_hz > 0.0)) return 0;
    return std::max<long long>(1, std::llround(1e9 / rate_hz / period_ns_));
  };
  tf_every_ = every(options_.tf_rate_hz);
  marker_every_ = every(options_.marker_rate_hz);
  clock_every_ = options_.clock_period_s > 0.0 ? every(1.0 / options_.clock_period_s) : 1;
  paused_ = options_.start_paused;
  started_ = lockstep || !options_.wait_for_command;
  {
    std::string message;
    if (!resetTo(initialState(), &message))
      throw std::runtime_error("walker_sim: the initial state is not valid: " + message);
  }

  // Publishers: queues long enough that a recorder or the controller never loses a state.
  joint_state_pub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 2000);
  walker_state_pub_ = nh.advertise<walker_msgs::WalkerState>("walker/state", 2000);
  event_pub_ = nh.advertise<walker_msgs::GaitEvent>("walker/gait_event", 100);
  marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("walker/markers", 10);
  if (lockstep) clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 100);
  tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();

  // Commands on a queue of their own: served by the loop (lockstep) or called inline (realtime).
  ros::NodeHandle command_nh(nh);
  command_nh.setCallbackQueue(lockstep ? static_cast<ros::CallbackQueueInterface*>(&command_queue_)
                                       : &inline_command_queue_);
  command_sub_ = command_nh.subscribe("walker/hip_torque", 100, &SimNodelet::commandCallback, this,
                                      ros::TransportHints().tcpNoDelay());

  reset_srv_ = nh.advertiseService("walker/reset", &SimNodelet::resetService, this);
  pause_srv_ = nh.advertiseService("walker/pause", &SimNodelet::pauseService, this);
  resume_srv_ = nh.advertiseService("walker/resume", &SimNodelet::resumeService, this);

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("walker_sim");
  updater_->add("simulation", this, &SimNodelet::diagnose);
  diagnostics_timer_ = nh.createSteadyTimer(
      ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->force_update(); });
  walker_ros_utils::MasterWatch::instance();  // reports a lost master, registers again

  const WalkerParameters& p = model_->parameters();
  NODELET_INFO(
      "walker_sim: %s mode, %s %.6g, RK4 step %.6g s, leg lengths inner %.3f / outer %.3f m, "
      "slope %.3f deg, start: step %.3f m on the %s leg%s",
      lockstep ? "lockstep" : "realtime", lockstep ? "control period (s)" : "publish rate (Hz)",
      lockstep ? options_.control_period_s : options_.publish_rate_hz, options_.integration_step_s,
      p.leg(Leg::kInner).length_m(), p.leg(Leg::kOuter).length_m(), options_.slope_deg,
      options_.initial_step_length_m, legName(options_.initial_stance),
      options_.start_paused ? " (paused)" : "");
  running_ = true;
  init_done_ = SteadyClock::now();
  thread_ = std::thread(&SimNodelet::loop, this);
}

bool SimNodelet::resetTo(HybridState s, std::string* message) {
  s.time_s = tickSeconds(tick_);
  s.stance_foot_m = 0.0;
  s.step_index = 0;
  {
    const std::string why = whyNotIntegrable(*model_, s);
    if (!why.empty()) {
      *message = why;
      return false;
    }
  }
  try {
    sim_->reset(s);
  } catch (const std::exception& e) {
    *message = e.what();
    return false;
  }
  core_offset_s_ = 0.0;
  fallen_ = sim_->stopped();  // a state that fails at once (e.g. the foot cannot lift)
  if (fallen_) {
    fall_time_s_ = tickSeconds(tick_);
    fall_reason_ = eventName(sim_->stopReason());
  }
  held_.set(0.0);
  zero_next_tick_ = true;  // an answer to a state before the reset must not act after it
  command_buffer_.initRT(Command());
  steps_ = 0;
  last_good_state_ = sim_->state();
  next_path_sample_s_ = s.time_s;
  markers_->clear();
  const HybridState& now = sim_->state();
  markers_->addFootprint(now.stance_foot_m, now.stance);
  // The swing foot's place along the floor, where it starts on the floor.
  const Vector2 tip = model_->swingTipPosition(now.stance, now.theta_rad);
  if (std::abs(tip.y()) < 1e-6) markers_->addFootprint(now.stance_foot_m - tip.x(), now.swing());
  std::ostringstream m;
  m << "reset: " << legName(now.stance) << " leg standing, theta = [" << now.theta_rad.transpose()
    << "] rad, omega = [" << now.omega_radps.transpose() << "] rad/s";
  if (fallen_) m << "; the walker stops at once: " << fall_reason_;
  *message = m.str();
  return true;
}

void SimNodelet::integrationFailed(const std::string& why) {
  const double t = tickSeconds(tick_);
  const HybridState bad = sim_->state();
  std::ostringstream bad_text;
  bad_text << "theta = [" << bad.theta_rad.transpose() << "] rad, omega = ["
           << bad.omega_radps.transpose() << "] rad/s";
  try {
    sim_->reset(last_good_state_);  // the walk stops where it last was integrable
  } catch (const std::exception&) {
  }
  fallen_ = true;
  ++falls_;
  fall_time_s_ = t;
  fall_reason_ = "integration failed";
  auto msg = boost::make_shared<walker_msgs::GaitEvent>();
  msg->header.frame_id = options_.world_frame;
  msg->header.stamp = stampOf(tick_);
  msg->type = walker_msgs::GaitEvent::INTEGRATION_FAILED;
  msg->stance_leg = last_good_state_.stance == Leg::kInner ? walker_msgs::WalkerState::LEG_INNER
                                                           : walker_msgs::WalkerState::LEG_OUTER;
  msg->step_index = static_cast<std::uint32_t>(last_good_state_.step_index);
  for (int i = 0; i < 3; ++i) {
    msg->theta_rad[i] = last_good_state_.theta_rad[i];
    msg->omega_before_radps[i] = msg->omega_after_radps[i] = last_good_state_.omega_radps[i];
  }
  msg->description = "integration failed at t = " + std::to_string(t) + " s: " + why +
                     "; the walker stops at the last good state until reset";
  pending_events_.push_back(msg);
  NODELET_ERROR(
      "walker_sim: integration failed at t = %.4f s (%s; %s): the walker stops at the "
      "last integrable state until %s",
      t, why.c_str(), bad_text.str().c_str(),
      options_.auto_reset ? "the automatic reset" : "a reset");
}

void SimNodelet::onCoreEvent(const GaitEventRecord& r) {
  auto msg = boost::make_shared<walker_msgs::GaitEvent>();
  msg->header.frame_id = options_.world_frame;
  ros::Duration d;
  d.fromSec(r.time_s + core_offset_s_);
  msg->header.stamp = epoch_ + d;
  fillGaitEvent(r, msg.get());
  pending_events_.push_back(msg);
  if (r.type == EventType::kHeelStrike) {
    const HybridState& s = sim_->state();  // already after the impact
    markers_->addFootprint(s.stance_foot_m, s.stance);
  }
}

void SimNodelet::onCoreStep(const StepRecord& r) {
  ++steps_;
  last_step_length_m_ = r.length_m;
  last_step_duration_s_[1] = last_step_duration_s_[0];
  last_step_duration_s_[0] = r.duration_s;
  last_velocity_mps_ = r.mean_velocity_mps;
}

std::string SimNodelet::statusText() const {
  const HybridState& s = sim_->state();
  char text[256];
  const char* phase =
      s.phase == Phase::kKneeFree ? "phase 1: swing knee free" : "phase 2: swing knee locked";
  std::snprintf(text, sizeof text, "%s | %s leg stands\nstep %d | %.3f m/s | t = %.1f s%s", phase,
                legName(s.stance), s.step_index, last_velocity_mps_, tickSeconds(tick_),
                fallen_ ? ("\nFELL: " + fall_reason_ + " (reset to restart)").c_str()
                        : (paused_ ? "\npaused" : (!started_ ? "\nwaiting for a command" : "")));
  return text;
}

void SimNodelet::advanceTick() {
  const double t = tickSeconds(tick_);
  const bool lockstep = options_.mode == SimMode::kLockstep;
  // The torque acting over the tick that ends now.
  double torque = 0.0;
  if (zero_next_tick_)
    zero_next_tick_ = false;
  else if (lockstep)
    torque = lockstep_torque_nm_;
  else {
    const Command& c = command_buffer_.readFromRT();
    if (c.valid) {
      const double age = std::chrono::duration<double>(SteadyClock::now() - c.received).count();
      if (age <= options_.command_timeout_s) {
        torque = c.torque_nm;
        if (command_timed_out_) NODELET_INFO("walker_sim: commands are back");
        command_timed_out_ = false;
        started_ = true;
      } else {
        if (!command_timed_out_) {
          ++command_timeouts_;
          NODELET_WARN(
              "walker_sim: the last HipTorque is %.3f s old (command_timeout %.3f s): "
              "zero torque until commands come again",
              age, options_.command_timeout_s);
        }
        command_timed_out_ = true;
        NODELET_WARN_THROTTLE(2.0, "walker_sim: no HipTorque for %.3f s: hip torque is zero", age);
      }
    }
  }
  if (std::abs(torque) > options_.hip_torque_limit_nm) {
    ++torque_saturated_ticks_;
    torque = std::copysign(options_.hip_torque_limit_nm, torque);
  }
  held_.set(torque);

  const bool frozen = paused_ || fallen_ || !started_;
  if (!frozen) {
    std::string failure;
    try {
      sim_->advanceTo(t - core_offset_s_);
      failure = whyNotIntegrable(*model_, sim_->state());
    } catch (const std::exception& e) {
      failure = e.what();
    }
    if (!failure.empty()) {
      integrationFailed(failure);
    } else {
      last_good_state_ = sim_->state();
    }
    if (sim_->stopped() && !fallen_) {
      fallen_ = true;
      ++falls_;
      fall_time_s_ = t;
      fall_reason_ = eventName(sim_->stopReason());
      const HybridState& s = sim_->state();
      NODELET_ERROR(
          "walker_sim: the walker fell (%s) at t = %.4f s in step %d; it stays down until "
          "%s (service %s)",
          fall_reason_.c_str(), t, s.step_index,
          options_.auto_reset ? "the automatic reset" : "a reset", reset_srv_.getService().c_str());
    }
  }
  // While frozen, the core's time stands still and the ROS clock goes on.
  core_offset_s_ = t - sim_->state().time_s;

  if (fallen_ && options_.auto_reset && t - fall_time_s_ >= options_.auto_reset_delay_s) {
    std::string message;
    if (resetTo(initialState(), &message))
      NODELET_WARN("walker_sim: auto reset after the fall: %s", message.c_str());
    else
      NODELET_ERROR("walker_sim: auto reset failed: %s", message.c_str());
  }

  const HybridState& s = sim_->state();
  const ros::Time stamp = stampOf(tick_);
  joint_state_msg_ = boost::make_shared<sensor_msgs::JointState>();
  joint_state_msg_->header.stamp = stamp;
  joint_state_msg_->header.seq = joint_state_seq_++;
  fillJointState(*model_, s, frozen ? 0.0 : torque, joint_state_msg_.get());

  {
    // Built every tick (a controller on ground truth may connect at any time; a resend needs it).
    walker_state_msg_ = boost::make_shared<walker_msgs::WalkerState>();
    walker_state_msg_->header.stamp = stamp;
    walker_state_msg_->header.frame_id = options_.world_frame;
    SampleExtras extras = sim_->extras();
    if (frozen) extras = SampleExtras();
    fillWalkerState(*model_, *world_, s, extras, walker_state_msg_.get());
  }

  send_tf_ = tf_every_ > 0 && tick_ % tf_every_ == 0;
  if (send_tf_) {
    base_tf_.header.stamp = stamp;
    base_tf_.header.frame_id = options_.world_frame;
    base_tf_.child_frame_id = options_.base_frame;
    base_tf_.transform = toTransform(world_->basePose(s));
  }
  if (s.time_s >= next_path_sample_s_ && !frozen) {
    markers_->addSample(s);
    next_path_sample_s_ = s.time_s + options_.path_sample_period_s;
  }
  marker_msg_.reset();
  if (marker_every_ > 0 && tick_ % marker_every_ == 0 && marker_pub_.getNumSubscribers() > 0)
    marker_msg_ = boost::make_shared<visualization_msgs::MarkerArray>(
        markers_->build(s, stamp, statusText()));
  send_clock_ = lockstep && clock_every_ > 0 && tick_ % clock_every_ == 0;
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
    const int slot = static_cast<int>(tick_ % kSentRing);
    sent_stamp_ns_[slot].store(-1, std::memory_order_release);
    sent_at_ns_[slot].store(state_sent_.time_since_epoch().count(), std::memory_order_release);
    sent_stamp_ns_[slot].store(static_cast<long long>(stamp.toNSec()), std::memory_order_release);
  }
  joint_state_pub_.publish(joint_state_msg_);
  ++joint_states_published_;
  if (send_tf_) tf_broadcaster_->sendTransform(base_tf_);
  if (marker_msg_) marker_pub_.publish(marker_msg_);
}

void SimNodelet::commandCallback(const ros::MessageEvent<walker_msgs::HipTorque const>& event) {
  const SteadyClock::time_point now = SteadyClock::now();
  const walker_msgs::HipTorque::ConstPtr& msg = event.getConstMessage();
  const ros::Time ros_now = options_.mode == SimMode::kRealtime ? ros::Time::now() : ros::Time();
  CommandVerdict verdict;
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    verdict =
        checkCommand(*msg, event.getPublisherName(), ros_now, command_checks_, &command_gate_);
    if (verdict == CommandVerdict::kForeignSource) {
      last_foreign_source_ = event.getPublisherName();
      last_foreign_at_ = now;
    }
  }
  switch (verdict) {
    case CommandVerdict::kAccepted:
      break;
    case CommandVerdict::kNonFinite:
      ++commands_rejected_nan_;
      NODELET_WARN_THROTTLE(
          1.0, "walker_sim: rejected a HipTorque with torque_nm = %f (%llu so far)", msg->torque_nm,
          static_cast<unsigned long long>(commands_rejected_nan_.load()));
      return;
    case CommandVerdict::kOutOfRange:
      ++commands_rejected_range_;
      NODELET_WARN_THROTTLE(
          1.0, "walker_sim: rejected a HipTorque of %.3f N m (limit ~max_hip_torque = %.3f N m)",
          msg->torque_nm, options_.max_hip_torque_nm);
      return;
    case CommandVerdict::kStampOutOfRange:
      ++commands_rejected_stamp_;
      NODELET_WARN_THROTTLE(1.0, "walker_sim: rejected a HipTorque from %s: %s (%llu so far)",
                            event.getPublisherName().c_str(),
                            walker_ros_utils::describeStamp(
                                msg->header.stamp, ros_now, command_checks_.stamp_window,
                                walker_ros_utils::checkStamp(msg->header.stamp, ros_now,
                                                             command_checks_.stamp_window))
                                .c_str(),
                            static_cast<unsigned long long>(commands_rejected_stamp_.load()));
      return;
    case CommandVerdict::kForeignSource:
      ++commands_rejected_source_;
      NODELET_WARN_THROTTLE(1.0,
                            "walker_sim: rejected a HipTorque from %s: the command source is %s "
                            "(~command_source; %llu rejected so far)",
                            event.getPublisherName().c_str(), command_gate_.allowedText().c_str(),
                            static_cast<unsigned long long>(commands_rejected_source_.load()));
      return;
  }
  if (options_.mode == SimMode::kLockstep) {
    // Runs on the loop thread (it serves this queue).
    if (answered_ || msg->header.stamp != awaited_stamp_) {
      ++commands_stale_;
      return;
    }
    answered_ = true;
    lockstep_torque_nm_ = msg->torque_nm;
    latency_.add(std::chrono::duration<double>(now - state_sent_).count());
    ++commands_accepted_;
    return;
  }
  Command c;
  c.torque_nm = msg->torque_nm;
  c.stamp = msg->header.stamp;
  c.received = now;
  c.valid = true;
  command_buffer_.writeFromNonRT(c);
  ++commands_accepted_;
  if (msg->header.stamp.isZero()) return;
  stamp_latency_.add(walker_ros_utils::secondsBetween(ros_now, msg->header.stamp));
  // From the moment its state was published (not the tick's nominal time).
  const long long stamp_ns = static_cast<long long>(msg->header.stamp.toNSec());
  const long long tick = (stamp_ns - epoch_ns_.load()) / period_ns_;
  if (tick < 0) return;
  const int slot = static_cast<int>(tick % kSentRing);
  const long long before = sent_stamp_ns_[slot].load(std::memory_order_acquire);
  const long long sent_at = sent_at_ns_[slot].load(std::memory_order_acquire);
  if (before == stamp_ns && sent_stamp_ns_[slot].load(std::memory_order_acquire) == stamp_ns)
    latency_.add(1e-9 * static_cast<double>(now.time_since_epoch().count() - sent_at));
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
    if (subscribers >= options_.start_subscribers && publishers >= 1) return true;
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
  const SteadyClock::time_point deadline =
      start + std::chrono::duration_cast<SteadyClock::duration>(
                  std::chrono::duration<double>(options_.lockstep_command_wait_s));
  const auto resend_every = std::chrono::duration<double>(options_.lockstep_resend_s);
  SteadyClock::time_point next_resend =
      start + std::chrono::duration_cast<SteadyClock::duration>(resend_every);
  while (running_) {
    if (answered_) return true;
    const auto now = SteadyClock::now();
    if (now >= deadline) {
      std::ostringstream s;
      s.precision(9);
      s << "lockstep: no HipTorque on " << command_sub_.getTopic() << " answered the state stamped "
        << stamp.toSec() << " s within " << options_.lockstep_command_wait_s
        << " s (~lockstep_command_wait; " << command_sub_.getNumPublishers()
        << " publishers connected): the controller is gone or does not echo the JointState's stamp";
      stop(s.str(), true);
      return false;
    }
    if (now >= next_resend) {
      ++lockstep_resends_;
      NODELET_WARN(
          "walker_sim: lockstep: no answer to the state stamped %.6f s after %.2f s; sending it "
          "again",
          stamp.toSec(), std::chrono::duration<double>(now - start).count());
      walker_state_pub_.publish(walker_state_msg_);
      joint_state_pub_.publish(joint_state_msg_);
      next_resend = now + std::chrono::duration_cast<SteadyClock::duration>(resend_every);
    }
    // Poll a while before sleeping (~busy_poll): in one process the answer comes within
    // microseconds, and waking a sleeping thread takes tens of them.
    command_queue_.callAvailable(std::min(deadline, next_resend), busy_poll_);
  }
  return false;
}

void SimNodelet::stop(const std::string& why, bool error) {
  {
    // The run's figures, for the log and the benchmarks.
    const LatencyStats::Summary l = latency_.summary();
    const double wall = std::chrono::duration<double>(SteadyClock::now() - cycles_since_).count();
    const bool lockstep = options_.mode == SimMode::kLockstep;
    NODELET_INFO(
        "walker_sim: summary: %s, %llu ticks, %llu cycles in %.3f s wall (%.1f cycles/s), "
        "%s p50 %.4f ms p99 %.4f ms max %.4f ms over %zu samples",
        lockstep ? "lockstep" : "realtime", static_cast<unsigned long long>(tick_),
        static_cast<unsigned long long>(cycles_.load()), wall,
        wall > 0 ? cycles_.load() / wall : 0.0, lockstep ? "round trip" : "command latency",
        l.p50 * 1e3, l.p99 * 1e3, l.max * 1e3, l.count);
    if (!lockstep) {
      const LatencyStats::Summary s = stamp_latency_.summary();
      NODELET_INFO(
          "walker_sim: summary: command latency from the state's stamp (its tick's nominal time) "
          "p50 %.4f ms p99 %.4f ms max %.4f ms",
          s.p50 * 1e3, s.p99 * 1e3, s.max * 1e3);
    }
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_reason_ = why;
    stopped_with_error_ = error;
  }
  running_ = false;
  if (error)
    NODELET_ERROR("walker_sim: %s", why.c_str());
  else
    NODELET_INFO("walker_sim: %s", why.c_str());
  if (updater_) updater_->force_update();
  if ((error && options_.shutdown_on_error) || (!error && options_.shutdown_after_duration))
    endProcess();
}

void SimNodelet::endProcess() {
  if (ros::this_node::getName() == getName()) {
    // Our own process (walker_sim_node): shut it down.
    NODELET_INFO("walker_sim: shutting down");
    ros::requestShutdown();
    return;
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
  request[1] = std::string("walker_sim finished: ") + stop_reason_;
  NODELET_INFO("walker_sim: asking the load client %s to shut down", getName().c_str());
  if (!client.execute("shutdown", request, response))
    NODELET_ERROR("walker_sim: the load client %s did not take the shutdown request",
                  getName().c_str());
  client.close();
}

void SimNodelet::loop() {
  prctl(PR_SET_TIMERSLACK, 1UL);  // wake-ups to the microsecond, not the default 50 us
  const bool lockstep = options_.mode == SimMode::kLockstep;
  if (lockstep && !waitForPeers()) return;
  const auto period = std::chrono::nanoseconds(period_ns_);
  auto start = SteadyClock::now();
  cycles_since_ = start;
  diag_time_ = start;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!lockstep) epoch_ = ros::Time::now();
    epoch_ns_ = static_cast<long long>(epoch_.toNSec());
    advanceTick();  // tick 0: the initial state
  }
  while (running_) {
    if (lockstep) {
      awaited_stamp_ = joint_state_msg_->header.stamp;
      answered_ = false;
      publishTick();
      if (!waitForAnswer(awaited_stamp_)) break;
      ++cycles_;
      if (options_.max_speed > 0.0) {
        // At most max_speed times real time (e.g. so that a recorder keeps up).
        const auto due =
            start + std::chrono::duration_cast<SteadyClock::duration>(
                        std::chrono::duration<double>(tickSeconds(tick_ + 1) / options_.max_speed));
        if (SteadyClock::now() < due) std::this_thread::sleep_until(due);
      }
      std::unique_lock<std::mutex> lock(mutex_);
      const auto paused_at = SteadyClock::now();
      resume_cv_.wait(lock, [this] { return !paused_ || !running_; });
      start += SteadyClock::now() - paused_at;  // a pause does not count against max_speed
      if (!running_) break;
      ++tick_;
      advanceTick();
    } else {
      publishTick();
      auto next = start + period * (tick_ + 1);
      const auto now = SteadyClock::now();
      if (now > next + std::chrono::duration_cast<SteadyClock::duration>(
                           std::chrono::duration<double>(kMaxLag_s))) {
        // Far behind (the machine stalled): skip ahead instead of racing through the backlog.
        ++realtime_overruns_;
        const long long behind = (now - next) / period;
        NODELET_WARN("walker_sim: the real-time loop is %.3f s behind: skipping %lld ticks",
                     std::chrono::duration<double>(now - next).count(), behind);
        start += period * behind;
        next = start + period * (tick_ + 1);
        std::lock_guard<std::mutex> lock(mutex_);
        ros::Duration skipped;
        skipped.fromNSec(behind * period_ns_);
        epoch_ += skipped;  // stamps stay on the wall clock
        epoch_ns_ = static_cast<long long>(epoch_.toNSec());
      } else if (now > next)
        ++realtime_late_ticks_;
      std::this_thread::sleep_until(next);
      std::lock_guard<std::mutex> lock(mutex_);
      ++tick_;
      ++cycles_;
      advanceTick();
    }
    if (options_.duration_s > 0.0 && tickSeconds(tick_) >= options_.duration_s - 1e-12) {
      publishTick();
      std::ostringstream s;
      s << "duration " << options_.duration_s << " s of simulated time reached after "
        << sim_->state().step_index << " steps in this walk, " << falls_ << " falls, "
        << joint_states_published_ << " joint states published";
      stop(s.str(), false);
      break;
    }
  }
}

bool SimNodelet::resetService(walker_msgs::Reset::Request& req, walker_msgs::Reset::Response& res) {
  const Leg stance =
      req.stance_leg == walker_msgs::WalkerState::LEG_OUTER ? Leg::kOuter : Leg::kInner;
  if (req.stance_leg > walker_msgs::WalkerState::LEG_OUTER) {
    res.success = false;
    res.message =
        "stance_leg must be LEG_INNER (0) or LEG_OUTER (1), got " + std::to_string(req.stance_leg);
    return true;
  }
  HybridState s;
  switch (req.mode) {
    case walker_msgs::Reset::Request::MODE_STEP_LENGTH: {
      const double leg = model_->parameters().leg(stance).length_m();
      if (!(req.step_length_m > 0.0 && req.step_length_m < 1.5 * leg)) {
        res.success = false;
        res.message = "step_length_m = " + std::to_string(req.step_length_m) +
                      " m is out of range: allowed (0, " + std::to_string(1.5 * leg) + ") m";
        return true;
      }
      s = paperInitialState(*model_, req.step_length_m, stance);
      break;
    }
    case walker_msgs::Reset::Request::MODE_STATE:
      s.phase = Phase::kKneeFree;
      s.stance = stance;
      for (int i = 0; i < 3; ++i) {
        s.theta_rad[i] = req.theta_rad[i];
        s.omega_radps[i] = req.omega_radps[i];
      }
      break;
    case walker_msgs::Reset::Request::MODE_LIMIT_CYCLE: {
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
              options_.reference_gain_nm_per_rad, limit_cycle_->period_s,
              limit_cycle_->step_length_m, limit_cycle_->stable ? "stable" : "unstable",
              limit_cycle_->multipliers.empty() ? 0.0 : std::abs(limit_cycle_->multipliers[0]));
      }
      if (!limit_cycle_->found) {
        res.success = false;
        res.message = "no limit cycle at ~reference_k = " +
                      std::to_string(options_.reference_gain_nm_per_rad) +
                      " N m/rad: " + limit_cycle_->failure;
        return true;
      }
      s = limit_cycle_->startWith(stance);
      break;
    }
    default:
      res.success = false;
      res.message = "unknown mode " + std::to_string(req.mode) +
                    ": use MODE_STEP_LENGTH (0), MODE_STATE (1) "
                    "or MODE_LIMIT_CYCLE (2)";
      return true;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = resetTo(s, &res.message);
  if (res.success)
    NODELET_INFO("walker_sim: %s", res.message.c_str());
  else
    res.message = "the state was refused: " + res.message;
  return true;
}

bool SimNodelet::pauseService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = !paused_;
  res.message =
      paused_ ? "already paused" : "paused at t = " + std::to_string(tickSeconds(tick_)) + " s";
  paused_ = true;
  return true;
}

bool SimNodelet::resumeService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    res.success = paused_;
    res.message =
        paused_ ? "resumed at t = " + std::to_string(tickSeconds(tick_)) + " s" : "was not paused";
    paused_ = false;
  }
  resume_cv_.notify_all();
  return true;
}

void SimNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const LatencyStats::Summary latency = latency_.summary();
  const auto now = SteadyClock::now();
  const std::uint64_t cycles = cycles_.load();
  const double dt = std::chrono::duration<double>(now - diag_time_).count();
  if (dt > 0.5) {
    diag_rate_ = (cycles - diag_cycles_) / dt;
    diag_cycles_ = cycles;
    diag_time_ = now;
  }
  const int publishers = static_cast<int>(command_sub_.getNumPublishers());
  std::string foreign_source, allowed_sources;
  bool foreign_recently = false;
  {
    std::lock_guard<std::mutex> lock(gate_mutex_);
    foreign_source = last_foreign_source_;
    allowed_sources = command_gate_.allowedText();
    foreign_recently = !foreign_source.empty() && now - last_foreign_at_ < std::chrono::seconds(5);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const bool lockstep = options_.mode == SimMode::kLockstep;
  if (!stop_reason_.empty())
    status.summary(stopped_with_error_ ? diagnostic_msgs::DiagnosticStatus::ERROR
                                       : diagnostic_msgs::DiagnosticStatus::OK,
                   "stopped: " + stop_reason_);
  else if (command_timed_out_)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "command timeout: hip torque is zero");
  else if (fallen_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "fallen (" + fall_reason_ + "): waiting for a reset");
  else if (paused_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "paused");
  else if (!started_)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for the first HipTorque");
  else if (publishers > 1 || foreign_recently)
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   std::to_string(publishers) + " publishers on " + command_sub_.getTopic() +
                       (foreign_source.empty() ? std::string()
                                               : ": rejecting the commands of " + foreign_source));
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "walking");
  const HybridState& s = sim_->state();
  status.add("mode", lockstep ? "lockstep" : "realtime");
  status.add("sim time (s)", tickSeconds(tick_));
  status.add("step index", s.step_index);
  status.add("steps since reset", steps_);
  status.add("falls", falls_);
  status.add("last step length (m)", last_step_length_m_);
  status.add("last period (s)", last_step_duration_s_[0] + last_step_duration_s_[1]);
  status.add("last step velocity (m/s)", last_velocity_mps_);
  status.add("joint states published", joint_states_published_);
  status.add("commands accepted", commands_accepted_.load());
  status.add("commands rejected: non-finite", commands_rejected_nan_.load());
  status.add("commands rejected: out of range", commands_rejected_range_.load());
  status.add("commands ignored: stale stamp", commands_stale_.load());
  status.add("commands rejected: stamp out of range", commands_rejected_stamp_.load());
  status.add("commands rejected: not from the command source", commands_rejected_source_.load());
  status.add("command source", allowed_sources);
  status.add("command publishers", publishers);
  status.add("last foreign command source", foreign_source.empty() ? "none" : foreign_source);
  status.add("hip torque limit (N m)", options_.hip_torque_limit_nm);
  status.add("ticks with the hip torque saturated", torque_saturated_ticks_);
  status.add("command timeouts", command_timeouts_);
  status.add("command timed out", command_timed_out_ ? "true" : "false");
  if (!lockstep) {
    const LatencyStats::Summary from_stamp = stamp_latency_.summary();
    status.add("command latency from the stamp p50 (ms)", from_stamp.p50 * 1e3);
    status.add("command latency from the stamp p99 (ms)", from_stamp.p99 * 1e3);
  }
  status.add(lockstep ? "round trip p50 (ms)" : "command latency p50 (ms)", latency.p50 * 1e3);
  status.add(lockstep ? "round trip p99 (ms)" : "command latency p99 (ms)", latency.p99 * 1e3);
  status.add(lockstep ? "round trip max (ms)" : "command latency max (ms)", latency.max * 1e3);
  status.add("latency samples", latency.count);
  if (lockstep) {
    status.add("lockstep cycles", cycles);
    status.add("lockstep cycles/s (last interval)", diag_rate_);
    const double total = std::chrono::duration<double>(now - cycles_since_).count();
    status.add("lockstep cycles/s (since start)", total > 0 ? cycles / total : 0.0);
    status.add("lockstep resends", lockstep_resends_.load());
  } else {
    status.add("realtime late ticks", realtime_late_ticks_.load());
    status.add("realtime skips", realtime_overruns_.load());
  }
}

}  // namespace walker_sim

PLUGINLIB_EXPORT_CLASS(walker_sim::SimNodelet, nodelet::Nodelet)

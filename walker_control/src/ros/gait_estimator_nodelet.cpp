// walker_control/GaitEstimatorNodelet: the gait as the robot's encoders show it (the node
// walker_gait_estimator is a nodelet::Loader of this class).
//
// Subscribes  joint_states            sensor_msgs/JointState, from ~state_source only
//                                     (walker_ros_utils/guarded_subscriber.h)
//             walker/hip_torque       walker_msgs/HipTorque (the controller's command), from
//                                     ~command_source only
//             ~imu_topic              sensor_msgs/Imu (optional, '' none): the body pitch of the
//                                     odometry instead of eq. (10)'s, from ~imu_source only
// Publishes   walker/gait_event       walker_msgs/GaitEvent: KNEE_STRIKE, HEEL_STRIKE (stamped
//                                     with the located impact, published a fit window later)
//             walker/estimated_state  walker_msgs/WalkerState, one per joint-state stamp (when
//                                     the next stamp comes)
//             tf                      ~odom_frame -> base_link (the leg odometry; ~publish_tf)
//             walker/markers          visualization_msgs/MarkerArray in ~odom_frame, ~marker_rate:
//                                     the gait view's floor, footprints, hip and swing-foot paths
//                                     and text from the estimate alone (walker_ros_utils'
//                                     GaitMarkers, the simulator's too)
//             diagnostics             diagnostic_msgs/DiagnosticArray (1 Hz, wall clock)
// Parameters: the table in gait_estimator_params.h (walker_control/README.md). The URDF gives the
// knee stoppers (the knees' locked readings), the joints' limits and the links to the feet.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/TransformStamped.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>
#include <walker_msgs/GaitEvent.h>
#include <walker_msgs/HipTorque.h>
#include <walker_msgs/WalkerState.h>

#include <boost/make_shared.hpp>
#include <cstdio>
#include <limits>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <stdexcept>

#include "walker_control/joint_names.h"
#include "walker_control/knee_stoppers.h"
#include "walker_control/ros/gait_estimator_params.h"
#include "walker_ros_utils/callback_queues.h"
#include "walker_ros_utils/gait_markers.h"
#include "walker_ros_utils/guarded_subscriber.h"
#include "walker_ros_utils/master_watch.h"
#include "walker_ros_utils/param_checks.h"

namespace walker_control {
class GaitEstimatorNodelet : public nodelet::Nodelet {
 public:
  ~GaitEstimatorNodelet() override {
    state_queue_.disable();
    joint_state_sub_.shutdown();
    imu_sub_.shutdown();
    diagnostics_timer_.stop();
  }

 private:
  void onInit() override {
    try {
      start();
    } catch (const std::exception& e) {
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }

  void start() {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    walker_ros_utils::ParamChecker p(pnh);
    GaitEstimatorNodeOptions read;
    // No age limit (a lockstep simulator's stamps from 1 s against the wall clock).
    read.logic.stamp_window.max_age_s = std::numeric_limits<double>::infinity();
    const walker_ros_utils::ParamHooks checks = {
        {"state_source",
         [&] {
           state_sources_ = walker_ros_utils::readSourceNodes(p, nh, "state_source",
                                                              read.state_source, getName());
         }},
        {"imu_source",
         [&] {
           imu_sources_ =
               walker_ros_utils::readSourceNodes(p, nh, "imu_source", read.imu_source, getName());
         }},
        {"command_source",
         [&] {
           command_sources_ = walker_ros_utils::readSourceNodes(p, nh, "command_source",
                                                                read.command_source, getName());
         }},
    };
    walker_ros_utils::readTable(p, gaitEstimatorParams(), &read, checks);
    const std::string description = nh.resolveName(
        read.robot_description_param.empty() ? "robot_description" : read.robot_description_param);
    std::string urdf;
    std::unique_ptr<FootPositions> feet;
    if (!nh.getParam(read.robot_description_param, urdf)) {
      p.fail(description,
             "(the URDF: the knee stoppers, the joints' limits, the links to the feet) is not set "
             "or not a string; walker_control common.launch loads it");
    } else {
      std::string why = kneeStoppersFromUrdf(urdf, &read.logic.estimator.locked.inner_rad,
                                             &read.logic.estimator.locked.outer_rad);
      WalkerJointLimits limits;
      if (why.empty()) why = jointLimitsFromUrdf(urdf, &limits);
      if (why.empty()) {
        try {
          feet = std::make_unique<FootPositions>(FootPositions::fromUrdf(urdf));
        } catch (const std::exception& e) {
          why = e.what();
        }
      }
      if (!why.empty())
        p.fail(description, "is not a usable walker URDF: " + why);
      else
        read.logic.plausibility = JointPlausibility(limits, read.margins);
    }
    for (const auto& name : p.unknownParameters())
      NODELET_WARN("unknown parameter %s (ignored; typo?)", name.c_str());
    if (!p.ok())
      throw std::runtime_error(
          walker_ros_utils::notStartingBecause("walker_gait_estimator", p.errorText()));
    logic_ = std::make_unique<GaitEstimatorLogic>(read.logic, *feet);
    options_ = read;
    if (read.marker_rate_hz > 0.0) {
      markers_ = std::make_unique<walker_ros_utils::GaitMarkers>(read.logic.odom_frame,
                                                                 read.path_points, read.footprints);
      marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("walker/markers", 10);
    }
    if (read.publish_tf) tf_ = std::make_unique<tf2_ros::TransformBroadcaster>();

    event_pub_ = nh.advertise<walker_msgs::GaitEvent>("walker/gait_event", 100);
    state_pub_ = nh.advertise<walker_msgs::WalkerState>("walker/estimated_state", 100);
    walker_ros_utils::GuardedSubscriptionOptions guarded;
    guarded.sources = state_sources_;
    guarded.queue = &state_queue_;
    guarded.queue_size = 1000;
    guarded.topic = "joint_states";
    joint_state_sub_ = walker_ros_utils::GuardedSubscriber<sensor_msgs::JointState>(
        nh, guarded, [this](const auto& e) { return jointStateCallback(e); });
    walker_ros_utils::GuardedSubscriptionOptions guarded_torque;
    guarded_torque.sources = command_sources_;
    guarded_torque.queue = &state_queue_;
    guarded_torque.queue_size = 100;
    guarded_torque.topic = "walker/hip_torque";
    torque_sub_ = walker_ros_utils::GuardedSubscriber<walker_msgs::HipTorque>(
        nh, guarded_torque, [this](const auto& e) { return torqueCallback(e); });

    if (!read.imu_topic.empty()) {
      walker_ros_utils::GuardedSubscriptionOptions guarded_imu;
      guarded_imu.sources = imu_sources_;
      guarded_imu.queue = &state_queue_;
      guarded_imu.queue_size = 1000;
      guarded_imu.topic = read.imu_topic;
      imu_sub_ = walker_ros_utils::GuardedSubscriber<sensor_msgs::Imu>(
          nh, guarded_imu, [this](const auto& e) { return imuCallback(e); });
    }

    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID("walker_gait_estimator");
    updater_->add("gait estimator", this, &GaitEstimatorNodelet::diagnose);
    diagnostics_timer_ = nh.createSteadyTimer(
        ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_->force_update(); });
    walker_ros_utils::MasterWatch::instance();
    NODELET_INFO(
        "walker_gait_estimator: knee stoppers inner %.4f / outer %.4f rad, heel strikes published "
        "%.3f s after the knee's first flexed sample; the pitch %s",
        read.logic.estimator.locked.inner_rad, read.logic.estimator.locked.outer_rad,
        std::max(read.logic.estimator.detection.knee_window_after_s,
                 read.logic.estimator.detection.hip_window_after_s),
        read.imu_topic.empty() ? "from eq. (10), -hip/2 (no ~imu_topic)"
                               : ("from the IMU on " + nh.resolveName(read.imu_topic) +
                                  " while it is recent, else eq. (10)'s")
                                     .c_str());
  }

  bool jointStateCallback(const ros::MessageEvent<sensor_msgs::JointState const>& event) {
    std::vector<walker_msgs::GaitEvent> events;
    auto state = boost::make_shared<walker_msgs::WalkerState>();
    std::string why;
    GaitEstimatorLogic::Verdict verdict;
    std::uint64_t rejected;
    double pitch_rad;
    boost::shared_ptr<visualization_msgs::MarkerArray> markers;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const ros::Time reference = walker_ros_utils::stampReference(
          ros::Time::now(), logic_->haveState() ? logic_->lastStamp() : ros::Time());
      verdict =
          logic_->onJointState(*event.getConstMessage(), reference, &events, state.get(), &why);
      rejected = logic_->counters().rejectedTotal();
      pitch_rad = logic_->estimator().estimate().pitch_rad;
      if (verdict == GaitEstimatorLogic::Verdict::kUsed && markers_)
        markers = updateMarkers(state->header.stamp);
    }
    if (verdict == GaitEstimatorLogic::Verdict::kHeld) return true;
    if (verdict == GaitEstimatorLogic::Verdict::kRefused) {
      NODELET_WARN_THROTTLE(
          1.0, "walker_gait_estimator: rejected a JointState from %s: %s (%llu rejected so far)",
          event.getPublisherName().c_str(), why.c_str(), static_cast<unsigned long long>(rejected));
      return false;
    }
    for (const auto& e : events) event_pub_.publish(boost::make_shared<walker_msgs::GaitEvent>(e));
    state_pub_.publish(state);
    if (tf_) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = state->header.stamp;
      t.header.frame_id = state->header.frame_id;
      t.child_frame_id = kBaseLink;
      t.transform.translation.x = state->hip_position_m.x;
      t.transform.translation.z = state->hip_position_m.z;
      t.transform.rotation.y = std::sin(0.5 * pitch_rad);
      t.transform.rotation.w = std::cos(0.5 * pitch_rad);
      tf_->sendTransform(t);
    }
    if (markers) marker_pub_.publish(markers);
    return true;
  }

  // Under mutex_, after a state used: the footprints (each new stance foot where the odometry
  // places it), the paths, and the array when one is due and someone listens.
  boost::shared_ptr<visualization_msgs::MarkerArray> updateMarkers(const ros::Time& stamp) {
    const GaitEstimate& g = logic_->estimator().estimate();
    auto leg = [](SwingLeg l) {
      return l == SwingLeg::kInner ? walker_ros_utils::FootprintLeg::kInner
                                   : walker_ros_utils::FootprintLeg::kOuter;
    };
    auto point = [](double x, double z) {
      geometry_msgs::Point p;
      p.x = x;
      p.z = z;
      return p;
    };
    if (!marker_started_ || g.step_index != marker_step_) {
      markers_->addFootprint(g.stance_foot_x_m, leg(g.stance));
      marker_step_ = g.step_index;
    }
    if (!marker_started_) {
      marker_started_ = true;
      marker_start_s_ = g.t_s;
      next_path_sample_s_ = next_marker_s_ = g.t_s;
    }
    const geometry_msgs::Point hip = point(g.hip_x_m, g.hip_z_m);
    if (g.t_s >= next_path_sample_s_) {
      markers_->addSample(hip, point(g.swing_foot_x_m, g.swing_foot_z_m), g.step_index);
      next_path_sample_s_ = g.t_s + options_.path_sample_period_s;
    }
    if (g.t_s < next_marker_s_) return nullptr;
    next_marker_s_ = g.t_s + 1.0 / options_.marker_rate_hz;
    if (marker_pub_.getNumSubscribers() == 0) return nullptr;
    const double speed =
        g.last_step_duration_s > 0.0 ? g.last_step_length_m / g.last_step_duration_s : 0.0;
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s | %s leg stands\nstep %u | %.3f m/s | t = %.1f s\n(estimated%s)",
                  g.swing_knee_free ? "phase 1: swing knee free" : "phase 2: swing knee locked",
                  g.stance == SwingLeg::kInner ? "inner" : "outer", g.step_index, speed,
                  g.t_s - marker_start_s_, g.pitch_from_imu ? ", pitch from the IMU" : "");
    return boost::make_shared<visualization_msgs::MarkerArray>(
        markers_->build(hip, g.stance_foot_x_m, stamp, text));
  }

  bool imuCallback(const ros::MessageEvent<sensor_msgs::Imu const>& event) {
    std::string why;
    std::uint64_t rejected;
    bool ok;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const ros::Time reference = walker_ros_utils::stampReference(
          ros::Time::now(), logic_->haveState() ? logic_->lastStamp() : ros::Time());
      ok = logic_->onImu(*event.getConstMessage(), reference, &why);
      rejected = logic_->counters().rejectedImus();
    }
    if (ok) return true;
    NODELET_WARN_THROTTLE(
        1.0, "walker_gait_estimator: rejected an Imu from %s: %s (%llu rejected so far)",
        event.getPublisherName().c_str(), why.c_str(), static_cast<unsigned long long>(rejected));
    return false;
  }

  bool torqueCallback(const ros::MessageEvent<walker_msgs::HipTorque const>& event) {
    std::string why;
    std::lock_guard<std::mutex> lock(mutex_);
    if (logic_->onHipTorque(*event.getConstMessage(), &why)) return true;
    NODELET_WARN_THROTTLE(1.0, "walker_gait_estimator: rejected a HipTorque from %s: %s",
                          event.getPublisherName().c_str(), why.c_str());
    return false;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
    const walker_ros_utils::GuardedSubscriptionCounters bounds = joint_state_sub_.counters();
    std::lock_guard<std::mutex> lock(mutex_);
    const GaitEstimatorCounters& c = logic_->counters();
    const walker_ros_utils::GuardedSubscriptionCounters imu_bounds = imu_sub_.counters();
    const std::uint64_t rejected = c.rejectedTotal() + bounds.rejected_too_large +
                                   bounds.rejected_malformed + c.rejectedImus() +
                                   imu_bounds.rejected_too_large + imu_bounds.rejected_malformed;
    if (!logic_->haveState())
      status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for joint states");
    else if (rejected > last_rejected_)
      status.summary(
          diagnostic_msgs::DiagnosticStatus::WARN,
          "rejecting malformed, implausible or out-of-order joint states or IMU samples");
    else
      status.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    last_rejected_ = rejected;
    const GaitEstimate& g = logic_->estimator().estimate();
    status.add("stance leg", g.stance == SwingLeg::kInner ? "inner" : "outer");
    status.add("swing knee", g.swing_knee_free ? "free" : "locked");
    status.add("heel strikes", c.heel_strikes);
    status.add("knee strikes", c.knee_strikes);
    status.add("last step length (m)", g.last_step_length_m);
    status.add("last step duration (s)", g.last_step_duration_s);
    status.add("odometry: hip x (m)", g.hip_x_m);
    status.add("odometry: hip z (m)", g.hip_z_m);
    status.add("joint states accepted", c.joint_states);
    status.add("rejected total", rejected);
    for (int e = 1; e < static_cast<int>(JointStateError::kCount); ++e)
      status.add(std::string("rejected: ") + jointStateErrorName(static_cast<JointStateError>(e)),
                 c.rejected[e]);
    status.add("rejected: out of order", c.rejected_out_of_order);
    status.add("repeated stamps (spread)", c.repeated_stamps);
    status.add("rejected: message too large", bounds.rejected_too_large);
    status.add("rejected: counts beyond the bytes", bounds.rejected_malformed);
    status.add("rejected hip torques", c.rejected_hip_torques);
    status.add("state source", joint_state_sub_.sourcesText());
    status.add("pitch", imu_sub_
                            ? (g.pitch_from_imu ? "the IMU's" : "eq. (10)'s (no recent IMU sample)")
                            : "eq. (10)'s (no ~imu_topic)");
    if (imu_sub_) {
      status.add("IMU samples accepted", c.imus);
      status.add("rejected IMU: stamp out of range", c.rejected_imu_stamps);
      status.add("rejected IMU: orientation (none, non-finite, not unit)",
                 c.rejected_imu_orientations);
      status.add("rejected IMU: out of order", c.rejected_imu_out_of_order);
      status.add("rejected IMU: turning too fast", c.rejected_imu_too_fast);
      status.add("rejected IMU: message too large", imu_bounds.rejected_too_large);
      status.add("rejected IMU: counts beyond the bytes", imu_bounds.rejected_malformed);
      status.add("IMU source", imu_sub_.sourcesText());
    }
  }

  std::mutex mutex_;
  std::unique_ptr<GaitEstimatorLogic> logic_;
  std::uint64_t last_rejected_ = 0;
  walker_ros_utils::InlineCallbackQueue state_queue_;
  std::vector<std::string> state_sources_;
  std::vector<std::string> command_sources_;
  std::vector<std::string> imu_sources_;
  walker_ros_utils::GuardedSubscriber<sensor_msgs::Imu> imu_sub_;
  GaitEstimatorNodeOptions options_;
  std::unique_ptr<walker_ros_utils::GaitMarkers> markers_;
  ros::Publisher marker_pub_;
  bool marker_started_ = false;
  std::uint32_t marker_step_ = 0;
  double marker_start_s_ = 0.0, next_path_sample_s_ = 0.0, next_marker_s_ = 0.0;
  walker_ros_utils::GuardedSubscriber<sensor_msgs::JointState> joint_state_sub_;
  walker_ros_utils::GuardedSubscriber<walker_msgs::HipTorque> torque_sub_;
  ros::Publisher event_pub_, state_pub_;
  ros::SteadyTimer diagnostics_timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
};
}  // namespace walker_control

PLUGINLIB_EXPORT_CLASS(walker_control::GaitEstimatorNodelet, nodelet::Nodelet)

// walker_state_publisher: the suite's robot_state_publisher. The legs' TF from /joint_states, as
// robot_state_publisher computes it (walker_control/joint_transforms.h), but with /joint_states
// read from ~state_source only through walker_ros_utils' guarded subscription: Debian's
// robot_state_publisher connects to every publisher of /joint_states and deserialises what it is
// sent (a 75-byte JointState made it allocate 4.3 GB). Fixed joints once on /tf_static; the moving
// joints on /tf, stamped with the joint state's stamp, at most ~publish_frequency times a second
// of the states' own time (sim time in lockstep). Parameters (private, checked at start; a bad one
// stops the node with its full name and range): publish_frequency (50 Hz, (0, 1000]),
// state_source ('walker_sim walker_driver'), robot_description_param ('robot_description').
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <walker_ros_utils/guarded_subscriber.h>
#include <walker_ros_utils/param_checks.h>
#include <walker_ros_utils/stamp_checks.h>

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "walker_control/joint_transforms.h"

namespace {

geometry_msgs::TransformStamped toMessage(const walker_control::LinkTransform& t,
                                          const ros::Time& stamp) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = t.parent;
  m.child_frame_id = t.child;
  m.transform.translation.x = t.xyz_m[0];
  m.transform.translation.y = t.xyz_m[1];
  m.transform.translation.z = t.xyz_m[2];
  m.transform.rotation.x = t.quaternion_xyzw[0];
  m.transform.rotation.y = t.quaternion_xyzw[1];
  m.transform.rotation.z = t.quaternion_xyzw[2];
  m.transform.rotation.w = t.quaternion_xyzw[3];
  return m;
}

class StatePublisher {
 public:
  StatePublisher(walker_control::JointTransforms joints, double frequency_hz)
      : joints_(std::move(joints)),
        interval_ns_(static_cast<std::int64_t>(std::llround(1e9 / frequency_hz))) {}

  void publishFixed() {
    std::vector<geometry_msgs::TransformStamped> fixed;
    const ros::Time now = ros::Time::now();
    for (const auto& t : joints_.fixedTransforms()) fixed.push_back(toMessage(t, now));
    static_broadcaster_.sendTransform(fixed);
  }

  bool onJointState(const ros::MessageEvent<sensor_msgs::JointState const>& event) {
    const sensor_msgs::JointState& msg = *event.getConstMessage();
    if (msg.name.size() != msg.position.size()) {
      ROS_WARN_THROTTLE(5.0,
                        "walker_state_publisher: a JointState from %s has %zu names and %zu "
                        "positions: not used",
                        event.getPublisherName().c_str(), msg.name.size(), msg.position.size());
      return false;
    }
    const std::int64_t stamp_ns = walker_ros_utils::toNanoseconds(msg.header.stamp);
    std::lock_guard<std::mutex> lock(mutex_);
    // Throttled on the states' own time; a stamp that goes back (a reset clock) starts again.
    if (published_ && stamp_ns >= last_ns_ && stamp_ns < last_ns_ + interval_ns_) return true;
    std::map<std::string, double> positions;
    for (std::size_t i = 0; i < msg.name.size(); ++i) positions[msg.name[i]] = msg.position[i];
    std::vector<geometry_msgs::TransformStamped> moving;
    for (const auto& t : joints_.movingTransforms(positions))
      moving.push_back(toMessage(t, msg.header.stamp));
    broadcaster_.sendTransform(moving);
    last_ns_ = stamp_ns;
    published_ = true;
    return true;
  }

 private:
  walker_control::JointTransforms joints_;
  const std::int64_t interval_ns_;
  std::mutex mutex_;
  std::int64_t last_ns_ = 0;
  bool published_ = false;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "walker_state_publisher");
  ros::NodeHandle nh, pnh("~");
  walker_ros_utils::ParamChecker p(pnh);
  const double frequency_hz =
      p.number("publish_frequency", 50.0, 0.0, 1000.0, "Hz", walker_ros_utils::ParamChecker::kOpen);
  const std::string sources_text = p.text("state_source", "walker_sim walker_driver");
  const std::string description_param = p.text("robot_description_param", "robot_description");
  const std::vector<std::string> sources =
      walker_ros_utils::readSourceNodes(p, nh, "state_source", sources_text);
  std::string urdf;
  walker_control::JointTransforms joints;
  if (!nh.getParam(description_param, urdf)) {
    p.fail(description_param, "(the robot's URDF) is not set or not a string");
  } else {
    try {
      joints = walker_control::JointTransforms::fromUrdf(urdf);
    } catch (const std::invalid_argument& e) {
      p.fail(description_param, std::string("is not a usable URDF: ") + e.what());
    }
  }
  for (const auto& name : p.unknownParameters())
    ROS_WARN("walker_state_publisher: unknown parameter %s (ignored; typo?)", name.c_str());
  if (!p.ok()) {
    ROS_FATAL("walker_state_publisher: bad parameters, not starting:\n%s", p.errorText().c_str());
    return 1;
  }
  StatePublisher publisher(joints, frequency_hz);
  publisher.publishFixed();
  walker_ros_utils::GuardedSubscriptionOptions options;
  options.topic = "joint_states";
  options.sources = sources;
  options.queue_size = 100;
  walker_ros_utils::GuardedSubscriber<sensor_msgs::JointState> subscriber(
      nh, options, [&publisher](const auto& e) { return publisher.onJointState(e); });
  ROS_INFO("walker_state_publisher: TF of %zu moving and %zu fixed joints from %s at most %.0f Hz",
           joints.movingJointNames().size(), joints.fixedTransforms().size(),
           subscriber.sourcesText().c_str(), frequency_hz);
  ros::spin();
  subscriber.shutdown();
  return 0;
}

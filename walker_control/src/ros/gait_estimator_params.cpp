#include "walker_control/ros/gait_estimator_params.h"

#include "walker_control/ros/joint_state_params.h"

namespace walker_control {
const walker_ros_utils::ParamTable& gaitEstimatorParams() {
  using walker_ros_utils::booleanParam;
  using walker_ros_utils::integerParam;
  using walker_ros_utils::numberParam;
  using walker_ros_utils::textParam;
  constexpr walker_ros_utils::ParamBound kOpen = walker_ros_utils::ParamBound::kOpen;
  using O = GaitEstimatorNodeOptions;
  static const walker_ros_utils::ParamTable table = {
      numberParam("knee_flexed_above", 0.02, 0.0, 0.5, "rad",
                  "a knee this far above its stopper is flexing: the onset whose impact the fit "
                  "locates",
                  kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.detection.flexed_above_rad; }),
      numberParam("hip_resolution", 6.283185307179586e-5, 0.0, 0.1, "rad",
                  "the hip encoder's count (weights the fit)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.detection.hip_resolution_rad; }),
      numberParam("knee_resolution", 1.5707963267948966e-3, 0.0, 0.1, "rad",
                  "the knee encoders' count (weights the fit; half a count: on the stopper)", kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.detection.knee_resolution_rad; }),
      numberParam("fit_window_before", 0.04, 0.0, 0.5, "s",
                  "the fit's samples before a knee's first sample off the stopper", kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.detection.window_before_s; }),
      numberParam("hip_fit_window_after", 0.04, 0.0, 0.5, "s",
                  "the hip's samples after it in the fit", kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.detection.hip_window_after_s; }),
      numberParam("knee_fit_window_after", 0.08, 0.0, 0.5, "s",
                  "the knee's samples after it in the fit (a heel strike is published this much "
                  "after its first flexed sample)",
                  kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.detection.knee_window_after_s; }),
      numberParam("history", 2.0, 0.0, 60.0, "s",
                  "how long the samples of a knee off its stopper are kept (a flexion's onset "
                  "older than this is lost)",
                  kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.history_s; }),
      maxStampAheadParam<O>(),
      jointAngleMarginParam<O>(),
      jointVelocityFactorParam<O>(),
      textParam("state_source", "walker_driver",
                "node names (space/comma-separated, resolved in the node's namespace) whose "
                "joint_states are read, no other publisher is connected; '': every publisher "
                "(unsafe)")
          .to(&O::state_source),
      textParam("command_source", "walker_control",
                "node names (space/comma-separated, resolved in the node's namespace) whose "
                "walker/hip_torque is read (the estimated state's torque), no other publisher is "
                "connected; '': every publisher (unsafe)")
          .to(&O::command_source),
      textParam("odom_frame", "odom",
                "the leg odometry's frame: the estimated state's hip_position_m, the parent of "
                "base_link on /tf")
          .to<O>([](auto& o) -> auto& { return o.logic.odom_frame; }),
      booleanParam("publish_tf", true,
                   "publish odom_frame -> base_link on /tf (false where another node owns "
                   "base_link's parent)")
          .to(&O::publish_tf),
      textParam("imu_topic", "",
                "sensor_msgs/Imu (resolved in the node's namespace) whose orientation (the IMU "
                "mounted as base_link) gives the odometry's pitch instead of eq. (10)'s -hip/2; "
                "'': none")
          .to(&O::imu_topic),
      textParam("imu_source", "",
                "node names (space/comma-separated, resolved in the node's namespace) whose "
                "imu_topic is read, no other publisher is connected; '': every publisher (unsafe)")
          .to(&O::imu_source),
      numberParam("imu_timeout", 0.1, 0.0, 10.0, "s",
                  "the IMU's pitch is used while its last sample is at most this far from the "
                  "joint state's stamp (else eq. (10)'s; at each change the hip stays put)",
                  kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.imu_timeout_s; }),
      numberParam("imu_max_pitch_rate", 10.0, 0.0, 1000.0, "rad/s",
                  "an IMU sample turning faster than this since the last one accepted (plus 1 "
                  "mrad) is rejected (counted)",
                  kOpen)
          .to<O>([](auto& o) -> auto& { return o.logic.estimator.imu_max_pitch_rate_radps; }),
      numberParam("marker_rate", 10.0, 0.0, 1000.0, "Hz (0: no markers)",
                  "(the joint states' time) of walker/markers: the gait view's floor, footprints, "
                  "paths and text from the estimate, in odom_frame")
          .to(&O::marker_rate_hz),
      numberParam("path_sample_period", 0.02, 1e-4, 1.0, "s",
                  "between points of the hip and swing-foot paths")
          .to(&O::path_sample_period_s),
      integerParam("path_points", 1000, 2, 100000, "points kept per path").to(&O::path_points),
      integerParam("footprints", 100, 0, 10000, "footprints kept").to(&O::footprints),
      textParam("robot_description_param", "robot_description",
                "the parameter holding the URDF (the knee stoppers, the joints' limits, the links "
                "from the hip to the feet: the step length)")
          .to(&O::robot_description_param),
  };
  return table;
}

const std::set<std::string>& gaitEstimatorSpecialParams() {
  static const std::set<std::string> none;
  return none;
}
}  // namespace walker_control

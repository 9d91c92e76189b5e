// walker_gait_estimator's parameters (private, checked at start): one table, each row bound to its
// field of GaitEstimatorNodeOptions (walker_ros_utils::readTable); walker_control/README.md
// documents it and config/gait_estimator.yaml holds its defaults (test_gait_estimator_params).
#pragma once

#include <walker_ros_utils/param_table.h>

#include <set>
#include <string>

#include "walker_control/joint_plausibility.h"
#include "walker_control/ros/gait_estimator_logic.h"

namespace walker_control {
struct GaitEstimatorNodeOptions {
  GaitEstimatorLogicOptions logic;  // detection, history, max_stamp_ahead
  std::string state_source;         // node names as given; the nodelet resolves them
  std::string command_source;       // the same, of walker/hip_torque
  PlausibilityMargins margins;      // with the URDF's limits: logic.plausibility
  std::string robot_description_param;
  bool publish_tf = true;
  std::string imu_topic;   // "": no IMU (eq. 10's pitch)
  std::string imu_source;  // node names of imu_topic's publishers
  // walker/markers (the gait view's, from the estimate): Hz of the joint states' time (0: none).
  double marker_rate_hz = 10.0;
  double path_sample_period_s = 0.02;
  int path_points = 1000;
  int footprints = 100;
};

const walker_ros_utils::ParamTable& gaitEstimatorParams();
const std::set<std::string>& gaitEstimatorSpecialParams();  // none
}  // namespace walker_control

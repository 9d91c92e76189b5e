// walker_emulator's options: what its parameters (emulatorParams(), emulator_params.h: names,
// defaults, ranges) give, read and checked by loadEmulatorOptions (emulator_options.cpp).
#pragma once

#include <ros/ros.h>

#include <string>
#include <vector>

#include "walker_emulator/device_logic.h"
#include "walker_emulator/emulated_robot.h"
#include "walker_sim/model_registry.h"
#include "walker_sim/parameters.h"

namespace walker_emulator {

enum class FaultDirection { kBoth, kToHost, kToDevice };

struct EmulatorOptions {
  std::string link;  // symlink to the slave; empty: none
  double state_rate_hz = 0.0;
  int ground_truth_decimation = 1;  // ground truth every this many state ticks
  double tf_rate_hz = 0.0;
  std::string urdf_file;
  std::string robot_description_param;
  // The registry's rows that are not in the URDF (walker_sim/model_registry.h), as read.
  std::vector<walker_sim::ParameterSetting> model;
  bool auto_reset = false;
  double auto_reset_delay_s = 0.0;
  double reset_duration_s = 0.0;  // ~reset and auto_reset: EmulatedRobot::carryBack over this
  // The operator holds the robot in its start pose until the amplifier is enabled and the
  // first TorqueCommand arrives, then lets go (as walker_sim's wait_for_command).
  bool hold_until_enabled = true;
  EmulatedRobotOptions robot;
  DeviceConfig device;
  double state_latency_s = 0.0;
  double command_latency_s = 0.0;
  double corrupt_byte_rate = 0.0;
  double drop_byte_rate = 0.0;
  FaultDirection fault_direction = FaultDirection::kBoth;
  double disconnect_duration_s = 0.0;
  double stall_duration_s = 0.0;
  std::string world_frame;
  std::string base_frame;
};

// Reads and checks every private parameter, and the robot (~urdf_file or the URDF of
// ~robot_description_param) into *w. False: *error has one line per problem.
bool loadEmulatorOptions(ros::NodeHandle& pnh, EmulatorOptions* o, walker_sim::WalkerParameters* w,
                         std::string* error);

}  // namespace walker_emulator

// The walker's joints' limits as its URDF states them (<limit lower upper velocity>), ROS-free and
// law-free: what walker_control::jointLimitsFromUrdf (knee_stoppers.h, walker_control_urdf) reads
// and the joint plausibility check (joint_plausibility.h) holds readings to.
#pragma once

#include <array>

#include "walker_control/joint_names.h"

namespace walker_control {
// Joint order: hip, inner_knee, outer_knee (docs/conventions.md; the driver's arrays).
constexpr int kWalkerJointCount = 3;
static_assert(kWalkerJointNames.size() == kWalkerJointCount, "one name a joint");

// "hip", "inner_knee", "outer_knee"; "?" for another index.
constexpr const char* walkerJointName(int joint) {
  return joint >= 0 && joint < kWalkerJointCount ? kWalkerJointNames[joint] : "?";
}

// A joint's <limit lower upper velocity> (rad, rad, rad/s).
struct JointLimit {
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double velocity_radps = 0.0;
};
using WalkerJointLimits = std::array<JointLimit, kWalkerJointCount>;

}  // namespace walker_control

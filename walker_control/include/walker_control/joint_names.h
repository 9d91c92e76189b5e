// The walker's joints as the URDF names them and /joint_states carries them, in the suite's order
// (docs/conventions.md): the one C++ source of these names (Python: walker_msgs.conventions;
// walker_sim's test conventions_match fails when the two differ).
#pragma once

#include <array>

namespace walker_control {
constexpr const char* kHipJoint = "hip";
constexpr const char* kInnerKneeJoint = "inner_knee";
constexpr const char* kOuterKneeJoint = "outer_knee";
// The order of the simulator's and the driver's /joint_states and of the driver's arrays.
constexpr std::array<const char*, 3> kWalkerJointNames = {kHipJoint, kInnerKneeJoint,
                                                          kOuterKneeJoint};
// The links the gait estimator measures between: the hip axis and the feet (the outer pair's
// left foot: both outer legs move together).
constexpr const char* kBaseLink = "base_link";
constexpr const char* kInnerFootLink = "inner_foot";
constexpr const char* kOuterFootLink = "outer_left_foot";
}  // namespace walker_control

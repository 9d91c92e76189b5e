// Reads the walker's three joint angles (and rates) out of a sensor_msgs/JointState, rejecting
// malformed messages the way robot_state_publisher does: names missing, arrays whose sizes
// differ from the names, non-finite values; and implausible ones: an angle or a rate its joint
// cannot have (walker_control/joint_plausibility.h: the URDF's limits with the margins, the
// driver's check). Shared by the controller and the tests.
#pragma once

#include <sensor_msgs/JointState.h>

#include <array>
#include <string>

#include "walker_control/joint_names.h"
#include "walker_control/joint_plausibility.h"
#include "walker_control/self_excitation_law.h"

namespace walker_control {
enum class JointStateError : int {
  kNone = 0,
  kMissingJoint,     // hip, inner_knee or outer_knee not among the names
  kSizeMismatch,     // position (or a non-empty velocity/effort) not as long as name
  kNonFinite,        // NaN or infinity in a position or velocity of the three joints
  kStampOutOfRange,  // header.stamp outside the window around the receiver's clock (stamp_checks.h)
  kImplausible,      // an angle outside the URDF's range + margin, a rate beyond its limit x factor
  kCount
};
const char* jointStateErrorName(JointStateError error);

struct JointStateReading {
  JointAngles position;
  JointAngles velocity;  // zero when the message has no velocities
  bool has_velocity = false;
};

class JointStateReader {
 public:
  // The default plausibility has no limits: only non-finite values are refused.
  explicit JointStateReader(const JointPlausibility& plausibility = JointPlausibility())
      : plausibility_(plausibility) {}

  // kNone and *reading filled, or the error and a one-line explanation in *detail.
  JointStateError read(const sensor_msgs::JointState& msg, JointStateReading* reading,
                       std::string* detail);

 private:
  bool lookUp(const sensor_msgs::JointState& msg, std::string* detail);

  JointPlausibility plausibility_;

  // Indices of hip, inner_knee, outer_knee in the last message's name array (cached: the
  // names rarely change between messages).
  std::array<int, 3> index_{{-1, -1, -1}};
  std::size_t cached_size_ = 0;
  bool cache_valid_ = false;
};

}  // namespace walker_control

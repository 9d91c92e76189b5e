#include "walker_control/ros/joint_state_reader.h"

#include <cmath>
#include <sstream>

namespace walker_control {
namespace {
const char* const kNames[3] = {kHipJoint, kInnerKneeJoint, kOuterKneeJoint};
}

const char* jointStateErrorName(JointStateError error) {
  switch (error) {
    case JointStateError::kNone:
      return "none";
    case JointStateError::kMissingJoint:
      return "missing joint";
    case JointStateError::kSizeMismatch:
      return "size mismatch";
    case JointStateError::kNonFinite:
      return "non-finite value";
    case JointStateError::kStampOutOfRange:
      return "stamp out of range";
    case JointStateError::kImplausible:
      return "implausible angle or rate";
    case JointStateError::kCount:
      break;
  }
  return "unknown";
}

bool JointStateReader::lookUp(const sensor_msgs::JointState& msg, std::string* detail) {
  bool cached = cache_valid_ && cached_size_ == msg.name.size();
  for (int j = 0; j < 3 && cached; ++j)
    cached = index_[j] >= 0 && static_cast<std::size_t>(index_[j]) < msg.name.size() &&
             msg.name[index_[j]] == kNames[j];
  if (cached) return true;
  for (int j = 0; j < 3; ++j) {
    index_[j] = -1;
    for (std::size_t i = 0; i < msg.name.size(); ++i)
      if (msg.name[i] == kNames[j]) {
        index_[j] = static_cast<int>(i);
        break;
      }
    if (index_[j] < 0) {
      cache_valid_ = false;
      if (detail)
        *detail = std::string("joint '") + kNames[j] + "' is not in the message's " +
                  std::to_string(msg.name.size()) + " names";
      return false;
    }
  }
  cached_size_ = msg.name.size();
  cache_valid_ = true;
  return true;
}

JointStateError JointStateReader::read(const sensor_msgs::JointState& msg,
                                       JointStateReading* reading, std::string* detail) {
  const std::size_t n = msg.name.size();
  if (msg.position.size() != n || (!msg.velocity.empty() && msg.velocity.size() != n) ||
      (!msg.effort.empty() && msg.effort.size() != n)) {
    if (detail) {
      std::ostringstream s;
      s << "sizes differ: " << n << " names, " << msg.position.size() << " positions, "
        << msg.velocity.size() << " velocities, " << msg.effort.size() << " efforts";
      *detail = s.str();
    }
    return JointStateError::kSizeMismatch;
  }
  if (!lookUp(msg, detail)) return JointStateError::kMissingJoint;
  double position[3], velocity[3] = {0.0, 0.0, 0.0};
  const bool has_velocity = !msg.velocity.empty();
  for (int j = 0; j < 3; ++j) {
    position[j] = msg.position[index_[j]];
    if (has_velocity) velocity[j] = msg.velocity[index_[j]];
    if (!std::isfinite(position[j]) || !std::isfinite(velocity[j])) {
      if (detail) {
        std::ostringstream s;
        s << "joint '" << kNames[j] << "' has position " << position[j] << ", velocity "
          << velocity[j];
        *detail = s.str();
      }
      return JointStateError::kNonFinite;
    }
  }
  const std::array<double, 3> angles{{position[0], position[1], position[2]}};
  const std::array<double, 3> rates{{velocity[0], velocity[1], velocity[2]}};
  const PlausibilityFinding implausible =
      plausibility_.check(angles, has_velocity ? &rates : nullptr);
  if (implausible.found()) {
    if (detail) *detail = describe(implausible);
    return JointStateError::kImplausible;
  }
  reading->position = JointAngles{position[0], position[1], position[2]};
  reading->velocity = JointAngles{velocity[0], velocity[1], velocity[2]};
  reading->has_velocity = has_velocity;
  return JointStateError::kNone;
}

}  // namespace walker_control

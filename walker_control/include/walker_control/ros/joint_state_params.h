// The parameter rows every reader of /joint_states has alike (the controller and the gait
// estimator): the stamp window and the plausibility margins, one definition for both tables. The
// options struct O holds them as logic.stamp_window and margins.
#pragma once

#include <walker_ros_utils/param_table.h>

#include "walker_control/joint_plausibility.h"

namespace walker_control {

template <class O>
walker_ros_utils::ParamSpec maxStampAheadParam() {
  return walker_ros_utils::numberParam(
             "max_stamp_ahead", 10.0, 0.0, 3600.0, "s",
             "a joint state stamped further ahead of the clock (or of the source's last state, "
             "when that is later) is rejected (counted)",
             walker_ros_utils::ParamBound::kOpen)
      .template to<O>([](auto& o) -> auto& { return o.logic.stamp_window.max_ahead_s; });
}

template <class O>
walker_ros_utils::ParamSpec jointAngleMarginParam() {
  return walker_ros_utils::numberParam(
             "joint_angle_margin", kDefaultJointAngleMarginRad, 0.0, 0.5, "rad",
             "a joint state with an angle this far outside the URDF's range is rejected (counted)")
      .template to<O>([](auto& o) -> auto& { return o.margins.angle_margin_rad; });
}

template <class O>
walker_ros_utils::ParamSpec jointVelocityFactorParam() {
  return walker_ros_utils::numberParam(
             "joint_velocity_factor", kDefaultJointVelocityFactor, 1.0, 10.0,
             "x the URDF's velocity limit",
             "a joint state with a rate beyond the URDF's limit times this is rejected (counted)")
      .template to<O>([](auto& o) -> auto& { return o.margins.velocity_factor; });
}

}  // namespace walker_control

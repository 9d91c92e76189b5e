// Whether the walker's joint readings are ones its joints can produce, ROS-free (library
// walker_control_law): an angle within the URDF's range widened by a margin, a rate within the
// URDF's velocity limit times a factor, and a change between two samples within what that rate
// allows over their interval (plus the same angle margin: the reading's own tolerance). The one
// check of the driver (walker_driver's DriverCore, every State frame, before the torque path) and
// of the controller (its JointState input); the limits are the URDF's, read by
// walker_control::jointLimitsFromUrdf (walker_control/knee_stoppers.h, walker_control_urdf).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "walker_control/joint_limits.h"

namespace walker_control {

// The defaults of the driver's and the controller's joint_angle_margin and joint_velocity_factor.
// 0.1 rad: calibration error, the stoppers' give and a few counts of quantisation. 1.5: the walk
// uses at most a third of the URDF's limits (uniform model, k = 7: hip 2.6 of 10 rad/s, knee 7.4
// of 20 rad/s; a fall at k = 15: 5.1 and 18.3 rad/s).
constexpr double kDefaultJointAngleMarginRad = 0.1;
constexpr double kDefaultJointVelocityFactor = 1.5;

struct PlausibilityMargins {
  double angle_margin_rad = kDefaultJointAngleMarginRad;  // >= 0, finite
  double velocity_factor = kDefaultJointVelocityFactor;   // >= 1, finite
  // Empty when usable, else one line naming the bad field and its allowed range.
  std::string validate() const;
};

enum class Implausibility : std::uint8_t {
  kNone,
  kAngle,  // outside [lower - margin, upper + margin]
  kRate,   // |rate| beyond velocity x factor
  kStep,   // |change between two samples| beyond velocity x factor x interval + margin
};

// What was implausible: the joint, the value (rad, rad/s, or the change in rad) and the allowed
// interval [lower, upper] (a rate or a step: [-bound, bound]).
struct PlausibilityFinding {
  Implausibility kind = Implausibility::kNone;
  int joint = 0;
  double value = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  double interval_s = 0.0;  // kStep: the time between the two samples
  bool found() const { return kind != Implausibility::kNone; }
};

// One line naming the joint, the value and the bound, e.g. "hip angle -134947 rad is outside
// [-1.6, 1.6] rad (the URDF's range widened by joint_angle_margin)"; "" for none.
std::string describe(const PlausibilityFinding& finding);

class JointPlausibility {
 public:
  // Without limits: every finite value is plausible (a NaN never is).
  JointPlausibility();
  JointPlausibility(const WalkerJointLimits& limits, const PlausibilityMargins& margins);

  bool hasLimits() const { return has_limits_; }
  const WalkerJointLimits& limits() const { return limits_; }
  const PlausibilityMargins& margins() const { return margins_; }

  PlausibilityFinding angle(int joint, double angle_rad) const;
  PlausibilityFinding rate(int joint, double rate_radps) const;
  // The change of a joint's angle between two samples interval_s apart.
  PlausibilityFinding step(int joint, double change_rad, double interval_s) const;
  // Every angle first (hip, inner_knee, outer_knee), then every rate (none when rates is null):
  // the first finding.
  PlausibilityFinding check(const std::array<double, kWalkerJointCount>& angles_rad,
                            const std::array<double, kWalkerJointCount>* rates_radps) const;

  // "hip [-1.5, 1.5] rad, 10 rad/s; inner_knee ...; margin 0.1 rad, velocity x 1.5", or
  // "none (no URDF limits)".
  std::string describeLimits() const;

 private:
  WalkerJointLimits limits_{};
  PlausibilityMargins margins_;
  bool has_limits_ = false;
};

}  // namespace walker_control

#include "walker_control/joint_plausibility.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "walker_control/joint_names.h"

namespace walker_control {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Inside [lower, upper]; false for NaN.
bool inside(double x, double lower, double upper) { return lower <= x && x <= upper; }

PlausibilityFinding finding(Implausibility kind, int joint, double value, double lower,
                            double upper, double interval_s = 0.0) {
  PlausibilityFinding f;
  f.kind = kind;
  f.joint = joint;
  f.value = value;
  f.lower = lower;
  f.upper = upper;
  f.interval_s = interval_s;
  return f;
}
}  // namespace

std::string PlausibilityMargins::validate() const {
  std::ostringstream s;
  if (!(std::isfinite(angle_margin_rad) && angle_margin_rad >= 0.0))
    s << "angle margin = " << angle_margin_rad << " rad: allowed [0, inf)";
  else if (!(std::isfinite(velocity_factor) && velocity_factor >= 1.0))
    s << "velocity factor = " << velocity_factor << ": allowed [1, inf)";
  return s.str();
}

std::string describe(const PlausibilityFinding& f) {
  std::ostringstream s;
  s.precision(6);
  const char* name = walkerJointName(f.joint);
  switch (f.kind) {
    case Implausibility::kNone:
      return "";
    case Implausibility::kAngle:
      s << name << " angle " << f.value << " rad is outside [" << f.lower << ", " << f.upper
        << "] rad (the URDF's range widened by joint_angle_margin)";
      break;
    case Implausibility::kRate:
      s << name << " rate " << f.value << " rad/s is beyond +-" << f.upper
        << " rad/s (the URDF's velocity limit x joint_velocity_factor)";
      break;
    case Implausibility::kStep:
      s << name << " moved " << f.value << " rad in " << f.interval_s * 1e3 << " ms, beyond +-"
        << f.upper << " rad (its velocity limit x joint_velocity_factor over the interval, "
        << "+ joint_angle_margin)";
      break;
  }
  return s.str();
}

JointPlausibility::JointPlausibility() {
  for (JointLimit& l : limits_) l = JointLimit{-kInf, kInf, kInf};
}

JointPlausibility::JointPlausibility(const WalkerJointLimits& limits,
                                     const PlausibilityMargins& margins)
    : limits_(limits), margins_(margins), has_limits_(true) {}

PlausibilityFinding JointPlausibility::angle(int joint, double angle_rad) const {
  const JointLimit& l = limits_[joint];
  const double lower = l.lower_rad - margins_.angle_margin_rad;
  const double upper = l.upper_rad + margins_.angle_margin_rad;
  if (inside(angle_rad, lower, upper)) return {};
  return finding(Implausibility::kAngle, joint, angle_rad, lower, upper);
}

PlausibilityFinding JointPlausibility::rate(int joint, double rate_radps) const {
  const double bound = limits_[joint].velocity_radps * margins_.velocity_factor;
  if (inside(rate_radps, -bound, bound)) return {};
  return finding(Implausibility::kRate, joint, rate_radps, -bound, bound);
}

PlausibilityFinding JointPlausibility::step(int joint, double change_rad, double interval_s) const {
  const double bound = limits_[joint].velocity_radps * margins_.velocity_factor * interval_s +
                       margins_.angle_margin_rad;
  if (inside(change_rad, -bound, bound)) return {};
  return finding(Implausibility::kStep, joint, change_rad, -bound, bound, interval_s);
}

PlausibilityFinding JointPlausibility::check(
    const std::array<double, kWalkerJointCount>& angles_rad,
    const std::array<double, kWalkerJointCount>* rates_radps) const {
  for (int j = 0; j < kWalkerJointCount; ++j) {
    const PlausibilityFinding f = angle(j, angles_rad[j]);
    if (f.found()) return f;
  }
  if (rates_radps == nullptr) return {};
  for (int j = 0; j < kWalkerJointCount; ++j) {
    const PlausibilityFinding f = rate(j, (*rates_radps)[j]);
    if (f.found()) return f;
  }
  return {};
}

std::string JointPlausibility::describeLimits() const {
  if (!has_limits_) return "none (no URDF limits)";
  std::ostringstream s;
  s.precision(6);
  for (int j = 0; j < kWalkerJointCount; ++j) {
    const JointLimit& l = limits_[j];
    s << walkerJointName(j) << " [" << l.lower_rad << ", " << l.upper_rad << "] rad, "
      << l.velocity_radps << " rad/s; ";
  }
  s << "margin " << margins_.angle_margin_rad << " rad, velocity x " << margins_.velocity_factor;
  return s.str();
}

}  // namespace walker_control

#include "walker_sim/parameters.h"

#include <cmath>
#include <sstream>

namespace walker_sim {
const char* legName(Leg leg) { return leg == Leg::kInner ? "inner" : "outer"; }

SegmentParameters uniformBar(double mass_kg, double length_m) {
  SegmentParameters bar;
  bar.mass_kg = mass_kg;
  bar.length_m = length_m;
  bar.com_m = 0.5 * length_m;
  bar.inertia_kgm2 = mass_kg * length_m * length_m / 12.0;
  return bar;
}

double lockedLegInertiaAboutCentre(const LegParameters& leg) {
  // From the foot: the shank's centre a u_s, the knee l_s u_s, the thigh's centre l_s u_s + b u_t,
  // with u_s . u_t = cos(phi_off).
  const double cos_off = std::cos(leg.knee_offset_rad);
  const auto norm2 = [cos_off](double x, double y) {
    return x * x + y * y + 2.0 * x * y * cos_off;
  };
  const SegmentParameters &s = leg.shank, &t = leg.thigh;
  const double a = s.length_m - s.com_m, b = t.length_m - t.com_m;
  const double about_foot =
      s.inertia_kgm2 + t.inertia_kgm2 + s.mass_kg * a * a + t.mass_kg * norm2(s.length_m, b);
  const double first_moment2 = norm2(s.mass_kg * a + t.mass_kg * s.length_m, t.mass_kg * b);
  return about_foot - first_moment2 / leg.mass_kg();
}

WalkerParameters WalkerParameters::paperUniform() {
  WalkerParameters p;
  for (auto& leg : p.legs) {
    leg.thigh = uniformBar(2.0, 0.4);
    leg.shank = uniformBar(2.0, 0.4);
    leg.knee_damping_nms = 0.15;
    leg.knee_offset_rad = 0.0;
  }
  return p;
}

std::string outOfRange(double value, const Range& range, const std::string& unit) {
  std::ostringstream text;
  text << value << " " << unit << " is out of range: allowed [" << range.min << ", " << range.max
       << "] " << unit;
  return text.str();
}

namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }

void checkSegment(const SegmentParameters& s, const std::string& name, std::ostringstream& error) {
  if (!error.str().empty()) return;
  if (!kLinkMassRange_kg.contains(s.mass_kg))
    error << name << ".mass_kg = " << outOfRange(s.mass_kg, kLinkMassRange_kg, "kg");
  else if (!kLinkLengthRange_m.contains(s.length_m))
    error << name << ".length_m = " << outOfRange(s.length_m, kLinkLengthRange_m, "m");
  else if (!std::isfinite(s.com_m) || s.com_m < 0.0 || s.com_m > s.length_m)
    error << name << ".com_m must be in [0, " << s.length_m << "], got " << s.com_m;
  else if (!kLinkInertiaRange_kgm2.contains(s.inertia_kgm2))
    error << name
          << ".inertia_kgm2 = " << outOfRange(s.inertia_kgm2, kLinkInertiaRange_kgm2, "kg m^2");
}
}  // namespace

std::string validate(const WalkerParameters& p) {
  std::ostringstream error;
  for (Leg leg : {Leg::kInner, Leg::kOuter}) {
    const LegParameters& l = p.leg(leg);
    const std::string name = std::string(legName(leg)) + "_leg";
    checkSegment(l.thigh, name + ".thigh", error);
    checkSegment(l.shank, name + ".shank", error);
    if (!error.str().empty()) break;
    if (!kKneeOffsetRange_rad.contains(l.knee_offset_rad))
      error << name
            << ".knee_offset_rad = " << outOfRange(l.knee_offset_rad, kKneeOffsetRange_rad, "rad");
    else if (!std::isfinite(l.knee_damping_nms) || l.knee_damping_nms < 0.0)
      error << name << ".knee_damping_nms must be >= 0, got " << l.knee_damping_nms;
    if (!error.str().empty()) break;
  }
  if (!error.str().empty()) return error.str();
  if (!std::isfinite(p.hip_damping_nms) || p.hip_damping_nms < 0.0)
    error << "hip_damping_nms must be >= 0, got " << p.hip_damping_nms;
  else if (!std::isfinite(p.hip_friction_nm) || p.hip_friction_nm < 0.0)
    error << "hip_friction_nm must be >= 0, got " << p.hip_friction_nm;
  else if (!positive(p.hip_friction_rate_scale_radps))
    error << "hip_friction_rate_scale_radps must be > 0, got " << p.hip_friction_rate_scale_radps;
  else if (!std::isfinite(p.rotor_inertia_kgm2) || p.rotor_inertia_kgm2 < 0.0)
    error << "rotor_inertia_kgm2 must be >= 0, got " << p.rotor_inertia_kgm2;
  else if (!positive(p.hip_gear_ratio) || p.hip_gear_ratio > 1000.0)
    error << "hip_gear_ratio must be in (0, 1000], got " << p.hip_gear_ratio;
  else if (!std::isfinite(p.slope_rad) || std::abs(p.slope_rad) > 0.3)
    error << "slope_rad must be in [-0.3, 0.3], got " << p.slope_rad;
  else if (!std::isfinite(p.heel_strike_velocity_factor) || p.heel_strike_velocity_factor <= 0.0 ||
           p.heel_strike_velocity_factor > 1.0)
    error << "heel_strike_velocity_factor must be in (0, 1], got " << p.heel_strike_velocity_factor;
  else if (!positive(p.gravity_mps2))
    error << "gravity_mps2 must be > 0, got " << p.gravity_mps2;
  else if (!std::isfinite(p.support_leg_inertia_kgm2) || p.support_leg_inertia_kgm2 < 0.0 ||
           p.support_leg_inertia_kgm2 > 100.0)
    error << "support_leg_inertia_kgm2 must be in [0, 100] (0: from the links), got "
          << p.support_leg_inertia_kgm2;
  return error.str();
}

}  // namespace walker_sim

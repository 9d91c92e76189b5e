// Physical parameters of the planar kneed biped. Units SI; angles in rad.
// Conventions (angles, signs, which offset is measured from where): docs/conventions.md.
#pragma once

#include <array>
#include <string>

namespace walker_sim {
enum class Leg : int {
  kInner = 0,
  kOuter = 1,  // the outer pair, summed into one planar leg
};

inline Leg otherLeg(Leg leg) { return leg == Leg::kInner ? Leg::kOuter : Leg::kInner; }
inline int index(Leg leg) { return static_cast<int>(leg); }
const char* legName(Leg leg);

struct SegmentParameters {
  double mass_kg = 0.0;
  double length_m = 0.0;
  double com_m = 0.0;         // centre of mass on the segment axis, from its proximal joint
  double inertia_kgm2 = 0.0;  // pitch inertia about the centre of mass
};

struct LegParameters {
  SegmentParameters thigh;        // proximal joint: the hip
  SegmentParameters shank;        // proximal joint: the knee; its distal end is the point foot
  double knee_offset_rad = 0.0;   // phi_off: the locked knee is this far past straight
  double knee_damping_nms = 0.0;  // viscous, on the relative knee rate (gamma3)

  double length_m() const { return thigh.length_m + shank.length_m; }
  double mass_kg() const { return thigh.mass_kg + shank.mass_kg; }
};

struct WalkerParameters {
  std::array<LegParameters, 2> legs;  // indexed by Leg
  double hip_damping_nms = 0.0;       // viscous, on the relative hip rate
  // Coulomb friction of the hip's gear train, regularized: -F tanh(rate / scale) on the relative
  // hip rate (docs/model.md: the scale keeps the equations smooth for the adaptive integrator).
  double hip_friction_nm = 0.0;
  double hip_friction_rate_scale_radps = 0.01;
  // The hip motor's rotor, seen through its gear: kinetic energy 1/2 n^2 J_r (relative hip rate)^2.
  double rotor_inertia_kgm2 = 0.0;  // J_r, the rotor's own (the motor's data sheet)
  double hip_gear_ratio = 10.0;     // n: rotor turns per hip turn (the robot's 1:10)
  double slope_rad = 0.0;           // floor inclination; > 0 descends in the walking direction
  double heel_strike_velocity_factor = 1.0;  // Section 5.3's 0.94; 1 = the analytical model
  double gravity_mps2 = 9.81;
  // The stance leg's pitch inertia about its own centre of mass (Table 1's I1 prints 0.21); 0: from
  // its thigh and shank (0.2133 for Table 1's bars). Set, it holds only while a leg is the stance
  // leg: the swing leg keeps its links' inertias (docs/model.md).
  double support_leg_inertia_kgm2 = 0.0;

  double reflectedRotorInertia() const {
    return hip_gear_ratio * hip_gear_ratio * rotor_inertia_kgm2;
  }
  const LegParameters& leg(Leg which) const { return legs[index(which)]; }
  LegParameters& leg(Leg which) { return legs[index(which)]; }

  // Table 1: two uniform 0.4 m, 2 kg bars per leg, gamma3 = 0.15, no knee offset.
  static WalkerParameters paperUniform();
};

// A closed interval [min, max], in the unit its name carries.
struct Range {
  double min, max;
  bool contains(double x) const { return x >= min && x <= max; }  // false for NaN
};

// The plausible physical ranges of the walker's numbers (docs/model.md, "Parameter ranges"), in
// one place: validate() checks them, and the URDF loader checks them link by link and joint by
// joint. They are wide on purpose: they refuse typos and hostile values (a mass of 1e300 or
// 1e-300, a thigh of 1e200 m), not unusual walkers (the paper's legs are 0.8 m and 4-5.6 kg; the
// analysis's sweeps and fits stay well inside). A link's centre of mass must lie on the link,
// [0, its length] from its proximal joint.
inline constexpr Range kLinkMassRange_kg{1e-3, 1e3};
// Down to 0.1 mm: walker_analysis's --shank-length-ratio 0.001 of a 0.8 m leg is 0.8 mm.
inline constexpr Range kLinkLengthRange_m{1e-4, 10.0};
// The pitch inertia about the centre of mass (1 g on 0.1 mm: 8e-13 as a uniform bar; 1000 kg on
// 10 m: 8e3, 1e5 as m l^2); a URDF's inertia entries are bounded by the maximum in magnitude.
inline constexpr Range kLinkInertiaRange_kgm2{1e-13, 1e5};
// The knee stopper phi_off either way: +-20 deg (the robot's is 2 deg). walker_control's stopper
// reader allows the same (kMaxKneeStopperOffset_rad, tied to this in urdf_loader.cpp).
inline constexpr Range kKneeOffsetRange_rad{-0.3490658503988659, 0.3490658503988659};

// "<value> <unit> is out of range: allowed [min, max] <unit>" (the caller names the quantity).
std::string outOfRange(double value, const Range& range, const std::string& unit);

// Empty when valid, else a message naming the first bad field and its allowed range.
std::string validate(const WalkerParameters& parameters);

// A uniform bar: centre of mass at mid-length, inertia m*l^2/12.
SegmentParameters uniformBar(double mass_kg, double length_m);

// The leg's pitch inertia about its own centre of mass with its knee locked at the stopper (the
// stance leg's I1 built from its thigh and shank).
double lockedLegInertiaAboutCentre(const LegParameters& leg);

}  // namespace walker_sim

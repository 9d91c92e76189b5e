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

// Empty when valid, else a message naming the first bad field and its allowed range.
std::string validate(const WalkerParameters& parameters);

// A uniform bar: centre of mass at mid-length, inertia m*l^2/12.
SegmentParameters uniformBar(double mass_kg, double length_m);

// The leg's pitch inertia about its own centre of mass with its knee locked at the stopper (the
// stance leg's I1 built from its thigh and shank).
double lockedLegInertiaAboutCentre(const LegParameters& leg);

}  // namespace walker_sim

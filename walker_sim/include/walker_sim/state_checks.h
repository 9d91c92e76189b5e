// The states the model can integrate. A reset to a state outside them (non-finite, rates or
// an energy far beyond any gait) is refused with the reason, and the simulation node checks
// every state it integrated before publishing it: one that leaves these limits ends the walk
// as a fall, never a NaN on /joint_states.
#pragma once

#include <string>

#include "walker_sim/hybrid_state.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
struct StateLimits {
  // Each angle (rad): the walker's angles stay within a few tenths of a radian of zero
  // (theta1 near pi: the stance thigh + pi); this only refuses numbers that mean nothing.
  double max_abs_angle_rad = 10.0;
  // Each rate (rad/s): a gait's are below about 5 rad/s (the knee-strike theta3' of the
  // uniform model at k = 6 is -2.7 rad/s).
  double max_abs_rate_radps = 50.0;
  // Kinetic energy at most this many times m g L (total mass, the longer leg): a gait's is
  // about a tenth of it.
  double max_kinetic_energy_factor = 10.0;
};

// True when every entry is finite.
bool isFinite(const HybridState& s);

// Empty when the model can integrate s, else why not (naming the entry and the limit).
std::string whyNotIntegrable(const WalkerModel& model, const HybridState& s,
                             const StateLimits& limits = StateLimits());

}  // namespace walker_sim

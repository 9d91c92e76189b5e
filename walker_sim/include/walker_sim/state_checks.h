// The states the model can integrate. A reset to a state outside them (non-finite, rates or
// an energy far beyond any gait) is refused with the reason, and the Simulator checks every state
// it accepts (IntegrabilityCheck): one that leaves these limits stops the walker with
// kIntegrationFailed, which the simulation node ends as a fall, never a NaN on /joint_states.
#pragma once

#include <cmath>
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

// whyNotIntegrable's verdict without its text, cheap enough for every step of the Simulator: the
// kinetic energy is bounded first by 1/2 tr(M) |omega|^2 (the absolute angles leave the mass
// matrix's diagonal constant, and a positive semidefinite matrix's largest eigenvalue is at most
// its trace), and computed only when that bound passes the limit.
class IntegrabilityCheck {
 public:
  explicit IntegrabilityCheck(const WalkerModel& model, const StateLimits& limits = StateLimits());
  bool integrable(const HybridState& s) const {
    // Written out so that a NaN fails every comparison (and the check inlines into the step).
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(s.theta_rad[i]) <= limits_.max_abs_angle_rad &&
            std::abs(s.omega_radps[i]) <= limits_.max_abs_rate_radps))
        return false;
    if (!(std::isfinite(s.time_s) && std::isfinite(s.stance_foot_m))) return false;
    if (0.5 * trace_bound_kgm2_ * s.omega_radps.squaredNorm() <= kinetic_limit_j_) return true;
    return exactEnergyWithin(s);
  }

 private:
  bool exactEnergyWithin(const HybridState& s) const;

  const WalkerModel* model_;
  StateLimits limits_;
  double kinetic_limit_j_;
  double trace_bound_kgm2_;
};

}  // namespace walker_sim

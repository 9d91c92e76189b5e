#include "walker_sim/state_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace walker_sim {
namespace {
constexpr double kGravity_mps2 = 9.81;

double kineticLimitJ(const WalkerModel& model, const StateLimits& limits) {
  const WalkerParameters& p = model.parameters();
  const double leg = std::max(p.leg(Leg::kInner).length_m(), p.leg(Leg::kOuter).length_m());
  return limits.max_kinetic_energy_factor * model.totalMass() * kGravity_mps2 * leg;
}

bool withinEnergy(const WalkerModel& model, const HybridState& s, const StateLimits& limits) {
  return model.kineticEnergy(s.stance, s.theta_rad, s.omega_radps) <= kineticLimitJ(model, limits);
}
}  // namespace

bool isFinite(const HybridState& s) {
  return s.theta_rad.allFinite() && s.omega_radps.allFinite() && std::isfinite(s.time_s) &&
         std::isfinite(s.stance_foot_m);
}

std::string whyNotIntegrable(const WalkerModel& model, const HybridState& s,
                             const StateLimits& limits) {
  // The simulation node calls this every tick: the text (a stream) only for a refusal.
  if (isFinite(s) && s.theta_rad.cwiseAbs().maxCoeff() <= limits.max_abs_angle_rad &&
      s.omega_radps.cwiseAbs().maxCoeff() <= limits.max_abs_rate_radps &&
      withinEnergy(model, s, limits))
    return std::string();
  std::ostringstream why;
  if (!isFinite(s)) {
    why << "the state has non-finite entries: theta = [" << s.theta_rad.transpose()
        << "] rad, omega = [" << s.omega_radps.transpose() << "] rad/s";
    return why.str();
  }
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(s.theta_rad[i]) <= limits.max_abs_angle_rad)) {
      why << "theta_rad[" << i << "] = " << s.theta_rad[i]
          << " is out of range: allowed |theta| <= " << limits.max_abs_angle_rad << " rad";
      return why.str();
    }
    if (!(std::abs(s.omega_radps[i]) <= limits.max_abs_rate_radps)) {
      why << "omega_radps[" << i << "] = " << s.omega_radps[i]
          << " is out of range: allowed |omega| <= " << limits.max_abs_rate_radps
          << " rad/s (a gait's rates are below about 5 rad/s)";
      return why.str();
    }
  }
  const double kinetic_j = model.kineticEnergy(s.stance, s.theta_rad, s.omega_radps);
  why << "kinetic energy " << kinetic_j << " J is beyond any gait: allowed at most "
      << limits.max_kinetic_energy_factor << " m g L = " << kineticLimitJ(model, limits) << " J";
  return why.str();
}

IntegrabilityCheck::IntegrabilityCheck(const WalkerModel& model, const StateLimits& limits)
    : model_(&model), limits_(limits), kinetic_limit_j_(kineticLimitJ(model, limits)) {
  trace_bound_kgm2_ = 0.0;
  for (Leg stance : {Leg::kInner, Leg::kOuter})
    trace_bound_kgm2_ =
        std::max(trace_bound_kgm2_, model.massMatrix(stance, Vector3::Zero()).trace());
}

bool IntegrabilityCheck::exactEnergyWithin(const HybridState& s) const {
  return withinEnergy(*model_, s, limits_);
}

}  // namespace walker_sim

// Shared fixtures of the core's tests.
#pragma once

#include <walker_sim/closed_loop.h>
#include <walker_sim/constants.h>
#include <walker_sim/events.h>
#include <walker_sim/simulator.h>
#include <walker_sim/urdf_loader.h>

#include <cmath>
#include <random>
#include <string>

namespace walker_sim::test {
inline std::string urdfPath(const std::string& name) {
  return std::string(WALKER_URDF_DIR) + "/" + name;
}

inline WalkerParameters robotParameters() {
  return loadWalkerFromUrdfFile(urdfPath("walker.urdf"));
}
inline WalkerParameters uniformParameters() {
  return loadWalkerFromUrdfFile(urdfPath("walker_uniform.urdf"));
}

inline WalkerParameters conservative(WalkerParameters p) {
  for (auto& leg : p.legs) leg.knee_damping_nms = 0.0;
  p.hip_damping_nms = 0.0;
  return p;
}

inline double totalEnergy(const WalkerModel& model, const HybridState& s) {
  return model.kineticEnergy(s.stance, s.theta_rad, s.omega_radps) +
         model.potentialEnergy(s.stance, s.theta_rad) + model.footPotentialEnergy(s.stance_foot_m);
}

inline walker_control::SelfExcitationConfig lawConfig(double k) {
  walker_control::SelfExcitationConfig config;
  config.gain_nm_per_rad = k;
  config.theta3_source = walker_control::Theta3Source::kGroundTruth;
  return config;
}

}  // namespace walker_sim::test

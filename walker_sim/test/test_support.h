// Shared fixtures of the core's tests.
#pragma once

#include <walker_sim/simulator.h>
#include <walker_sim/urdf_loader.h>

#include <cmath>
#include <random>
#include <string>

namespace walker_sim::test {
constexpr double kPi = 3.14159265358979323846;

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

// Moves theta2 (and theta3 with it, keeping the knee) until the swing foot touches the floor.
inline Vector3 footOnFloor(const WalkerModel& model, Leg stance, Vector3 theta) {
  for (int i = 0; i < 50; ++i) {
    const double h = model.swingTipPosition(stance, theta).y();
    if (std::abs(h) < 1e-15) break;
    Vector3 shifted = theta;
    shifted[1] += 1e-7;
    shifted[2] += 1e-7;
    const double slope = (model.swingTipPosition(stance, shifted).y() - h) / 1e-7;
    theta[1] -= h / slope;
    theta[2] -= h / slope;
  }
  return theta;
}

}  // namespace walker_sim::test

// Section 2 of the paper: the two-link swing leg with a fixed hip, driven by T2 = -k*theta3
// (eq. 1), with a viscous knee damper gamma3 and optionally a plastic knee stopper
// (theta3 >= theta2). This is a different system from the walker: its own small model, its own
// (exactly derived) equations, integrated with the Dormand-Prince integrator of integrator.h.
//
// Angles are absolute from the downward vertical (the paper's convention); theta2 is the upper
// link (thigh), theta3 the lower (shank). The knee's relative angle is beta = theta3 - theta2.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <vector>

#include "walker_sim/parameters.h"

namespace walker_sim {
namespace analysis {
struct SwingLegParameters {
  SegmentParameters thigh = uniformBar(2.0, 0.4);  // link 2, from the hip
  SegmentParameters shank = uniformBar(2.0, 0.4);  // link 3, from the knee
  double knee_damping_nms = 0.15;                  // gamma3
  double gravity_mps2 = 9.81;

  // The paper's case: two uniform 0.4 m, 2 kg links, gamma3 = 0.15.
  static SwingLegParameters paper() { return SwingLegParameters(); }
  // One leg of the walker model, hung from a fixed hip.
  static SwingLegParameters fromLeg(const LegParameters& leg, double gravity_mps2);
};

// The linearized model of eq. (3): M q'' + C q' + K(k) q = 0, and what Section 2 derives from it.
struct SwingLinearAnalysis {
  // Both critical gains, from the Routh-Hurwitz boundary of the characteristic polynomial
  // (closed form), and the frequencies there (lambda = i*omega).
  double k_critical_positive = 0.0;
  double k_critical_negative = 0.0;
  double frequency_hz_positive = 0.0;
  double frequency_hz_negative = 0.0;
  // Without damping: flutter (a complex pair leaves the imaginary axis) for low < k < high;
  // above high the system diverges statically (a real positive root).
  double undamped_flutter_low = 0.0;
  double undamped_flutter_high = 0.0;
  // Theta2/Theta3 of the mode that loses stability, at each critical gain.
  std::complex<double> mode_ratio_positive;
  std::complex<double> mode_ratio_negative;
};

struct SwingSample {
  double time_s;
  double theta2_rad, theta3_rad;
  double omega2_radps, omega3_radps;
  double torque_nm;  // T2 on the thigh
  bool knee_locked;
};

struct SwingSimOptions {
  double gain_nm_per_rad = 6.0;
  bool stopper = false;
  double theta2_rad = 0.01, theta3_rad = 0.01;
  double omega2_radps = 0.0, omega3_radps = 0.0;
  double duration_s = 10.0;
  double sample_period_s = 0.005;
  double tolerance = 1e-10;
};

struct SwingSimulation {
  std::vector<SwingSample> samples;
  int knee_strikes = 0;
  int knee_releases = 0;
  double energy_lost_at_knee_j = 0.0;
};

// Amplitudes and phase over whole periods of a time history inside [t_from, t_to] (the last
// max_cycles of them; 0: all): the fundamental's amplitude of each angle (one Fourier coefficient
// at the measured period) and the phase by which theta3 lags theta2.
struct SwingOscillation {
  bool valid = false;
  double period_s = 0.0;
  double amplitude2_rad = 0.0;
  double amplitude3_rad = 0.0;
  double peak2_rad = 0.0;  // max |theta| over the window
  double peak3_rad = 0.0;
  double lag3_deg = 0.0;          // phase of theta3 behind theta2
  double growth_per_cycle = 0.0;  // ratio of successive theta3 peaks (1: steady)
};

class SwingLegModel {
 public:
  explicit SwingLegModel(const SwingLegParameters& parameters);

  const SwingLegParameters& parameters() const { return p_; }

  // Linearized matrices about theta2 = theta3 = 0 (eq. 3, with k22 = m3*a3*g: model-notes).
  Eigen::Matrix2d massMatrix() const;
  Eigen::Matrix2d dampingMatrix() const;
  Eigen::Matrix2d stiffnessMatrix(double gain) const;
  // A0..A4 of eq. (5): det(M lambda^2 + C lambda + K) = sum A_i lambda^(4-i).
  std::array<double, 5> characteristicPolynomial(double gain) const;
  // Eigenvalues of the linearized first-order system (numerically, from the 4x4 state matrix).
  std::array<std::complex<double>, 4> eigenvalues(double gain, double damping) const;
  // Largest real part of those eigenvalues.
  double growthRate(double gain, double damping) const;
  SwingLinearAnalysis analyseLinear() const;
  // Theta2/Theta3 of the mode with eigenvalue lambda at gain k (eq. 4, second row).
  std::complex<double> modeRatio(double gain, std::complex<double> lambda) const;

  // Nonlinear eq. (2), free knee: (theta2'', theta3'').
  Eigen::Vector2d accelerationsFree(const Eigen::Vector2d& theta, const Eigen::Vector2d& omega,
                                    double torque_nm) const;
  // Knee locked (theta2 = theta3 = phi): phi'' of the single link, and the stopper's torque on
  // the shank (>= 0 while the stopper holds it; it releases when this falls through zero).
  double accelerationLocked(double phi) const;
  // Plastic knee strike: the locked leg's rate that keeps its angular momentum about the hip.
  double kneeStrikeRate(const Eigen::Vector2d& omega) const;
  double stopperTorque(double phi, double phi_rate) const;
  double energy(const Eigen::Vector2d& theta, const Eigen::Vector2d& omega) const;

  SwingSimulation simulate(const SwingSimOptions& options) const;

 private:
  SwingLegParameters p_;
  double a11_, a12_, a22_, k11_, k22_;
};

SwingOscillation measureOscillation(const std::vector<SwingSample>& samples, double t_from_s,
                                    double t_to_s, int max_cycles = 0);

}  // namespace analysis
}  // namespace walker_sim

// Equations of motion and impact maps of the planar kneed biped, derived by Lagrange's method
// (derivation: docs/model.md). Four rigid bodies, ordered
//   0 stance shank, 1 stance thigh, 2 swing thigh, 3 swing shank,
// pinned at the stance foot. Body angles phi are the paper's theta mapped through
//   phi = (theta1 - pi - phi_off_stance, theta1 - pi, theta2, theta3).
// With D_kl = sum_c m_c d_ck d_cl (d: the chain coefficients of each centre of mass),
// T = 1/2 sum_kl D_kl cos(phi_k - phi_l) phi_k' phi_l' + 1/2 sum_k I_k phi_k'^2 and
// V = -g sum_k G_k cos(phi_k + slope); every phase is this system with the locked joints removed.
#pragma once

#include <Eigen/Core>

#include "walker_sim/hybrid_state.h"
#include "walker_sim/parameters.h"

namespace walker_sim {
using Vector2 = Eigen::Vector2d;
using Vector4 = Eigen::Vector4d;
using Matrix3 = Eigen::Matrix3d;
using Matrix4 = Eigen::Matrix4d;

// Knee-stopper torques from inverse dynamics, in the sign of the paper's Fig. 7: negative while the
// stopper is loaded (it holds the knee straight), positive where the knee would need to be pulled.
struct KneeTorques {
  double stance_nm = 0.0;
  double swing_nm = 0.0;  // phase 2 only; 0 in phase 1 (the knee is free)
};

struct HeelStrikeResult {
  Vector3 theta_rad;              // new coordinates: the former swing leg stands
  Vector3 omega_radps;            // after the impact (and the heel-strike velocity factor)
  Vector3 omega_conserved_radps;  // before the velocity factor: the momentum-conserving rates
  double step_vector_x_m;         // new stance foot minus old, along the floor (paper's +x)
  double step_vector_y_m;         // and normal to it (0 on a well-located event)
  double lifting_foot_normal_velocity_mps;  // > 0: the foot that leaves the floor really lifts
};

// Sines and cosines of the three coordinates by angle addition from a reference where libm
// evaluated them: an integrator's stages differ from its step's start by small increments.
// Accurate to a few ulp (the series is truncated far below double precision for |increment| <=
// kMaxIncrement_rad); the reference moves whenever an angle strays further.
class SinCosCache {
 public:
  static constexpr double kMaxIncrement_rad = 0.05;
  void evaluate(const Vector3& theta, double s[3], double c[3]);
  // Forget the reference: the next evaluation calls sincos (Simulator::reset, so that a run
  // depends on its start alone, not on the runs before it in the same simulator).
  void clear() { valid_ = false; }

 private:
  Vector3 reference_ = Vector3::Zero();
  double sin_[3] = {0.0, 0.0, 0.0};
  double cos_[3] = {1.0, 1.0, 1.0};
  bool valid_ = false;
};

class WalkerModel {
 public:
  // Throws std::invalid_argument naming the bad parameter.
  explicit WalkerModel(const WalkerParameters& parameters);

  const WalkerParameters& parameters() const { return parameters_; }

  Vector4 bodyAngles(Leg stance, const Vector3& theta) const;

  // Mass matrix in the phase-1 coordinates (theta1, theta2, theta3).
  Matrix3 massMatrix(Leg stance, const Vector3& theta) const;
  // Generalized gravity forces dV/dtheta in phase-1 coordinates.
  Vector3 gravityForces(Leg stance, const Vector3& theta) const;
  // Coriolis and centripetal terms in phase-1 coordinates.
  Vector3 velocityForces(Leg stance, const Vector3& theta, const Vector3& omega) const;

  // theta'' for the phase; in phase 2 the third entry equals the second.
  // hip_torque_nm is the motor torque in the URDF `hip` sense (on the inner leg).
  Vector3 accelerations(Leg stance, Phase phase, const Vector3& theta, const Vector3& omega,
                        double hip_torque_nm) const;

  // Includes the hip rotor's rotorKineticEnergy.
  double kineticEnergy(Leg stance, const Vector3& theta, const Vector3& omega) const;
  double rotorKineticEnergy(const Vector3& omega) const;
  // The rate at which the hip and knee dampers and the hip friction remove energy (>= 0).
  double dissipatedPower(Leg stance, const Vector3& omega) const;
  // The regularized Coulomb torque that opposes a relative hip rate.
  double hipFrictionTorque(double hip_rate_radps) const;
  // Relative to the stance foot; add footPotentialEnergy for the slope's share.
  double potentialEnergy(Leg stance, const Vector3& theta) const;
  double footPotentialEnergy(double stance_foot_m) const;
  double totalMass() const;

  // Points relative to the stance foot, in the floor frame (x along the floor in the paper's
  // sense, y along the floor's normal).
  Vector2 hipPosition(Leg stance, const Vector3& theta) const;
  Vector2 stanceKneePosition(Leg stance, const Vector3& theta) const;
  Vector2 swingKneePosition(Leg stance, const Vector3& theta) const;
  Vector2 swingTipPosition(Leg stance, const Vector3& theta) const;
  Vector2 swingTipVelocity(Leg stance, const Vector3& theta, const Vector3& omega) const;
  Vector2 hipVelocity(Leg stance, const Vector3& theta, const Vector3& omega) const;
  // Centre of mass positions and velocities of the four bodies (for tests and analysis).
  void bodyCentres(Leg stance, const Vector3& theta, const Vector3& omega,
                   Eigen::Matrix<double, 2, 4>* position,
                   Eigen::Matrix<double, 2, 4>* velocity) const;
  // Angular momentum about a point in the floor frame relative to the stance foot, from the
  // bodies' Cartesian motion.
  double angularMomentumAbout(Leg stance, const Vector3& theta, const Vector3& omega,
                              const Vector2& point) const;

  // Swing thigh torque T2 for a hip motor torque, and the converse. The motor drives the inner
  // leg: T2 = +tau when the inner leg swings.
  static constexpr double swingTorque(Leg stance, double hip_torque_nm) {
    return stance == Leg::kOuter ? hip_torque_nm : -hip_torque_nm;
  }
  static constexpr double hipMotorTorque(Leg stance, double swing_torque_nm) {
    return swingTorque(stance, swing_torque_nm);
  }

  KneeTorques kneeTorques(Leg stance, Phase phase, const Vector3& theta, const Vector3& omega,
                          double hip_torque_nm) const;
  struct EventKinematics;
  // accelerations(), kneeTorques() and eventKinematics() from one evaluation of the equations.
  Vector3 accelerations(Leg stance, Phase phase, const Vector3& theta, const Vector3& omega,
                        double hip_torque_nm, KneeTorques* knees,
                        EventKinematics* kinematics = nullptr, SinCosCache* cache = nullptr) const;

  // Knee strike (plastic): the momenta of theta1 and of the locked swing leg are kept.
  Vector3 kneeStrikeRates(Leg stance, const Vector3& theta, const Vector3& omega) const;
  // Heel strike (plastic, no slip): the generalized momenta of the new coordinates about the new
  // contact point are kept; the foot that lifts takes no impulse; the legs swap roles.
  HeelStrikeResult heelStrike(Leg stance, const Vector3& theta, const Vector3& omega) const;

  // Swing-tip position and velocity and hip position from one set of sines and cosines (the
  // simulator's event functions).
  struct EventKinematics {
    Vector2 tip, tip_velocity, hip;
  };
  EventKinematics eventKinematics(Leg stance, const Vector3& theta, const Vector3& omega) const;
  void eventKinematics(Leg stance, const Vector3& omega, const void* trig,
                       EventKinematics* out) const;

  // The absolute shank angle of the swing leg measured from the true vertical.
  double trueTheta3(const Vector3& theta) const { return theta[2] + parameters_.slope_rad; }

 private:
  struct Chain  // the four bodies with one leg standing
  {
    Matrix4 d_com;           // d_com(c, k): centre of body c = sum_k d_com(c,k) u(phi_k)
    Matrix4 inertia_matrix;  // D_kl
    Vector4 gravity_moment;  // G_k
    Vector4 inertia;         // I_k about each centre
    Vector4 mass;
    Vector4 d_hip, d_stance_knee, d_swing_knee, d_tip;
    double stance_offset_rad;
    double swing_offset_rad;
    double swing_knee_damping;
    double sin_stance_offset, cos_stance_offset;
    double stance_knee_coupling_cos, stance_knee_coupling_sin, stance_leg_inertia;
    double swing_thigh_inertia;  // both include the hip rotor's reflected inertia
    double hip_rotor_coupling;
  };
  struct Terms;
  struct Trig  // sines and cosines of the four body angles
  {
    double s[4], c[4];
  };
  Trig trig(const Chain& c, const Vector3& theta, SinCosCache* cache = nullptr) const;

  const Chain& chain(Leg stance) const { return chains_[index(stance)]; }
  void evaluate(const Chain& c, const Trig& trig, const Vector4& phi_rate, double swing_torque,
                Terms* terms) const;
  Vector3 solve(const Terms& terms, Phase phase) const;

  WalkerParameters parameters_;
  double sin_slope_, cos_slope_;
  Chain chains_[2];
};

// The point at d(k) weights: sum_k d_k u(phi_k) with u(phi) = (sin phi, -cos phi).
Vector2 chainPoint(const Vector4& d, const Vector4& phi);

}  // namespace walker_sim

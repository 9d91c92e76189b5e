#include "walker_sim/walker_model.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "walker_sim/constants.h"

namespace walker_sim {
namespace {
Vector2 direction(double phi) { return Vector2(std::sin(phi), -std::cos(phi)); }
Vector2 directionRate(double phi) { return Vector2(std::cos(phi), std::sin(phi)); }
}  // namespace

Vector2 chainPoint(const Vector4& d, const Vector4& phi) {
  Vector2 p = Vector2::Zero();
  for (int k = 0; k < 4; ++k) p += d[k] * direction(phi[k]);
  return p;
}

// The equations reduced to the phase-1 coordinates: the symmetric mass matrix m, the right-hand
// side r = Q - h - dV/dtheta, and the free-body rows 0 and 3 (the shanks') for the knee torques.
struct WalkerModel::Terms {
  double m00, m01, m02, m11, m12, m22;
  double r0, r1, r2;
  double row0[4], row3[4];  // M_phi(0, :) and M_phi(3, :)
  double body_rhs0, body_rhs3;
};

WalkerModel::WalkerModel(const WalkerParameters& parameters)
    : parameters_(parameters),
      sin_slope_(std::sin(parameters.slope_rad)),
      cos_slope_(std::cos(parameters.slope_rad)) {
  const std::string error = validate(parameters_);
  if (!error.empty()) throw std::invalid_argument("walker parameters: " + error);

  for (Leg stance : {Leg::kInner, Leg::kOuter}) {
    const LegParameters& s = parameters_.leg(stance);
    const LegParameters& w = parameters_.leg(otherLeg(stance));
    Chain& c = chains_[index(stance)];
    c.d_com.setZero();
    c.d_com(0, 0) = s.shank.com_m - s.shank.length_m;
    c.d_com(1, 0) = -s.shank.length_m;
    c.d_com(1, 1) = s.thigh.com_m - s.thigh.length_m;
    c.d_hip << -s.shank.length_m, -s.thigh.length_m, 0.0, 0.0;
    c.d_stance_knee << -s.shank.length_m, 0.0, 0.0, 0.0;
    c.d_com.row(2) = c.d_hip.transpose();
    c.d_com(2, 2) = w.thigh.com_m;
    c.d_com.row(3) = c.d_hip.transpose();
    c.d_com(3, 2) = w.thigh.length_m;
    c.d_com(3, 3) = w.shank.com_m;
    c.d_swing_knee = c.d_hip;
    c.d_swing_knee[2] = w.thigh.length_m;
    c.d_tip = c.d_swing_knee;
    c.d_tip[3] = w.shank.length_m;

    c.mass << s.shank.mass_kg, s.thigh.mass_kg, w.thigh.mass_kg, w.shank.mass_kg;
    c.inertia << s.shank.inertia_kgm2, s.thigh.inertia_kgm2, w.thigh.inertia_kgm2,
        w.shank.inertia_kgm2;
    // Table 1's I1 for the stance leg: the difference on its thigh (locked to its shank).
    if (parameters_.support_leg_inertia_kgm2 > 0.0)
      c.inertia[1] += parameters_.support_leg_inertia_kgm2 - lockedLegInertiaAboutCentre(s);
    c.inertia_matrix = c.d_com.transpose() * c.mass.asDiagonal() * c.d_com;
    c.gravity_moment = c.d_com.transpose() * c.mass;
    c.stance_offset_rad = s.knee_offset_rad;
    c.swing_offset_rad = w.knee_offset_rad;
    c.swing_knee_damping = w.knee_damping_nms;
    c.sin_stance_offset = std::sin(s.knee_offset_rad);
    c.cos_stance_offset = std::cos(s.knee_offset_rad);
    // phi0 - phi1 = -phi_off: the locked stance knee's constant coupling.
    c.stance_knee_coupling_cos = c.inertia_matrix(0, 1) * std::cos(s.knee_offset_rad);
    c.stance_knee_coupling_sin = c.inertia_matrix(0, 1) * std::sin(-s.knee_offset_rad);
    // The rotor's 1/2 J (theta2' - theta1')^2: +J on both thighs' diagonal, -J between them.
    const double rotor = parameters_.reflectedRotorInertia();
    c.stance_leg_inertia = c.inertia_matrix(0, 0) + c.inertia[0] +
                           2.0 * c.stance_knee_coupling_cos + c.inertia_matrix(1, 1) +
                           c.inertia[1] + rotor;
    c.swing_thigh_inertia = c.inertia_matrix(2, 2) + c.inertia[2] + rotor;
    c.hip_rotor_coupling = -rotor;
  }
}

Vector4 WalkerModel::bodyAngles(Leg stance, const Vector3& theta) const {
  const double thigh = theta[0] - kPi;
  return Vector4(thigh - chain(stance).stance_offset_rad, thigh, theta[1], theta[2]);
}

namespace {
Vector4 bodyRates(const Vector3& omega) { return Vector4(omega[0], omega[0], omega[1], omega[2]); }
}  // namespace

void SinCosCache::evaluate(const Vector3& theta, double s[3], double c[3]) {
  bool near = valid_;
  for (int i = 0; i < 3 && near; ++i)
    near = std::abs(theta[i] - reference_[i]) <= kMaxIncrement_rad;
  if (!near) {
    for (int i = 0; i < 3; ++i) ::sincos(theta[i], &sin_[i], &cos_[i]);
    reference_ = theta;
    valid_ = true;
    for (int i = 0; i < 3; ++i) {
      s[i] = sin_[i];
      c[i] = cos_[i];
    }
    return;
  }
  for (int i = 0; i < 3; ++i) {
    const double d = theta[i] - reference_[i];
    const double d2 = d * d;
    // Taylor series to d^9 and d^10: the remainder is below 1e-21 for |d| <= 0.05.
    constexpr double s3 = -1.0 / 6.0, s5 = 1.0 / 120.0, s7 = -1.0 / 5040.0, s9 = 1.0 / 362880.0;
    constexpr double c2 = -0.5, c4 = 1.0 / 24.0, c6 = -1.0 / 720.0, c8 = 1.0 / 40320.0,
                     c10 = -1.0 / 3628800.0;
    const double sd = d + d * d2 * (s3 + d2 * (s5 + d2 * (s7 + d2 * s9)));
    const double cd = 1.0 + d2 * (c2 + d2 * (c4 + d2 * (c6 + d2 * (c8 + d2 * c10))));
    s[i] = sin_[i] * cd + cos_[i] * sd;
    c[i] = cos_[i] * cd - sin_[i] * sd;
  }
}

WalkerModel::Trig WalkerModel::trig(const Chain& c, const Vector3& theta,
                                    SinCosCache* cache) const {
  Trig t;
  double sines[3], cosines[3];
  if (cache)
    cache->evaluate(theta, sines, cosines);
  else
    for (int i = 0; i < 3; ++i) ::sincos(theta[i], &sines[i], &cosines[i]);
  // phi1 = theta1 - pi; phi0 = phi1 - stance offset, by a fixed rotation.
  t.s[1] = -sines[0];
  t.c[1] = -cosines[0];
  t.s[0] = t.s[1] * c.cos_stance_offset - t.c[1] * c.sin_stance_offset;
  t.c[0] = t.c[1] * c.cos_stance_offset + t.s[1] * c.sin_stance_offset;
  t.s[2] = sines[1];
  t.c[2] = cosines[1];
  t.s[3] = sines[2];
  t.c[3] = cosines[2];
  return t;
}

void WalkerModel::evaluate(const Chain& c, const Trig& trig, const Vector4& rate,
                           double swing_torque, Terms* t) const {
  const double* s = trig.s;
  const double* co = trig.c;
  const Matrix4& d = c.inertia_matrix;
  // cos and sin of phi_k - phi_l for the pairs that vary (phi0 - phi1 is the fixed knee offset).
  const double c02 = co[0] * co[2] + s[0] * s[2], s02 = s[0] * co[2] - co[0] * s[2];
  const double c03 = co[0] * co[3] + s[0] * s[3], s03 = s[0] * co[3] - co[0] * s[3];
  const double c12 = co[1] * co[2] + s[1] * s[2], s12 = s[1] * co[2] - co[1] * s[2];
  const double c13 = co[1] * co[3] + s[1] * s[3], s13 = s[1] * co[3] - co[1] * s[3];
  const double c23 = co[2] * co[3] + s[2] * s[3], s23 = s[2] * co[3] - co[2] * s[3];
  const double r_stance = rate[1] * rate[1], r2 = rate[2] * rate[2], r3 = rate[3] * rate[3];

  const double m02 = d(0, 2) * c02, m03 = d(0, 3) * c03, m12 = d(1, 2) * c12, m13 = d(1, 3) * c13;
  const double m23 = d(2, 3) * c23;
  t->m00 = c.stance_leg_inertia;
  t->m01 = m02 + m12 + c.hip_rotor_coupling;
  t->m02 = m03 + m13;
  t->m11 = c.swing_thigh_inertia;
  t->m12 = m23;
  t->m22 = d(3, 3) + c.inertia[3];

  // Centripetal terms h_k = sum_l D_kl sin(phi_k - phi_l) phi_l'^2; phi0' = phi1'.
  const double h0 = c.stance_knee_coupling_sin * r_stance + d(0, 2) * s02 * r2 + d(0, 3) * s03 * r3;
  const double h1 =
      -c.stance_knee_coupling_sin * r_stance + d(1, 2) * s12 * r2 + d(1, 3) * s13 * r3;
  const double h2 = -(d(0, 2) * s02 + d(1, 2) * s12) * r_stance + d(2, 3) * s23 * r3;
  const double h3 = -(d(0, 3) * s03 + d(1, 3) * s13) * r_stance - d(2, 3) * s23 * r2;
  const double g = parameters_.gravity_mps2;
  double gravity[4];
  for (int k = 0; k < 4; ++k)
    gravity[k] = g * c.gravity_moment[k] * (s[k] * cos_slope_ + co[k] * sin_slope_);

  const double hip_rate = rate[2] - rate[1];
  double hip = swing_torque - parameters_.hip_damping_nms * hip_rate;
  if (parameters_.hip_friction_nm != 0.0) hip -= hipFrictionTorque(hip_rate);
  const double knee = -c.swing_knee_damping * (rate[3] - rate[2]);
  const double body_rhs0 = -h0 - gravity[0];
  const double body_rhs1 = -h1 - gravity[1] - hip;
  t->r0 = body_rhs0 + body_rhs1;
  t->r1 = -h2 - gravity[2] + hip - knee;
  t->r2 = -h3 - gravity[3] + knee;
  t->body_rhs0 = body_rhs0;
  t->body_rhs3 = t->r2;
  t->row0[0] = d(0, 0) + c.inertia[0];
  t->row0[1] = c.stance_knee_coupling_cos;
  t->row0[2] = m02;
  t->row0[3] = m03;
  t->row3[0] = m03;
  t->row3[1] = m13;
  t->row3[2] = m23;
  t->row3[3] = t->m22;
}

Vector3 WalkerModel::solve(const Terms& t, Phase phase) const {
  if (phase == Phase::kKneeFree) {
    // Symmetric 3x3 by its adjugate.
    const double a00 = t.m11 * t.m22 - t.m12 * t.m12;
    const double a01 = t.m02 * t.m12 - t.m01 * t.m22;
    const double a02 = t.m01 * t.m12 - t.m02 * t.m11;
    const double a11 = t.m00 * t.m22 - t.m02 * t.m02;
    const double a12 = t.m01 * t.m02 - t.m00 * t.m12;
    const double a22 = t.m00 * t.m11 - t.m01 * t.m01;
    const double inv_det = 1.0 / (t.m00 * a00 + t.m01 * a01 + t.m02 * a02);
    return Vector3((a00 * t.r0 + a01 * t.r1 + a02 * t.r2) * inv_det,
                   (a01 * t.r0 + a11 * t.r1 + a12 * t.r2) * inv_det,
                   (a02 * t.r0 + a12 * t.r1 + a22 * t.r2) * inv_det);
  }
  // Phase 2: theta3 moves with theta2.
  const double m00 = t.m00, m01 = t.m01 + t.m02, m11 = t.m11 + 2.0 * t.m12 + t.m22;
  const double r0 = t.r0, r1 = t.r1 + t.r2;
  const double inv_det = 1.0 / (m00 * m11 - m01 * m01);
  const double a0 = (m11 * r0 - m01 * r1) * inv_det;
  const double a1 = (m00 * r1 - m01 * r0) * inv_det;
  return Vector3(a0, a1, a1);
}

Matrix3 WalkerModel::massMatrix(Leg stance, const Vector3& theta) const {
  Terms t;
  const Chain& c = chain(stance);
  evaluate(c, trig(c, theta), Vector4::Zero(), 0.0, &t);
  Matrix3 m;
  m << t.m00, t.m01, t.m02, t.m01, t.m11, t.m12, t.m02, t.m12, t.m22;
  return m;
}

namespace {
Vector3 toCoordinates(const Vector4& body) { return Vector3(body[0] + body[1], body[2], body[3]); }
}  // namespace

Vector3 WalkerModel::gravityForces(Leg stance, const Vector3& theta) const {
  const Chain& c = chain(stance);
  const Vector4 phi = bodyAngles(stance, theta);
  Vector4 dv;
  for (int k = 0; k < 4; ++k)
    dv[k] =
        parameters_.gravity_mps2 * c.gravity_moment[k] * std::sin(phi[k] + parameters_.slope_rad);
  return toCoordinates(dv);
}

Vector3 WalkerModel::velocityForces(Leg stance, const Vector3& theta, const Vector3& omega) const {
  const Chain& c = chain(stance);
  const Vector4 phi = bodyAngles(stance, theta);
  const Vector4 rate = bodyRates(omega);
  Vector4 h = Vector4::Zero();
  for (int k = 0; k < 4; ++k)
    for (int l = 0; l < 4; ++l)
      h[k] += c.inertia_matrix(k, l) * std::sin(phi[k] - phi[l]) * rate[l] * rate[l];
  return toCoordinates(h);
}

Vector3 WalkerModel::accelerations(Leg stance, Phase phase, const Vector3& theta,
                                   const Vector3& omega, double hip_torque_nm) const {
  return accelerations(stance, phase, theta, omega, hip_torque_nm, nullptr);
}

double WalkerModel::kineticEnergy(Leg stance, const Vector3& theta, const Vector3& omega) const {
  return 0.5 * omega.dot(massMatrix(stance, theta) * omega);
}

double WalkerModel::rotorKineticEnergy(const Vector3& omega) const {
  const double hip_rate = omega[1] - omega[0];
  return 0.5 * parameters_.reflectedRotorInertia() * hip_rate * hip_rate;
}

double WalkerModel::hipFrictionTorque(double hip_rate_radps) const {
  return parameters_.hip_friction_nm *
         std::tanh(hip_rate_radps / parameters_.hip_friction_rate_scale_radps);
}

double WalkerModel::dissipatedPower(Leg stance, const Vector3& omega) const {
  const double hip_rate = omega[1] - omega[0], knee_rate = omega[2] - omega[1];
  return parameters_.hip_damping_nms * hip_rate * hip_rate +
         hip_rate * hipFrictionTorque(hip_rate) +
         chain(stance).swing_knee_damping * knee_rate * knee_rate;
}

double WalkerModel::potentialEnergy(Leg stance, const Vector3& theta) const {
  const Chain& c = chain(stance);
  const Vector4 phi = bodyAngles(stance, theta);
  double v = 0.0;
  for (int k = 0; k < 4; ++k)
    v -= parameters_.gravity_mps2 * c.gravity_moment[k] * std::cos(phi[k] + parameters_.slope_rad);
  return v;
}

double WalkerModel::footPotentialEnergy(double stance_foot_m) const {
  // The foot at paper-x = -stance_foot_m on a floor that descends toward -x.
  return -totalMass() * parameters_.gravity_mps2 * std::sin(parameters_.slope_rad) * stance_foot_m;
}

double WalkerModel::totalMass() const { return chain(Leg::kInner).mass.sum(); }

Vector2 WalkerModel::hipPosition(Leg stance, const Vector3& theta) const {
  return chainPoint(chain(stance).d_hip, bodyAngles(stance, theta));
}

Vector2 WalkerModel::stanceKneePosition(Leg stance, const Vector3& theta) const {
  return chainPoint(chain(stance).d_stance_knee, bodyAngles(stance, theta));
}

Vector2 WalkerModel::swingKneePosition(Leg stance, const Vector3& theta) const {
  return chainPoint(chain(stance).d_swing_knee, bodyAngles(stance, theta));
}

Vector2 WalkerModel::swingTipPosition(Leg stance, const Vector3& theta) const {
  return chainPoint(chain(stance).d_tip, bodyAngles(stance, theta));
}

namespace {
Vector2 chainVelocity(const Vector4& d, const Vector4& phi, const Vector4& rate) {
  Vector2 v = Vector2::Zero();
  for (int k = 0; k < 4; ++k) v += d[k] * rate[k] * directionRate(phi[k]);
  return v;
}
}  // namespace

WalkerModel::EventKinematics WalkerModel::eventKinematics(Leg stance, const Vector3& theta,
                                                          const Vector3& omega) const {
  const Trig t = trig(chain(stance), theta);
  EventKinematics k;
  eventKinematics(stance, omega, &t, &k);
  return k;
}

void WalkerModel::eventKinematics(Leg stance, const Vector3& omega, const void* trig_values,
                                  EventKinematics* out) const {
  const Chain& c = chain(stance);
  const Trig& t = *static_cast<const Trig*>(trig_values);
  const Vector4 rate = bodyRates(omega);
  EventKinematics& k = *out;
  k.tip.setZero();
  k.tip_velocity.setZero();
  k.hip.setZero();
  for (int b = 0; b < 4; ++b) {
    k.tip += c.d_tip[b] * Vector2(t.s[b], -t.c[b]);
    k.tip_velocity += c.d_tip[b] * rate[b] * Vector2(t.c[b], t.s[b]);
    k.hip += c.d_hip[b] * Vector2(t.s[b], -t.c[b]);
  }
}

Vector2 WalkerModel::swingTipVelocity(Leg stance, const Vector3& theta,
                                      const Vector3& omega) const {
  return chainVelocity(chain(stance).d_tip, bodyAngles(stance, theta), bodyRates(omega));
}

Vector2 WalkerModel::hipVelocity(Leg stance, const Vector3& theta, const Vector3& omega) const {
  return chainVelocity(chain(stance).d_hip, bodyAngles(stance, theta), bodyRates(omega));
}

void WalkerModel::bodyCentres(Leg stance, const Vector3& theta, const Vector3& omega,
                              Eigen::Matrix<double, 2, 4>* position,
                              Eigen::Matrix<double, 2, 4>* velocity) const {
  const Chain& c = chain(stance);
  const Vector4 phi = bodyAngles(stance, theta);
  const Vector4 rate = bodyRates(omega);
  for (int b = 0; b < 4; ++b) {
    const Vector4 d = c.d_com.row(b).transpose();
    if (position) position->col(b) = chainPoint(d, phi);
    if (velocity) velocity->col(b) = chainVelocity(d, phi, rate);
  }
}

double WalkerModel::angularMomentumAbout(Leg stance, const Vector3& theta, const Vector3& omega,
                                         const Vector2& point) const {
  const Chain& c = chain(stance);
  Eigen::Matrix<double, 2, 4> r, v;
  bodyCentres(stance, theta, omega, &r, &v);
  const Vector4 rate = bodyRates(omega);
  double h = 0.0;
  for (int b = 0; b < 4; ++b) {
    const Vector2 arm = r.col(b) - point;
    h += c.mass[b] * (arm.x() * v(1, b) - arm.y() * v(0, b)) + c.inertia[b] * rate[b];
  }
  return h;
}

KneeTorques WalkerModel::kneeTorques(Leg stance, Phase phase, const Vector3& theta,
                                     const Vector3& omega, double hip_torque_nm) const {
  KneeTorques torques;
  accelerations(stance, phase, theta, omega, hip_torque_nm, &torques);
  return torques;
}

Vector3 WalkerModel::accelerations(Leg stance, Phase phase, const Vector3& theta,
                                   const Vector3& omega, double hip_torque_nm, KneeTorques* knees,
                                   EventKinematics* kinematics, SinCosCache* cache) const {
  Terms t;
  const Chain& c = chain(stance);
  const Trig tr = trig(c, theta, cache);
  evaluate(c, tr, bodyRates(omega), swingTorque(stance, hip_torque_nm), &t);
  if (kinematics) eventKinematics(stance, omega, &tr, kinematics);
  const Vector3 a = solve(t, phase);
  if (knees) {
    // Residual of the free four-body equations: the torque the stopper applies to each shank.
    const double accel[4] = {a[0], a[0], a[1], a[2]};
    double row0 = -t.body_rhs0, row3 = -t.body_rhs3;
    for (int k = 0; k < 4; ++k) {
      row0 += t.row0[k] * accel[k];
      row3 += t.row3[k] * accel[k];
    }
    knees->stance_nm = -row0;
    knees->swing_nm = phase == Phase::kKneeLocked ? -row3 : 0.0;
  }
  return a;
}

Vector3 WalkerModel::kneeStrikeRates(Leg stance, const Vector3& theta, const Vector3& omega) const {
  const Matrix3 m = massMatrix(stance, theta);
  Eigen::Matrix<double, 3, 2> lock;
  lock << 1, 0, 0, 1, 0, 1;
  const Eigen::Vector2d momentum = lock.transpose() * m * omega;
  const Eigen::Matrix2d m2 = lock.transpose() * m * lock;
  const Eigen::Vector2d after = m2.inverse() * momentum;
  return Vector3(after[0], after[1], after[1]);
}

HeelStrikeResult WalkerModel::heelStrike(Leg stance, const Vector3& theta,
                                         const Vector3& omega) const {
  const Chain& before = chain(stance);
  const Leg new_stance = otherLeg(stance);
  const Chain& after = chain(new_stance);
  const Vector4 phi = bodyAngles(stance, theta);
  const Vector4 rate = bodyRates(omega);

  Eigen::Matrix<double, 2, 4> centre_velocity;
  bodyCentres(stance, theta, omega, nullptr, &centre_velocity);

  // The new body order reverses the old: new body b is old body 3 - b.
  Vector4 new_phi, new_rate;
  Eigen::Matrix<double, 2, 4> new_velocity;
  for (int b = 0; b < 4; ++b) {
    new_phi[b] = phi[3 - b];
    new_rate[b] = rate[3 - b];
    new_velocity.col(b) = centre_velocity.col(3 - b);
  }
  // p_k = dT/dphi_k' about the new contact point, at the pre-impact velocities.
  Vector4 momentum;
  for (int k = 0; k < 4; ++k) {
    Vector2 weighted = Vector2::Zero();
    for (int b = 0; b < 4; ++b) weighted += after.mass[b] * after.d_com(b, k) * new_velocity.col(b);
    momentum[k] = after.inertia[k] * new_rate[k] + directionRate(new_phi[k]).dot(weighted);
  }
  // The rotor's momentum J (phi2' - phi1') on the new thighs (zero in the sum: no angular
  // momentum).
  const double rotor_momentum = parameters_.reflectedRotorInertia() * (new_rate[2] - new_rate[1]);
  momentum[1] -= rotor_momentum;
  momentum[2] += rotor_momentum;
  HeelStrikeResult result;
  result.theta_rad = Vector3(new_phi[1] + kPi, new_phi[2], new_phi[3]);
  const Matrix3 m = massMatrix(new_stance, result.theta_rad);
  result.omega_conserved_radps = m.llt().solve(toCoordinates(momentum));
  result.omega_radps = parameters_.heel_strike_velocity_factor * result.omega_conserved_radps;

  const Vector2 step = chainPoint(before.d_tip, phi);
  result.step_vector_x_m = step.x();
  result.step_vector_y_m = step.y();
  result.lifting_foot_normal_velocity_mps =
      swingTipVelocity(new_stance, result.theta_rad, result.omega_radps).y();
  return result;
}

}  // namespace walker_sim

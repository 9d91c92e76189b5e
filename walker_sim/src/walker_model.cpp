#include "walker_sim/walker_model.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace walker_sim
{
namespace
{
constexpr double kPi = 3.14159265358979323846;
// Which generalized coordinate moves each body, per phase.
constexpr int kCoordinate[2][4] = {{0, 0, 1, 2}, {0, 0, 1, 1}};

int phaseIndex(Phase phase) { return phase == Phase::kKneeFree ? 0 : 1; }

Vector2 direction(double phi) { return Vector2(std::sin(phi), -std::cos(phi)); }
Vector2 directionRate(double phi) { return Vector2(std::cos(phi), std::sin(phi)); }
}  // namespace

Vector2 chainPoint(const Vector4& d, const Vector4& phi)
{
  Vector2 p = Vector2::Zero();
  for (int k = 0; k < 4; ++k)
    p += d[k] * direction(phi[k]);
  return p;
}

struct WalkerModel::Terms
{
  Matrix4 mass;   // M_phi
  Vector4 rhs;    // Q - h - dV/dphi, in body angles
};

WalkerModel::WalkerModel(const WalkerParameters& parameters)
  : parameters_(parameters), sin_slope_(std::sin(parameters.slope_rad)), cos_slope_(std::cos(parameters.slope_rad))
{
  const std::string error = validate(parameters_);
  if (!error.empty())
    throw std::invalid_argument("walker parameters: " + error);

  for (Leg stance : {Leg::kInner, Leg::kOuter})
  {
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
    c.inertia_matrix = c.d_com.transpose() * c.mass.asDiagonal() * c.d_com;
    c.gravity_moment = c.d_com.transpose() * c.mass;
    c.stance_offset_rad = s.knee_offset_rad;
    c.swing_offset_rad = w.knee_offset_rad;
    c.swing_knee_damping = w.knee_damping_nms;
    c.sin_stance_offset = std::sin(s.knee_offset_rad);
    c.cos_stance_offset = std::cos(s.knee_offset_rad);
  }
}

Vector4 WalkerModel::bodyAngles(Leg stance, const Vector3& theta) const
{
  const double thigh = theta[0] - kPi;
  return Vector4(thigh - chain(stance).stance_offset_rad, thigh, theta[1], theta[2]);
}

namespace
{
Vector4 bodyRates(const Vector3& omega) { return Vector4(omega[0], omega[0], omega[1], omega[2]); }
}  // namespace

double WalkerModel::swingTorque(Leg stance, double hip_torque_nm)
{
  // The motor drives the inner leg: T2 = +tau when the inner leg swings.
  return stance == Leg::kOuter ? hip_torque_nm : -hip_torque_nm;
}

double WalkerModel::hipMotorTorque(Leg stance, double swing_torque_nm)
{
  return swingTorque(stance, swing_torque_nm);
}

WalkerModel::Trig WalkerModel::trig(const Chain& c, const Vector3& theta) const
{
  Trig t;
  // phi1 = theta1 - pi; phi0 = phi1 - stance offset, by a fixed rotation.
  double s1, c1;
  ::sincos(theta[0], &s1, &c1);
  t.s[1] = -s1;
  t.c[1] = -c1;
  t.s[0] = t.s[1] * c.cos_stance_offset - t.c[1] * c.sin_stance_offset;
  t.c[0] = t.c[1] * c.cos_stance_offset + t.s[1] * c.sin_stance_offset;
  ::sincos(theta[1], &t.s[2], &t.c[2]);
  ::sincos(theta[2], &t.s[3], &t.c[3]);
  return t;
}

void WalkerModel::evaluate(const Chain& c, const Trig& trig, const Vector4& rate,
                           double swing_torque, Terms* t) const
{
  const double* s = trig.s;
  const double* co = trig.c;
  double rate_sq[4];
  for (int k = 0; k < 4; ++k)
    rate_sq[k] = rate[k] * rate[k];
  const double g = parameters_.gravity_mps2;
  double centripetal[4] = {0.0, 0.0, 0.0, 0.0};
  for (int k = 0; k < 4; ++k)
  {
    t->mass(k, k) = c.inertia_matrix(k, k) + c.inertia[k];
    for (int l = k + 1; l < 4; ++l)
    {
      const double d = c.inertia_matrix(k, l);
      const double m = d * (co[k] * co[l] + s[k] * s[l]);
      t->mass(k, l) = m;
      t->mass(l, k) = m;
      const double ds = d * (s[k] * co[l] - co[k] * s[l]);  // D_kl sin(phi_k - phi_l)
      centripetal[k] += ds * rate_sq[l];
      centripetal[l] -= ds * rate_sq[k];
    }
  }
  for (int k = 0; k < 4; ++k)
  {
    const double gravity = g * c.gravity_moment[k] * (s[k] * cos_slope_ + co[k] * sin_slope_);
    t->rhs[k] = -centripetal[k] - gravity;
  }
  const double hip = swing_torque - parameters_.hip_damping_nms * (rate[2] - rate[1]);
  const double knee = -c.swing_knee_damping * (rate[3] - rate[2]);
  t->rhs[2] += hip - knee;
  t->rhs[1] -= hip;
  t->rhs[3] += knee;
}

Vector3 WalkerModel::solve(const Terms& t, Phase phase) const
{
  const int* coordinate = kCoordinate[phaseIndex(phase)];
  Matrix3 m = Matrix3::Zero();
  Vector3 r = Vector3::Zero();
  for (int k = 0; k < 4; ++k)
  {
    r[coordinate[k]] += t.rhs[k];
    for (int l = 0; l < 4; ++l)
      m(coordinate[k], coordinate[l]) += t.mass(k, l);
  }
  if (phase == Phase::kKneeFree)
    return m.llt().solve(r);
  const Eigen::Matrix2d m2 = m.topLeftCorner<2, 2>();
  const Eigen::Vector2d a = m2.inverse() * r.head<2>();
  return Vector3(a[0], a[1], a[1]);
}

Matrix3 WalkerModel::massMatrix(Leg stance, const Vector3& theta) const
{
  Terms t;
  evaluate(chain(stance), trig(chain(stance), theta), Vector4::Zero(), 0.0, &t);
  Matrix3 m = Matrix3::Zero();
  for (int k = 0; k < 4; ++k)
    for (int l = 0; l < 4; ++l)
      m(kCoordinate[0][k], kCoordinate[0][l]) += t.mass(k, l);
  return m;
}

namespace
{
Vector3 toCoordinates(const Vector4& body)
{
  return Vector3(body[0] + body[1], body[2], body[3]);
}
}  // namespace

Vector3 WalkerModel::gravityForces(Leg stance, const Vector3& theta) const
{
  const Chain& c = chain(stance);
  const Vector4 phi = bodyAngles(stance, theta);
  Vector4 dv;
  for (int k = 0; k < 4; ++k)
    dv[k] = parameters_.gravity_mps2 * c.gravity_moment[k] * std::sin(phi[k] + parameters_.slope_rad);
  return toCoordinates(dv);
}

Vector3 WalkerModel::velocityForces(Leg stance, const Vector3& theta, const Vector3& omega) const
{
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
                                   const Vector3& omega, double hip_torque_nm) const
{
  return accelerations(stance, phase, theta, omega, hip_torque_nm, nullptr);
}

double WalkerModel::kineticEnergy(Leg stance, const Vector3& theta, const Vector3& omega) const
{
  return 0.5 * omega.dot(massMatrix(stance, theta) * omega);
}

double WalkerModel::potentialEnergy(Leg stance, const Vector3& theta) const
{
  const Chain& c = chain(stance);
  const Vector4 phi = bodyAngles(stance, theta);
  double v = 0.0;
  for (int k = 0; k < 4; ++k)
    v -= parameters_.gravity_mps2 * c.gravity_moment[k] * std::cos(phi[k] + parameters_.slope_rad);
  return v;
}

double WalkerModel::footPotentialEnergy(double stance_foot_m) const
{
  // The foot at paper-x = -stance_foot_m on a floor that descends toward -x.
  return -totalMass() * parameters_.gravity_mps2 * std::sin(parameters_.slope_rad) * stance_foot_m;
}

double WalkerModel::totalMass() const { return chain(Leg::kInner).mass.sum(); }

Vector2 WalkerModel::hipPosition(Leg stance, const Vector3& theta) const
{
  return chainPoint(chain(stance).d_hip, bodyAngles(stance, theta));
}

Vector2 WalkerModel::stanceKneePosition(Leg stance, const Vector3& theta) const
{
  return chainPoint(chain(stance).d_stance_knee, bodyAngles(stance, theta));
}

Vector2 WalkerModel::swingKneePosition(Leg stance, const Vector3& theta) const
{
  return chainPoint(chain(stance).d_swing_knee, bodyAngles(stance, theta));
}

Vector2 WalkerModel::swingTipPosition(Leg stance, const Vector3& theta) const
{
  return chainPoint(chain(stance).d_tip, bodyAngles(stance, theta));
}

namespace
{
Vector2 chainVelocity(const Vector4& d, const Vector4& phi, const Vector4& rate)
{
  Vector2 v = Vector2::Zero();
  for (int k = 0; k < 4; ++k)
    v += d[k] * rate[k] * directionRate(phi[k]);
  return v;
}
}  // namespace

WalkerModel::EventKinematics WalkerModel::eventKinematics(Leg stance, const Vector3& theta,
                                                          const Vector3& omega) const
{
  const Chain& c = chain(stance);
  const Trig t = trig(c, theta);
  const Vector4 rate = bodyRates(omega);
  EventKinematics k;
  k.tip.setZero();
  k.tip_velocity.setZero();
  k.hip.setZero();
  for (int b = 0; b < 4; ++b)
  {
    k.tip += c.d_tip[b] * Vector2(t.s[b], -t.c[b]);
    k.tip_velocity += c.d_tip[b] * rate[b] * Vector2(t.c[b], t.s[b]);
    k.hip += c.d_hip[b] * Vector2(t.s[b], -t.c[b]);
  }
  return k;
}

Vector2 WalkerModel::swingTipVelocity(Leg stance, const Vector3& theta, const Vector3& omega) const
{
  return chainVelocity(chain(stance).d_tip, bodyAngles(stance, theta), bodyRates(omega));
}

Vector2 WalkerModel::hipVelocity(Leg stance, const Vector3& theta, const Vector3& omega) const
{
  return chainVelocity(chain(stance).d_hip, bodyAngles(stance, theta), bodyRates(omega));
}

void WalkerModel::bodyCentres(Leg stance, const Vector3& theta, const Vector3& omega,
                              Eigen::Matrix<double, 2, 4>* position,
                              Eigen::Matrix<double, 2, 4>* velocity) const
{
  const Chain& c = chain(stance);
  const Vector4 phi = bodyAngles(stance, theta);
  const Vector4 rate = bodyRates(omega);
  for (int b = 0; b < 4; ++b)
  {
    const Vector4 d = c.d_com.row(b).transpose();
    if (position)
      position->col(b) = chainPoint(d, phi);
    if (velocity)
      velocity->col(b) = chainVelocity(d, phi, rate);
  }
}

double WalkerModel::angularMomentumAbout(Leg stance, const Vector3& theta, const Vector3& omega,
                                         const Vector2& point) const
{
  const Chain& c = chain(stance);
  Eigen::Matrix<double, 2, 4> r, v;
  bodyCentres(stance, theta, omega, &r, &v);
  const Vector4 rate = bodyRates(omega);
  double h = 0.0;
  for (int b = 0; b < 4; ++b)
  {
    const Vector2 arm = r.col(b) - point;
    h += c.mass[b] * (arm.x() * v(1, b) - arm.y() * v(0, b)) + c.inertia[b] * rate[b];
  }
  return h;
}

KneeTorques WalkerModel::kneeTorques(Leg stance, Phase phase, const Vector3& theta,
                                     const Vector3& omega, double hip_torque_nm) const
{
  KneeTorques torques;
  accelerations(stance, phase, theta, omega, hip_torque_nm, &torques);
  return torques;
}

Vector3 WalkerModel::accelerations(Leg stance, Phase phase, const Vector3& theta, const Vector3& omega,
                                   double hip_torque_nm, KneeTorques* knees) const
{
  Terms t;
  const Chain& c = chain(stance);
  evaluate(c, trig(c, theta), bodyRates(omega), swingTorque(stance, hip_torque_nm), &t);
  const Vector3 a = solve(t, phase);
  if (knees)
  {
    // Residual of the free four-body equations: the torque the stopper applies to each shank.
    const Vector4 body_accel = bodyRates(a);
    const double stance_stopper = t.mass.row(0).dot(body_accel) - t.rhs[0];
    knees->stance_nm = -stance_stopper;
    knees->swing_nm = phase == Phase::kKneeLocked ? -(t.mass.row(3).dot(body_accel) - t.rhs[3]) : 0.0;
  }
  return a;
}

Vector3 WalkerModel::kneeStrikeRates(Leg stance, const Vector3& theta, const Vector3& omega) const
{
  const Matrix3 m = massMatrix(stance, theta);
  Eigen::Matrix<double, 3, 2> lock;
  lock << 1, 0, 0, 1, 0, 1;
  const Eigen::Vector2d momentum = lock.transpose() * m * omega;
  const Eigen::Matrix2d m2 = lock.transpose() * m * lock;
  const Eigen::Vector2d after = m2.inverse() * momentum;
  return Vector3(after[0], after[1], after[1]);
}

HeelStrikeResult WalkerModel::heelStrike(Leg stance, const Vector3& theta, const Vector3& omega) const
{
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
  for (int b = 0; b < 4; ++b)
  {
    new_phi[b] = phi[3 - b];
    new_rate[b] = rate[3 - b];
    new_velocity.col(b) = centre_velocity.col(3 - b);
  }
  // p_k = dT/dphi_k' about the new contact point, at the pre-impact velocities.
  Vector4 momentum;
  for (int k = 0; k < 4; ++k)
  {
    Vector2 weighted = Vector2::Zero();
    for (int b = 0; b < 4; ++b)
      weighted += after.mass[b] * after.d_com(b, k) * new_velocity.col(b);
    momentum[k] = after.inertia[k] * new_rate[k] + directionRate(new_phi[k]).dot(weighted);
  }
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

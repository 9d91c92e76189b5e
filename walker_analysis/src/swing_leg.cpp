#include "walker_analysis/swing_leg.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "walker_sim/constants.h"
#include "walker_sim/integrator.h"

namespace walker_sim {
namespace analysis {
namespace {
constexpr double kArm = 1e-9;
using SwingIntegrator = Dopri5<4>;
using SwingState = SwingIntegrator::State;  // theta2, theta3, omega2, omega3

void checkSwingOptions(const SwingSimOptions& o) {
  if (!(o.duration_s > 0.0) || !(o.sample_period_s > 0.0))
    throw std::invalid_argument("swing simulation: duration and sample period must be > 0");
  if (o.stopper && o.theta3_rad < o.theta2_rad)
    throw std::invalid_argument(
        "swing simulation: the knee starts bent past its stopper (theta3 < theta2)");
}

Dopri5Options swingIntegratorOptions(const SwingSimOptions& o) {
  Dopri5Options io;
  io.tolerance = o.tolerance;
  io.absolute_tolerance = o.tolerance;
  io.max_step_s = std::min(0.01, o.sample_period_s * 4.0);
  return io;
}

// The swing leg's equations of motion: eq. (2) with the knee free, one link with it locked.
void swingRates(const SwingLegModel& model, bool locked, double torque_nm, const SwingState& y,
                SwingState* dy) {
  (*dy)[0] = y[2];
  (*dy)[1] = y[3];
  if (locked) {
    const double a = model.accelerationLocked(y[0]);
    (*dy)[2] = a;
    (*dy)[3] = a;
    return;
  }
  const Eigen::Vector2d a = model.accelerationsFree(y.head<2>(), y.tail<2>(), torque_nm);
  (*dy)[2] = a[0];
  (*dy)[3] = a[1];
}

// Plastic knee strike: both links take the mean of their angles and the rate that keeps the leg's
// angular momentum about the fixed hip; the strike and the energy it loses are counted in out.
SwingState kneeStrike(const SwingLegModel& model, const SwingState& y, SwingSimulation* out) {
  const double e_before = model.energy(y.head<2>(), y.tail<2>());
  const double phi = 0.5 * (y[0] + y[1]);
  const double rate = model.kneeStrikeRate(y.tail<2>());
  SwingState after;
  after << phi, phi, rate, rate;
  out->energy_lost_at_knee_j += e_before - model.energy(after.head<2>(), after.tail<2>());
  ++out->knee_strikes;
  return after;
}
}  // namespace

SwingLegParameters SwingLegParameters::fromLeg(const LegParameters& leg, double gravity_mps2) {
  SwingLegParameters p;
  p.thigh = leg.thigh;
  p.shank = leg.shank;
  p.knee_damping_nms = leg.knee_damping_nms;
  p.gravity_mps2 = gravity_mps2;
  return p;
}

SwingLegModel::SwingLegModel(const SwingLegParameters& parameters) : p_(parameters) {
  WalkerParameters check = WalkerParameters::paperUniform();
  for (auto& leg : check.legs) {
    leg.thigh = p_.thigh;
    leg.shank = p_.shank;
    leg.knee_damping_nms = p_.knee_damping_nms;
  }
  check.gravity_mps2 = p_.gravity_mps2;
  const std::string error = validate(check);
  if (!error.empty()) throw std::invalid_argument("swing leg parameters: " + error);
  const SegmentParameters& t = p_.thigh;
  const SegmentParameters& s = p_.shank;
  a11_ = t.inertia_kgm2 + t.mass_kg * t.com_m * t.com_m + s.mass_kg * t.length_m * t.length_m;
  a12_ = s.mass_kg * s.com_m * t.length_m;
  a22_ = s.inertia_kgm2 + s.mass_kg * s.com_m * s.com_m;
  k11_ = (t.mass_kg * t.com_m + s.mass_kg * t.length_m) * p_.gravity_mps2;
  k22_ = s.mass_kg * s.com_m * p_.gravity_mps2;
}

Eigen::Matrix2d SwingLegModel::massMatrix() const {
  Eigen::Matrix2d m;
  m << a11_, a12_, a12_, a22_;
  return m;
}

Eigen::Matrix2d SwingLegModel::dampingMatrix() const {
  const double g = p_.knee_damping_nms;
  Eigen::Matrix2d c;
  c << g, -g, -g, g;
  return c;
}

Eigen::Matrix2d SwingLegModel::stiffnessMatrix(double gain) const {
  Eigen::Matrix2d k;
  k << k11_, gain, 0.0, k22_;
  return k;
}

std::array<double, 5> SwingLegModel::characteristicPolynomial(double gain) const {
  const double g = p_.knee_damping_nms;
  // det [a11 l^2 + g l + k11, a12 l^2 - g l + k; a12 l^2 - g l, a22 l^2 + g l + k22]
  return {a11_ * a22_ - a12_ * a12_, g * (a11_ + a22_ + 2.0 * a12_),
          a11_ * k22_ + a22_ * k11_ - a12_ * gain, g * (k11_ + k22_ + gain), k11_ * k22_};
}

std::array<std::complex<double>, 4> SwingLegModel::eigenvalues(double gain, double damping) const {
  const Eigen::Matrix2d m_inv = massMatrix().inverse();
  Eigen::Matrix2d c;
  c << damping, -damping, -damping, damping;
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  a.topRightCorner<2, 2>().setIdentity();
  a.bottomLeftCorner<2, 2>() = -m_inv * stiffnessMatrix(gain);
  a.bottomRightCorner<2, 2>() = -m_inv * c;
  Eigen::EigenSolver<Eigen::Matrix4d> solver(a, false);
  std::array<std::complex<double>, 4> out;
  for (int i = 0; i < 4; ++i) out[i] = solver.eigenvalues()[i];
  std::sort(out.begin(), out.end(),
            [](const std::complex<double>& x, const std::complex<double>& y) {
              return x.real() > y.real() || (x.real() == y.real() && x.imag() > y.imag());
            });
  return out;
}

double SwingLegModel::growthRate(double gain, double damping) const {
  return eigenvalues(gain, damping)[0].real();
}

std::complex<double> SwingLegModel::modeRatio(double gain, std::complex<double> lambda) const {
  const double g = p_.knee_damping_nms;
  const std::complex<double> l2 = lambda * lambda;
  const std::complex<double> row2_theta2 = a12_ * l2 - g * lambda;
  const std::complex<double> row2_theta3 = a22_ * l2 + g * lambda + k22_;
  if (std::abs(row2_theta2) > 1e-12 * std::abs(row2_theta3)) return -row2_theta3 / row2_theta2;
  // Fall back on the first row.
  return -(a12_ * l2 - g * lambda + gain) / (a11_ * l2 + g * lambda + k11_);
}

SwingLinearAnalysis SwingLegModel::analyseLinear() const {
  // Routh-Hurwitz for A0 l^4 + A1 l^3 + A2 l^2 + A3 l + A4: on the boundary (a root pair on the
  // imaginary axis) A1 A2 A3 = A0 A3^2 + A1^2 A4. A1 and A3 carry one factor gamma each, so it
  // drops out: the critical gains do not depend on the damping (Section 2's "strangely enough").
  // With s = a11 + a22 + 2 a12, P = a11 k22 + a22 k11, Q = k11 + k22:
  //   s (P - a12 k)(Q + k) - A0 (Q + k)^2 - s^2 k11 k22 = 0, a quadratic in k.
  const double a0 = a11_ * a22_ - a12_ * a12_;
  const double s = a11_ + a22_ + 2.0 * a12_;
  const double pp = a11_ * k22_ + a22_ * k11_;
  const double q = k11_ + k22_;
  const double a4 = k11_ * k22_;
  const double c2 = -s * a12_ - a0;
  const double c1 = s * pp - s * a12_ * q - 2.0 * a0 * q;
  const double c0 = s * pp * q - a0 * q * q - s * s * a4;
  const double disc = c1 * c1 - 4.0 * c2 * c0;
  if (!(disc >= 0.0))
    throw std::runtime_error("swing leg: the stability boundary has no real gain");
  const double r1 = (-c1 + std::sqrt(disc)) / (2.0 * c2);
  const double r2 = (-c1 - std::sqrt(disc)) / (2.0 * c2);
  SwingLinearAnalysis out;
  out.k_critical_positive = std::max(r1, r2);
  out.k_critical_negative = std::min(r1, r2);
  // On the boundary lambda = i w with w^2 = A3 / A1 = (Q + k) / s.
  const double wp = std::sqrt((q + out.k_critical_positive) / s);
  const double wn = std::sqrt((q + out.k_critical_negative) / s);
  out.frequency_hz_positive = wp / (2.0 * kPi);
  out.frequency_hz_negative = wn / (2.0 * kPi);
  out.mode_ratio_positive = modeRatio(out.k_critical_positive, std::complex<double>(0.0, wp));
  out.mode_ratio_negative = modeRatio(out.k_critical_negative, std::complex<double>(0.0, wn));
  // Undamped: A0 m^2 + A2 m + A4 = 0 in m = lambda^2; a complex pair (flutter) while
  // |A2| < 2 sqrt(A0 A4), i.e. (P - 2 sqrt(A0 A4)) / a12 < k < (P + 2 sqrt(A0 A4)) / a12.
  const double d = 2.0 * std::sqrt(a0 * a4);
  out.undamped_flutter_low = (pp - d) / a12_;
  out.undamped_flutter_high = (pp + d) / a12_;
  return out;
}

Eigen::Vector2d SwingLegModel::accelerationsFree(const Eigen::Vector2d& theta,
                                                 const Eigen::Vector2d& omega,
                                                 double torque_nm) const {
  // Lagrange: T = 1/2 a11 w2^2 + a12 cos(t3 - t2) w2 w3 + 1/2 a22 w3^2,
  // V = -k11 cos t2 - k22 cos t3, the damper on beta' = w3 - w2, T2 on the thigh.
  const double c = std::cos(theta[1] - theta[0]);
  const double s = std::sin(theta[1] - theta[0]);
  const double gam = p_.knee_damping_nms;
  const double knee = gam * (omega[1] - omega[0]);
  Eigen::Matrix2d m;
  m << a11_, a12_ * c, a12_ * c, a22_;
  Eigen::Vector2d rhs;
  rhs[0] = a12_ * s * omega[1] * omega[1] - k11_ * std::sin(theta[0]) + knee + torque_nm;
  rhs[1] = -a12_ * s * omega[0] * omega[0] - k22_ * std::sin(theta[1]) - knee;
  return m.inverse() * rhs;
}

double SwingLegModel::accelerationLocked(double phi) const {
  return -(k11_ + k22_) * std::sin(phi) / (a11_ + 2.0 * a12_ + a22_);
}

double SwingLegModel::kneeStrikeRate(const Eigen::Vector2d& omega) const {
  return ((a11_ + a12_) * omega[0] + (a12_ + a22_) * omega[1]) / (a11_ + 2.0 * a12_ + a22_);
}

double SwingLegModel::stopperTorque(double phi, double phi_rate) const {
  // The shank's equation with theta2 = theta3 = phi: the torque the stopper must apply to it.
  (void)phi_rate;  // the Coriolis terms vanish at beta = 0
  return (a12_ + a22_) * accelerationLocked(phi) + k22_ * std::sin(phi);
}

double SwingLegModel::energy(const Eigen::Vector2d& theta, const Eigen::Vector2d& omega) const {
  const double c = std::cos(theta[1] - theta[0]);
  return 0.5 * a11_ * omega[0] * omega[0] + a12_ * c * omega[0] * omega[1] +
         0.5 * a22_ * omega[1] * omega[1] - k11_ * std::cos(theta[0]) - k22_ * std::cos(theta[1]);
}

SwingSimulation SwingLegModel::simulate(const SwingSimOptions& o) const {
  checkSwingOptions(o);
  using State = SwingState;
  bool locked = false;
  const double gain = o.gain_nm_per_rad;
  auto torque = [&](const State& y) { return locked ? 0.0 : -gain * y[1]; };
  auto f = [&](double, const State& y, State* dy) { swingRates(*this, locked, torque(y), y, dy); };
  SwingIntegrator integrator(swingIntegratorOptions(o));
  State y0(o.theta2_rad, o.theta3_rad, o.omega2_radps, o.omega3_radps);
  integrator.reset(f, 0.0, y0);
  bool armed = o.stopper && (o.theta3_rad - o.theta2_rad) > kArm;

  SwingSimulation out;
  double next_sample = 0.0;
  auto sample = [&](double t, const State& y) {
    out.samples.push_back(SwingSample{t, y[0], y[1], y[2], y[3], torque(y), locked});
  };
  auto guard = [&](const State& y) { return locked ? stopperTorque(y[0], y[2]) : y[1] - y[0]; };
  while (integrator.time() < o.duration_s) {
    const double t0 = integrator.time();
    const State ya = integrator.state();
    const double g0 = guard(ya);
    const auto& dense = integrator.step(f, o.duration_s);
    const double t1 = integrator.time();
    const State yb = integrator.state();
    double t_event = t1;
    bool event = false;
    if (o.stopper) {
      const double g1 = guard(yb);
      const bool active = locked || armed;
      if (active && g0 > 0.0 && g1 <= 0.0) {
        t_event = findCrossing([&](double t) { return guard(dense(t)); }, t0, g0, t1, g1);
        event = true;
      }
    }
    while (next_sample <= t_event + 1e-12 && next_sample <= o.duration_s + 1e-12) {
      sample(next_sample, next_sample >= t1 ? yb : dense(next_sample));
      next_sample += o.sample_period_s;
    }
    if (!event) {
      if (!locked && o.stopper && yb[1] - yb[0] > kArm) armed = true;
      continue;
    }
    State y = t_event >= t1 ? yb : dense(t_event);
    if (locked) {  // the stopper releases the shank
      locked = false;
      ++out.knee_releases;
    } else {
      y = kneeStrike(*this, y, &out);
      locked = stopperTorque(y[0], y[2]) > 0.0;
      if (!locked) ++out.knee_releases;
    }
    armed = false;
    integrator.reset(f, t_event, y);
  }
  return out;
}

SwingOscillation measureOscillation(const std::vector<SwingSample>& samples, double t_from_s,
                                    double t_to_s, int max_cycles) {
  SwingOscillation out;
  std::vector<const SwingSample*> w;
  for (const SwingSample& s : samples)
    if (s.time_s >= t_from_s && s.time_s <= t_to_s) w.push_back(&s);
  if (w.size() < 16) return out;
  // Upward zero crossings of theta2 (about its window mean) give the period.
  double mean2 = 0.0;
  for (const SwingSample* s : w) mean2 += s->theta2_rad;
  mean2 /= static_cast<double>(w.size());
  std::vector<double> ups;
  for (size_t i = 1; i < w.size(); ++i) {
    const double a = w[i - 1]->theta2_rad - mean2, b = w[i]->theta2_rad - mean2;
    if (a < 0.0 && b >= 0.0)
      ups.push_back(w[i - 1]->time_s + (w[i]->time_s - w[i - 1]->time_s) * (-a) / (b - a));
  }
  if (ups.size() < 2) return out;
  if (max_cycles > 0 && ups.size() > static_cast<size_t>(max_cycles) + 1)
    ups.erase(ups.begin(), ups.end() - (max_cycles + 1));
  const double t0 = ups.front(), t1 = ups.back();
  const int cycles = static_cast<int>(ups.size()) - 1;
  out.period_s = (t1 - t0) / cycles;
  const double omega = 2.0 * kPi / out.period_s;
  std::complex<double> c2 = 0.0, c3 = 0.0;
  double total = 0.0;
  for (size_t i = 1; i < w.size(); ++i) {
    const double ta = w[i - 1]->time_s, tb = w[i]->time_s;
    if (ta < t0 || tb > t1) continue;
    const double dt = tb - ta;
    const std::complex<double> ea = std::exp(std::complex<double>(0.0, -omega * ta));
    const std::complex<double> eb = std::exp(std::complex<double>(0.0, -omega * tb));
    c2 += 0.5 * dt * (w[i - 1]->theta2_rad * ea + w[i]->theta2_rad * eb);
    c3 += 0.5 * dt * (w[i - 1]->theta3_rad * ea + w[i]->theta3_rad * eb);
    total += dt;
  }
  if (!(total > 0.0)) return out;
  c2 *= 2.0 / total;
  c3 *= 2.0 / total;
  out.amplitude2_rad = std::abs(c2);
  out.amplitude3_rad = std::abs(c3);
  double lag = (std::arg(c2) - std::arg(c3)) * kDegPerRad;
  while (lag > 180.0) lag -= 360.0;
  while (lag <= -180.0) lag += 360.0;
  out.lag3_deg = lag;
  std::vector<double> peaks;
  for (size_t i = 1; i + 1 < w.size(); ++i) {
    out.peak2_rad = std::max(out.peak2_rad, std::abs(w[i]->theta2_rad));
    out.peak3_rad = std::max(out.peak3_rad, std::abs(w[i]->theta3_rad));
    if (w[i]->theta3_rad > w[i - 1]->theta3_rad && w[i]->theta3_rad >= w[i + 1]->theta3_rad &&
        w[i]->time_s >= t0 && w[i]->time_s <= t1)
      peaks.push_back(w[i]->theta3_rad);
  }
  if (peaks.size() >= 2 && peaks.front() > 0.0)
    out.growth_per_cycle = std::pow(peaks.back() / peaks.front(), 1.0 / (peaks.size() - 1));
  out.valid = true;
  return out;
}

}  // namespace analysis
}  // namespace walker_sim

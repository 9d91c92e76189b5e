// The one integrator of the suite: Dormand-Prince 5(4) with its continuous extension (Hairer,
// Norsett, Wanner: dopri5), an Illinois root finder for events on the dense output, and RK4 for
// the simulator's fixed-step modes. Used by the Simulator, the variational equations and
// Section 2's swing leg. Header-only, fixed size, no heap allocation.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace walker_sim {
struct Dopri5Options {
  // Per component, the error of a step is measured against tolerance * (1 + |y|) (absolute near
  // zero, relative for large entries: the simulator's), or, with absolute_tolerance >= 0, against
  // absolute_tolerance + tolerance * |y| (the analysis' systems).
  double tolerance = 1e-10;
  double absolute_tolerance = -1.0;
  double max_step_s = 0.02;
  double initial_step_s = 1e-3;
  // The error norm covers the first error_components entries (-1: all of them).
  int error_components = -1;
};

template <int N>
class Dopri5 {
 public:
  using State = Eigen::Matrix<double, N, 1>;

  // The continuous extension of one accepted step: y(t) for t in [t0, t0 + h].
  struct Dense {
    double t0 = 0.0, h = 0.0;
    State r1 = State::Zero(), r2 = State::Zero(), r3 = State::Zero(), r4 = State::Zero(),
          r5 = State::Zero();
    State operator()(double t) const {
      const double s = (t - t0) / h;
      const double s1 = 1.0 - s;
      return r1 + s * (r2 + s1 * (r3 + s * (r4 + s1 * r5)));
    }
  };

  explicit Dopri5(const Dopri5Options& options = Dopri5Options()) : options_(options) {
    if (!(options_.tolerance > 0.0)) throw std::invalid_argument("Dopri5: tolerance must be > 0");
    if (!(options_.max_step_s > 0.0) || !(options_.initial_step_s > 0.0))
      throw std::invalid_argument("Dopri5: step sizes must be > 0");
  }

  // The caller-held form (the Simulator keeps the state itself): one accepted step from (t0, y0)
  // with k1 = f(t0, y0), not past t_limit. Returns the end time; *y1 and *k7 = f(t1, y1) are the
  // step's end, dense() its continuous extension. f(t, y, &dy) gives the stages and f_last the
  // last one (at the step's end: the caller may keep by-products of that evaluation).
  template <typename F, typename FLast>
  double advance(F& f, FLast& f_last, double t0, const State& y0, const State& k1, double t_limit,
                 State* y1, State* k7);

  // The integrator-held form: reset, then step; state() is the end of the last step.
  template <typename F>
  void reset(F& f, double t, const State& y) {
    t_ = t;
    y_ = y;
    f(t_, y_, &k1_);
    ++evaluations_;
    restartStepSize();
  }
  template <typename F>
  const Dense& step(F& f, double t_limit) {
    if (!(t_limit > t_))
      throw std::invalid_argument("Dopri5::step: t_limit must lie ahead of the current time");
    State y1, k7;
    t_ = advance(f, f, t_, y_, k1_, t_limit, &y1, &k7);
    dense_.h = t_ - dense_.t0;  // the span as stored: dense(time()) is the step's end exactly
    y_ = y1;
    k1_ = k7;
    return dense_;
  }

  // The next step starts from the initial step size again.
  void restartStepSize() { h_ = 0.0; }
  double time() const { return t_; }
  const State& state() const { return y_; }
  const State& derivative() const { return k1_; }
  const Dense& dense() const { return dense_; }
  long evaluations() const { return evaluations_; }
  long acceptedSteps() const { return accepted_; }
  long rejectedSteps() const { return rejected_; }

 private:
  double errorNorm(const State& err, const State& y0, const State& y1) const {
    const int n = options_.error_components < 0
                      ? static_cast<int>(y0.size())
                      : std::min<int>(options_.error_components, y0.size());
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double size = std::max(std::abs(y0[i]), std::abs(y1[i]));
      const double scale = options_.absolute_tolerance < 0.0
                               ? options_.tolerance * (1.0 + size)
                               : options_.absolute_tolerance + options_.tolerance * size;
      sum += (err[i] / scale) * (err[i] / scale);
    }
    return std::sqrt(sum / std::max(1, n));
  }

  Dopri5Options options_;
  double t_ = 0.0;
  double h_ = 0.0;  // the step size carried to the next step (0: the initial one)
  State y_ = State::Zero();
  State k1_ = State::Zero();
  Dense dense_;
  long evaluations_ = 0;
  long accepted_ = 0;
  long rejected_ = 0;
};

template <int N>
template <typename F, typename FLast>
double Dopri5<N>::advance(F& f, FLast& f_last, double t0, const State& y0, const State& k1,
                          double t_limit, State* y1_out, State* k7_out) {
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  static constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                          a75 = -2187.0 / 6784, a76 = 11.0 / 84;
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  static constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                          d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                          d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
  if (!(h_ > 0.0)) h_ = std::min(options_.initial_step_s, options_.max_step_s);
  double h = std::min(h_, options_.max_step_s);
  bool truncated = false;
  if (t0 + h >= t_limit) {
    h = t_limit - t0;
    truncated = true;
  }
  State k2, k3, k4, k5, k6;
  State& y1 = *y1_out;
  State& k7 = *k7_out;
  for (;;) {
    f(t0 + c2 * h, State(y0 + h * (a21 * k1)), &k2);
    f(t0 + c3 * h, State(y0 + h * (a31 * k1 + a32 * k2)), &k3);
    f(t0 + c4 * h, State(y0 + h * (a41 * k1 + a42 * k2 + a43 * k3)), &k4);
    f(t0 + c5 * h, State(y0 + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)), &k5);
    f(t0 + h, State(y0 + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)), &k6);
    y1 = y0 + h * (a71 * k1 + a73 * k3 + a74 * k4 + a75 * k5 + a76 * k6);
    f_last(t0 + h, y1, &k7);
    evaluations_ += 6;
    const State err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    const double norm = errorNorm(err, y0, y1);
    const double factor = norm > 0.0 ? std::clamp(0.9 * std::pow(norm, -0.2), 0.2, 5.0) : 5.0;
    if (norm <= 1.0 && std::isfinite(norm)) {
      ++accepted_;
      if (!truncated || factor < 1.0) h_ = std::min(h * factor, options_.max_step_s);
      break;
    }
    ++rejected_;
    h *= std::isfinite(norm) ? std::max(0.2, factor) : 0.1;
    truncated = false;
    if (h < 1e-14)
      throw std::runtime_error("adaptive integrator: step size underflow at t = " +
                               std::to_string(t0));
  }
  dense_.t0 = t0;
  dense_.h = h;
  dense_.r1 = y0;
  dense_.r2 = y1 - y0;
  dense_.r3 = h * k1 - dense_.r2;
  dense_.r4 = dense_.r2 - h * k7 - dense_.r3;
  dense_.r5 = h * (d1 * k1 + d3 * k3 + d4 * k4 + d5 * k5 + d6 * k6 + d7 * k7);
  return truncated ? t_limit : t0 + h;
}

// One classical Runge-Kutta step of size h from (t0, y0) with k1 = f(t0, y0). Inlined: the
// simulator's fixed-step modes call it several times a step (the step, and the interpolant).
template <typename State, typename F>
[[gnu::always_inline]] inline State rk4Step(F& f, double t0, const State& y0, const State& k1,
                                            double h) {
  State k2, k3, k4;
  f(t0 + 0.5 * h, State(y0 + (0.5 * h) * k1), &k2);
  f(t0 + 0.5 * h, State(y0 + (0.5 * h) * k2), &k3);
  f(t0 + h, State(y0 + h * k3), &k4);
  return y0 + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Illinois regula falsi for g(t) = 0 on [a, b] with g(a), g(b) of opposite signs (or g(b) = 0).
// Returns the end of the final bracket on b's side, so the crossing has happened there.
template <typename G>
double findCrossing(G g, double a, double ga, double b, double gb, double time_tolerance = 1e-13,
                    int max_iterations = 200) {
  int side = 0;
  for (int iteration = 0; iteration < max_iterations && (b - a) > time_tolerance; ++iteration) {
    double c = (a * gb - b * ga) / (gb - ga);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double gc = g(c);
    if (gc == 0.0) return c;
    if ((gc > 0.0) == (gb > 0.0)) {
      b = c;
      gb = gc;
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = c;
      ga = gc;
      if (side == 1) gb *= 0.5;
      side = 1;
    }
  }
  return b;
}

}  // namespace walker_sim

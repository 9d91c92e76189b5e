// A Dormand-Prince 5(4) integrator with dense output (Hairer, Norsett, Wanner: dopri5), for the
// analysis tool's own systems: Section 2's swing leg and the walker's variational equations.
// Header-only, fixed size, no allocation. Events are the caller's: it steps, then looks for sign
// changes of its guards on the step's dense output and refines them with findCrossing().
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace walker_sim {
namespace analysis {
struct Dopri5Options {
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-10;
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
    State r1, r2, r3, r4, r5;
    State operator()(double t) const {
      const double s = (t - t0) / h;
      const double s1 = 1.0 - s;
      return r1 + s * (r2 + s1 * (r3 + s * (r4 + s1 * r5)));
    }
    double end() const { return t0 + h; }
  };

  explicit Dopri5(const Dopri5Options& options = Dopri5Options()) : options_(options) {
    if (!(options_.relative_tolerance > 0.0) || !(options_.absolute_tolerance > 0.0))
      throw std::invalid_argument("Dopri5: tolerances must be > 0");
    if (!(options_.max_step_s > 0.0) || !(options_.initial_step_s > 0.0))
      throw std::invalid_argument("Dopri5: step sizes must be > 0");
  }

  // f(t, y, &dy).
  template <typename F>
  void reset(F& f, double t, const State& y) {
    t_ = t;
    y_ = y;
    f(t_, y_, &k1_);
    ++evaluations_;
    h_ = std::min(options_.initial_step_s, options_.max_step_s);
  }

  double time() const { return t_; }
  const State& state() const { return y_; }
  const State& derivative() const { return k1_; }
  long evaluations() const { return evaluations_; }
  long acceptedSteps() const { return accepted_; }

  // One accepted step, not past t_limit. Returns its dense output; state() is then its end.
  template <typename F>
  const Dense& step(F& f, double t_limit) {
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
                            d4 = -10690763975.0 / 1880347072.0,
                            d5 = 701980252875.0 / 199316789632.0, d6 = -1453857185.0 / 822651844.0,
                            d7 = 69997945.0 / 29380423.0;
    if (!(t_limit > t_))
      throw std::invalid_argument("Dopri5::step: t_limit must lie ahead of the current time");
    const int n_err = options_.error_components < 0
                          ? static_cast<int>(y_.size())
                          : std::min<int>(options_.error_components, y_.size());
    double h = std::min(h_, options_.max_step_s);
    bool truncated = false;
    if (t_ + h >= t_limit) {
      h = t_limit - t_;
      truncated = true;
    }
    State k2, k3, k4, k5, k6, k7, y1;
    for (;;) {
      f(t_ + c2 * h, State(y_ + h * (a21 * k1_)), &k2);
      f(t_ + c3 * h, State(y_ + h * (a31 * k1_ + a32 * k2)), &k3);
      f(t_ + c4 * h, State(y_ + h * (a41 * k1_ + a42 * k2 + a43 * k3)), &k4);
      f(t_ + c5 * h, State(y_ + h * (a51 * k1_ + a52 * k2 + a53 * k3 + a54 * k4)), &k5);
      f(t_ + h, State(y_ + h * (a61 * k1_ + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)), &k6);
      y1 = y_ + h * (a71 * k1_ + a73 * k3 + a74 * k4 + a75 * k5 + a76 * k6);
      f(t_ + h, y1, &k7);
      evaluations_ += 6;
      const State err = h * (e1 * k1_ + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
      double sum = 0.0;
      for (int i = 0; i < n_err; ++i) {
        const double scale =
            options_.absolute_tolerance +
            options_.relative_tolerance * std::max(std::abs(y_[i]), std::abs(y1[i]));
        sum += (err[i] / scale) * (err[i] / scale);
      }
      const double norm = std::sqrt(sum / std::max(1, n_err));
      const double factor = norm > 0.0 ? std::clamp(0.9 * std::pow(norm, -0.2), 0.2, 5.0) : 5.0;
      if (norm <= 1.0 && std::isfinite(norm)) {
        if (!truncated || factor < 1.0) h_ = std::min(h * factor, options_.max_step_s);
        break;
      }
      h *= std::isfinite(norm) ? std::max(0.2, factor) : 0.1;
      truncated = false;
      if (h < 1e-14)
        throw std::runtime_error("Dopri5: step size underflow at t = " + std::to_string(t_));
    }
    dense_.t0 = t_;
    dense_.h = h;
    dense_.r1 = y_;
    dense_.r2 = y1 - y_;
    dense_.r3 = h * k1_ - dense_.r2;
    dense_.r4 = dense_.r2 - h * k7 - dense_.r3;
    dense_.r5 = h * (d1 * k1_ + d3 * k3 + d4 * k4 + d5 * k5 + d6 * k6 + d7 * k7);
    t_ = truncated ? t_limit : t_ + h;
    dense_.h = t_ - dense_.t0;
    y_ = y1;
    k1_ = k7;
    ++accepted_;
    return dense_;
  }

 private:
  Dopri5Options options_;
  double t_ = 0.0;
  double h_ = 1e-3;
  State y_ = State::Zero();
  State k1_ = State::Zero();
  Dense dense_;
  long evaluations_ = 0;
  long accepted_ = 0;
};

// Illinois regula falsi for g(t) = 0 on [a, b] with g(a), g(b) of opposite signs (or g(b) = 0).
// Returns the end of the final bracket on b's side, so the crossing has happened there.
template <typename G>
double findCrossing(G g, double a, double ga, double b, double gb, double time_tolerance = 1e-13) {
  int side = 0;
  for (int iteration = 0; iteration < 200 && (b - a) > time_tolerance; ++iteration) {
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

}  // namespace analysis
}  // namespace walker_sim

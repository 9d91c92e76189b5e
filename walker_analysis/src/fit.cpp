#include "walker_analysis/fit.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "walker_analysis/report.h"

namespace walker_sim {
namespace analysis {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The radical inverse of i in base b: the Halton sequence's coordinate.
double halton(size_t i, unsigned base) {
  double f = 1.0, r = 0.0;
  for (; i > 0; i /= base) {
    f /= base;
    r += f * static_cast<double>(i % base);
  }
  return r;
}

// The model with the free parameters at `values` (validate() tells whether it is valid).
GaitModel modelAt(const GaitModel& base, const std::vector<FreeParameter>& free,
                  const std::vector<double>& values) {
  GaitModel m = base;
  for (size_t j = 0; j < free.size(); ++j) findFitParameter(free[j].name)->set(&m, values[j]);
  return m;
}

// Evaluates candidates: each a model, its limit cycle from a seed fixed point, its residuals.
class Evaluator {
 public:
  Evaluator(const GaitModel& base, const FitData& data, const FitOptions& options)
      : base_(base), data_(data), o_(options) {}

  // False when the model is invalid or has no limit cycle near `seed`. `model` (optional) gets
  // the model at `values`.
  bool cycle(const std::vector<double>& values, const Section* seed, LimitCycle* c,
             bool multipliers = false, GaitModel* model = nullptr) const {
    const GaitModel m = modelAt(base_, o_.free, values);
    if (model) *model = m;
    if (!validate(m.parameters).empty()) return false;
    GaitSystem system(m.parameters, m.control, analysisSimulatorOptions(o_.tolerance),
                      o_.map_steps);
    LimitCycleOptions lo = o_.cycle;
    lo.multipliers = multipliers || o_.stable_only;
    *c = seed ? solveLimitCycle(system, *seed, lo) : findLimitCycle(system, lo);
    if (!c->found && seed) {
      lo.search = false;  // one seed transient of the model itself
      *c = findLimitCycle(system, lo);
    }
    return c->found && (!o_.stable_only || (c->has_multipliers && c->stable));
  }

  bool residuals(const std::vector<double>& values, const Section* seed, double* r,
                 LimitCycle* c) const {
    GaitModel m;
    return cycle(values, seed, c, false, &m) && data_.residuals(m, *c, r);
  }

  // Physical values of range-scaled u in [0, 1].
  std::vector<double> physical(const double* u) const {
    std::vector<double> v(o_.free.size());
    for (size_t j = 0; j < v.size(); ++j)
      v[j] = o_.free[j].lower + u[j] * (o_.free[j].upper - o_.free[j].lower);
    return v;
  }

  // d r / d u by central differences of step h (one-sided at the box's faces, using the
  // centre's residuals `centre_r`), columns in parallel, each solved from `seed`. False when a
  // neighbour has no cycle.
  bool jacobian(const std::vector<double>& u, const Section& seed, const double* centre_r,
                Eigen::MatrixXd* jac) const {
    const size_t n = u.size(), m = data_.size();
    const double h = o_.step;
    Eigen::MatrixXd plus(m, n), minus(m, n);
    std::vector<char> ok(2 * n, 0);
    parallelFor(2 * n, o_.threads, [&](size_t task, size_t) {
      const size_t j = task / 2;
      const bool up = task % 2 == 0;
      std::vector<double> v = u;
      const double lo = std::max(0.0, u[j] - h), hi = std::min(1.0, u[j] + h);
      v[j] = up ? hi : lo;
      if (v[j] == u[j]) {
        ok[task] = 1;
        (up ? plus : minus).col(j) = Eigen::Map<const Eigen::VectorXd>(centre_r, m);
        return;
      }
      LimitCycle c;
      Eigen::VectorXd r(m);
      ok[task] = residuals(physical(v.data()), &seed, r.data(), &c);
      (up ? plus : minus).col(j) = r;
    });
    if (std::find(ok.begin(), ok.end(), 0) != ok.end()) return false;
    jac->resize(m, n);
    for (size_t j = 0; j < n; ++j) {
      const double width = std::min(1.0, u[j] + h) - std::max(0.0, u[j] - h);
      jac->col(j) = (plus.col(j) - minus.col(j)) / width;
    }
    return true;
  }

  const FitOptions& options() const { return o_; }
  const FitData& data() const { return data_; }

 private:
  const GaitModel& base_;
  const FitData& data_;
  const FitOptions& o_;
};

// Ceres' view of the fit: range-scaled parameters u in [0, 1]; each evaluation seeds its solve
// from the last accepted centre's fixed point.
class GaitCost : public ceres::CostFunction {
 public:
  GaitCost(const Evaluator& e, const Section& seed) : e_(e), seed_(seed) {
    set_num_residuals(static_cast<int>(e.data().size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(e.options().free.size()));
  }

  // Ceres evaluates an accepted trial point again with the Jacobian: the last point's residuals
  // are kept for that.
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const size_t n = e_.options().free.size(), m = e_.data().size();
    const std::vector<double> u(parameters[0], parameters[0] + n);
    if (u != last_u_) {
      LimitCycle c;
      last_u_.clear();
      last_r_.assign(m, 0.0);
      if (!e_.residuals(e_.physical(u.data()), &seed_, last_r_.data(), &c)) return false;
      seed_ = c.fixed_point;
      solved_.emplace_back(u, seed_);
      last_u_ = u;
    }
    std::copy(last_r_.begin(), last_r_.end(), residuals);
    if (!jacobians || !jacobians[0]) return true;
    Eigen::MatrixXd j;
    if (!e_.jacobian(u, seed_, last_r_.data(), &j)) return false;
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        jacobians[0], j.rows(), j.cols()) = j;
    return true;
  }

 private:
  const Evaluator& e_;
  mutable Section seed_;
  mutable std::vector<double> last_u_, last_r_;
  mutable std::vector<std::pair<std::vector<double>, Section>> solved_;

 public:
  // The fixed point of the evaluated point nearest u (Ceres' answer is one of them).
  Section fixedPointNear(const std::vector<double>& u) const {
    Section best = seed_;
    double d_best = std::numeric_limits<double>::infinity();
    for (const auto& [v, x] : solved_) {
      double d = 0.0;
      for (size_t j = 0; j < u.size(); ++j) d += (v[j] - u[j]) * (v[j] - u[j]);
      if (d < d_best) {
        d_best = d;
        best = x;
      }
    }
    return best;
  }
};

class StderrProgress : public ceres::IterationCallback {
 public:
  explicit StderrProgress(size_t start) : start_(start) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    std::cerr << "fit: start " << start_ << " iteration " << s.iteration << " cost " << s.cost
              << "\n";
    return ceres::SOLVER_CONTINUE;
  }

 private:
  size_t start_;
};

struct Refined {
  std::vector<double> u;
  Section fixed_point = Section::Zero();  // of the gait at u
  double cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  std::string report;
};

Refined refine(const Evaluator& e, const std::vector<double>& u0, const Section& seed,
               size_t start) {
  Refined out;
  out.u = u0;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  GaitCost* cost = new GaitCost(e, seed);
  problem.AddResidualBlock(cost, nullptr, out.u.data());
  for (int j = 0; j < static_cast<int>(u0.size()); ++j) {
    problem.SetParameterLowerBound(out.u.data(), j, 0.0);
    problem.SetParameterUpperBound(out.u.data(), j, 1.0);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = e.options().max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;  // the Jacobian's columns run on --threads themselves
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;  // stdout holds the report only
  StderrProgress progress(start);
  if (e.options().progress) so.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (summary.IsSolutionUsable()) out.cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.report = summary.BriefReport();
  out.fixed_point = cost->fixedPointNear(out.u);
  return out;
}

// The global stage: this shard's points of the sample, each solved from `seed`.
std::vector<FitSample> globalStage(const Evaluator& e, const std::vector<double>& start_u,
                                   const Section* seed) {
  const FitOptions& o = e.options();
  static const unsigned primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  const size_t begin = o.shard.begin(o.samples), end = o.shard.end(o.samples);
  std::vector<FitSample> samples(end - begin);
  ProgressBar bar("fit: global", samples.size(), o.progress);
  parallelFor(samples.size(), o.threads, [&](size_t k, size_t) {
    FitSample& s = samples[k];
    s.index = begin + k;
    std::vector<double> u = start_u;
    if (s.index > 0)
      for (size_t j = 0; j < u.size(); ++j) u[j] = halton(s.index, primes[j % 16]);
    s.values = e.physical(u.data());
    std::vector<double> r(e.data().size());
    LimitCycle c;
    s.found = e.residuals(s.values, seed, r.data(), &c);
    s.cost = 0.0;
    for (double x : r) s.cost += 0.5 * x * x;
    bar.advance();
  });
  bar.finish();
  return samples;
}
}  // namespace

void checkFreeParameters(const GaitModel& base, const std::vector<FreeParameter>& free) {
  if (free.empty()) throw std::invalid_argument("--free: at least one parameter is required");
  for (size_t j = 0; j < free.size(); ++j) {
    const FreeParameter& f = free[j];
    const FitParameter* p = findFitParameter(f.name);
    if (!p) {
      std::string known;
      for (const FitParameter& q : fitParameters()) known += (known.empty() ? "" : ", ") + q.name;
      throw std::invalid_argument("--free: unknown parameter '" + f.name + "' (known: " + known +
                                  ")");
    }
    for (size_t i = 0; i < j; ++i)
      if (findFitParameter(free[i].name) == p)
        throw std::invalid_argument("--free: " + f.name + " is given twice" +
                                    (free[i].name == f.name ? "" : " (as " + free[i].name + ")"));
    if (!(std::isfinite(f.lower) && std::isfinite(f.upper) && f.lower < f.upper))
      throw std::invalid_argument("--free: " + f.name + "'s bounds must be min < max, got " +
                                  formatNumber(f.lower) + ":" + formatNumber(f.upper));
    for (double v : {f.lower, f.upper}) {
      GaitModel m = base;
      p->set(&m, v);
      const std::string error = validate(m.parameters);
      if (!error.empty())
        throw std::invalid_argument("--free: " + f.name + " = " + formatNumber(v) + ": " + error);
    }
  }
}

Eigen::MatrixXd FitData::errorMap() const {
  const Eigen::Index m = static_cast<Eigen::Index>(size());
  return Eigen::MatrixXd::Identity(m, m);
}

Identifiability identifiability(const Eigen::MatrixXd& j, const std::vector<double>& ranges,
                                double sigma, const Eigen::MatrixXd& error_map) {
  const Eigen::Index n = j.cols();
  Identifiability id;
  // The information J^T W J with W the pseudo-inverse of the residuals' error covariance E E^T
  // (sigma^2 apart): a residual whose error is a combination of others' adds nothing.
  Eigen::MatrixXd jtj;
  if (error_map.size() == 0) {
    jtj = j.transpose() * j;
  } else {
    const Eigen::MatrixXd w =
        (error_map * error_map.transpose()).completeOrthogonalDecomposition().pseudoInverse();
    jtj = j.transpose() * w * j;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(jtj);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double largest = std::max(lambda.maxCoeff(), 0.0);
  id.condition_number = lambda.minCoeff() > 0.0 ? largest / lambda.minCoeff()
                                                : std::numeric_limits<double>::infinity();
  id.determined.assign(n, true);
  Eigen::MatrixXd pinv = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    id.eigenvalues.push_back(lambda[k]);
    const Eigen::VectorXd v = eig.eigenvectors().col(k);
    if (largest > 0.0 && lambda[k] > kUnidentifiableRatio * largest) {
      pinv += v * v.transpose() / lambda[k];
      id.determined_combinations.insert(id.determined_combinations.begin(),
                                        std::vector<double>(v.data(), v.data() + n));
      id.determined_combination_errors.insert(id.determined_combination_errors.begin(),
                                              sigma / std::sqrt(lambda[k]));
      continue;
    }
    id.null_combinations.emplace_back(v.data(), v.data() + n);
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::abs(v[i]) > 0.1) id.determined[i] = false;
  }
  // The correlations from a barely regularized inverse: along an undetermined combination the
  // covariance is unbounded, so that combination dominates (proportional columns: -1).
  const Eigen::MatrixXd cov =
      (jtj + 1e-12 * std::max(largest, 1e-300) * Eigen::MatrixXd::Identity(n, n)).inverse();
  id.correlation = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    id.standard_error.push_back(id.determined[a] ? sigma * std::sqrt(pinv(a, a)) * ranges[a]
                                                 : kNaN);
    id.identified.push_back(id.determined[a] &&
                            id.standard_error[a] <= kIdentifiedFraction * ranges[a]);
    for (Eigen::Index b = 0; b < n; ++b) {
      const double d = std::sqrt(cov(a, a) * cov(b, b));
      id.correlation(a, b) = d > 0.0 ? cov(a, b) / d : kNaN;
    }
  }
  return id;
}

namespace {
// The best point's cycle with multipliers, its residuals and the identifiability at it.
void describeOptimum(const Evaluator& e, const std::vector<double>& u, const Section& seed,
                     FitResult* r) {
  const FitOptions& o = e.options();
  r->values = e.physical(u.data());
  GaitModel m;
  r->found = e.cycle(r->values, &seed, &r->cycle, true, &m);
  if (!r->found) {
    r->failure = "no limit cycle at the best parameters: " + r->cycle.failure;
    return;
  }
  r->residuals.assign(e.data().size(), kNaN);
  e.data().residuals(m, r->cycle, r->residuals.data());
  r->simulated = e.data().simulated(m, r->cycle);
  r->cost = 0.0;
  for (double x : r->residuals) r->cost += 0.5 * x * x;
  Eigen::MatrixXd ju;
  std::vector<double> ranges;
  for (const FreeParameter& f : o.free) ranges.push_back(f.upper - f.lower);
  if (!e.jacobian(u, r->cycle.fixed_point, r->residuals.data(), &ju)) {
    r->failure = "no limit cycle next to the best parameters: no Jacobian";
    return;
  }
  r->jacobian = ju;
  for (size_t j = 0; j < ranges.size(); ++j) r->jacobian.col(j) /= ranges[j];
  r->identity = identifiability(ju, ranges, e.data().inSigmaUnits() ? 1.0 : o.target_sigma,
                                e.data().errorMap());
}
}  // namespace

namespace {
// Ceres from each of the best samples (sorted by cost), each solved from its own gait.
Refined refineBest(const Evaluator& e, const std::vector<const FitSample*>& order,
                   const Section* seed, int* iterations) {
  const FitOptions& o = e.options();
  Refined best;
  for (size_t i = 0; i < std::min(o.refine_starts, order.size()); ++i) {
    std::vector<double> u0;
    for (size_t j = 0; j < o.free.size(); ++j)
      u0.push_back((order[i]->values[j] - o.free[j].lower) / (o.free[j].upper - o.free[j].lower));
    LimitCycle c;
    e.cycle(order[i]->values, seed, &c);
    const Section start = c.found ? c.fixed_point : (seed ? *seed : Section::Zero());
    Refined attempt = refine(e, u0, start, i);
    *iterations += attempt.iterations;
    if (attempt.cost < best.cost || best.u.empty()) best = attempt;
  }
  return best;
}
}  // namespace

FitResult fitModel(const GaitModel& base, const FitData& data, const FitOptions& o) {
  checkFreeParameters(base, o.free);
  FitResult r;
  r.targets = data.targets();
  r.dependent = data.dependentResiduals();
  const Evaluator e(base, data, o);
  std::vector<double> start_u;
  for (const FreeParameter& f : o.free) {
    const double v = std::min(f.upper, std::max(f.lower, findFitParameter(f.name)->get(base)));
    r.start.push_back(v);
    start_u.push_back((v - f.lower) / (f.upper - f.lower));
  }
  GaitSystem base_system(base.parameters, base.control, analysisSimulatorOptions(o.tolerance),
                         o.map_steps);
  LimitCycleOptions lo = o.cycle;
  lo.multipliers = false;
  const LimitCycle base_cycle = o.has_start_gait ? solveLimitCycle(base_system, o.start_gait, lo)
                                                 : findLimitCycle(base_system, lo);
  const Section* seed = base_cycle.found ? &base_cycle.fixed_point : nullptr;

  auto t0 = std::chrono::steady_clock::now();
  r.samples = globalStage(e, start_u, seed);
  r.global_seconds = seconds(t0);
  std::vector<const FitSample*> order;
  for (const FitSample& s : r.samples)
    if (s.found) order.push_back(&s);
  r.samples_found = order.size();
  if (order.empty()) {
    r.failure = std::string("no ") + (o.stable_only ? "stable " : "") +
                "limit cycle at any of the " + std::to_string(r.samples.size()) + " samples";
    return r;
  }
  std::sort(order.begin(), order.end(),
            [](const FitSample* a, const FitSample* b) { return a->cost < b->cost; });
  t0 = std::chrono::steady_clock::now();
  const Refined best = refineBest(e, order, seed, &r.refine_iterations);
  r.refine_seconds = seconds(t0);
  r.refine_report = best.report;
  describeOptimum(e, best.u, best.fixed_point, &r);
  return r;
}

}  // namespace analysis
}  // namespace walker_sim

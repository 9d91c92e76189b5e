// Fitting the model to a walk: free model parameters within bounds, chosen so that the model's
// limit cycle matches data. The data so far are gait figures (period, step lengths, velocity);
// a recorded walk (a bag) is another FitData with its own residuals.
//
// The search: a deterministic sample of the box (a Halton sequence; point 0 is the start model
// clamped into the box), each point's limit cycle solved from the start model's fixed point, in
// parallel; the best few points refined by Ceres (Levenberg-Marquardt, bounds on the box), with
// the Jacobian by differences of limit cycles, its columns evaluated in parallel. At the optimum
// the same Jacobian gives the sensitivities, J^T J's eigenvalues which parameter combinations
// the data cannot tell apart, and standard errors for a stated relative target uncertainty.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "walker_analysis/model_options.h"
#include "walker_analysis/parallel.h"
#include "walker_sim/gait/gait.h"

namespace walker_sim {
namespace analysis {
// ------------------------------------------------------------------ the parameters
// One model parameter that can be fitted: a registry row (model_registry.h) under its option's
// name ("hip-damping"), its unit, and how it is read from and written to a model.
struct FitParameter {
  std::string name;
  std::string unit;
  std::function<double(const ModelValues&)> get;
  std::function<void(ModelValues*, double)> set;
};
// Every registry parameter (k, knee-damping, hip-damping, rotor-inertia, knee-offset-deg, ...,
// each link's mass, centre of mass, inertia and length: thigh-mass for both legs,
// inner-thigh-mass, outer-shank-com, ...). A both-legs parameter is the inner leg's value; where
// the legs differ, setting it moves the outer's by the same factor.
const std::vector<FitParameter>& fitParameters();
// By any of the registry's names (an alias, '-' or '_'); nullptr when unknown.
const FitParameter* findFitParameter(const std::string& name);

struct FreeParameter {
  std::string name;
  double lower = 0.0, upper = 0.0;
};

// ------------------------------------------------------------------ the data
// What the fitted cycle is compared with. residuals() fills size() values for a found cycle of
// the model (at the evaluated parameters, for data that simulate it) and returns false when they
// cannot be computed.
class FitData {
 public:
  virtual ~FitData() = default;
  virtual std::vector<std::string> names() const = 0;
  size_t size() const { return names().size(); }
  virtual bool residuals(const GaitModel& model, const LimitCycle& cycle, double* out) const = 0;
  // The simulated values the residuals compare (for the report), NaN where none.
  virtual std::vector<double> simulated(const GaitModel& model, const LimitCycle& cycle) const = 0;
  virtual std::vector<double> targets() const = 0;
  // True when the residuals are already in units of their uncertainty: the standard errors then
  // use sigma 1 instead of FitOptions::target_sigma.
  virtual bool inSigmaUnits() const { return false; }
  // How the residuals' errors come from independent measurement errors of one sigma each (rows:
  // residuals, columns: the independent errors): the identity, unless a residual is a function of
  // others (GaitFigureData's velocity of period and step length). The standard errors and J^T J
  // weigh the residuals by the pseudo-inverse of E E^T, so that a dependent figure adds nothing.
  virtual Eigen::MatrixXd errorMap() const;
  // Each residual that is a function of others, with what it is a function of (for the report).
  virtual std::vector<std::pair<std::string, std::string>> dependentResiduals() const { return {}; }
};

struct GaitFigureTarget {
  std::string name;  // one of gaitFigureNames()
  double value = 0.0;
};
// period (s, two steps), step-length (m, mean), step-length-inner / -outer (m, the steps with
// that leg standing), velocity (m/s), step-duration-inner / -outer (s, the steps with that leg
// standing), clearance (m, the least swing-tip height).
const std::vector<std::string>& gaitFigureNames();
double gaitFigure(const LimitCycle& cycle, const std::string& name);  // NaN when not found

// Residual i = (simulated - target) / target. Dependent figures: the period is the sum of both
// legs' step durations when they are targets; the mean step length the legs' mean when both legs'
// are; the velocity 2 step-length / period (a cycle's distance over its time) when the period and
// the mean step length are available (as targets, or from the legs'). Their errors are then those
// of the figures they come from (errorMap).
class GaitFigureData : public FitData {
 public:
  explicit GaitFigureData(std::vector<GaitFigureTarget> targets) : targets_(std::move(targets)) {}
  std::vector<std::string> names() const override;
  bool residuals(const GaitModel& model, const LimitCycle& cycle, double* out) const override;
  std::vector<double> simulated(const GaitModel& model, const LimitCycle& cycle) const override;
  std::vector<double> targets() const override;
  Eigen::MatrixXd errorMap() const override;
  std::vector<std::pair<std::string, std::string>> dependentResiduals() const override;

 private:
  std::vector<GaitFigureTarget> targets_;
};

// ------------------------------------------------------------------ the fit
struct FitOptions {
  std::vector<FreeParameter> free;
  size_t samples = 256;        // points of the global stage (the whole box, before --shard)
  size_t refine_starts = 3;    // best points refined by Ceres
  int max_iterations = 25;     // Ceres iterations per start
  double step = 1e-3;          // differences, as a fraction of each parameter's range
  double target_sigma = 0.01;  // relative uncertainty of each target (data not in sigma units)
  double tolerance = 1e-10;    // integrator
  LimitCycleOptions cycle;
  int map_steps = 0;         // GaitSystem's: 0 automatic
  bool stable_only = false;  // an unstable cycle counts as none (multipliers at every solve)
  // The start model's fixed point when known (a continued gait); else its seeds are searched.
  bool has_start_gait = false;
  Section start_gait = Section::Zero();
  Shard shard;
  size_t threads = 1;
  bool progress = false;
};

// Throws std::invalid_argument naming --free when a parameter is unknown, repeated, its bounds
// are not lower < upper, or a bound gives an invalid model.
void checkFreeParameters(const GaitModel& base, const std::vector<FreeParameter>& free);

struct FitSample {
  size_t index = 0;
  std::vector<double> values;  // physical units, in FitOptions::free's order
  bool found = false;
  double cost = 0.0;  // 0.5 |r|^2 when found
};

struct Identifiability {
  double condition_number = 0.0;    // of J^T J with each column scaled to its parameter's range
  std::vector<double> eigenvalues;  // ascending
  // Eigenvectors of eigenvalues below kUnidentifiableRatio times the largest: the parameter
  // combinations the data do not determine (components in range-scaled units).
  std::vector<std::vector<double>> null_combinations;
  // The others, largest eigenvalue first: the combinations the data determine, each with its
  // standard error in range-scaled units (sigma / sqrt(eigenvalue)).
  std::vector<std::vector<double>> determined_combinations;
  std::vector<double> determined_combination_errors;
  std::vector<bool> determined;        // per parameter: no weight in a null combination
  std::vector<double> standard_error;  // physical units; NaN where not determined
  // Determined, and its standard error at most kIdentifiedFraction of its box: the data pin it
  // down (a determined parameter with a larger error is there in the equations only).
  std::vector<bool> identified;
  Eigen::MatrixXd correlation;  // from the (pseudo-)inverse of J^T J
};
constexpr double kUnidentifiableRatio = 1e-8;
constexpr double kIdentifiedFraction = 0.1;
// From the Jacobian of the residuals in range-scaled units (rows: residuals, columns: parameters)
// and the residuals' error map (FitData::errorMap; empty: the identity).
Identifiability identifiability(const Eigen::MatrixXd& scaled_jacobian,
                                const std::vector<double>& ranges, double sigma,
                                const Eigen::MatrixXd& error_map = Eigen::MatrixXd());

struct FitResult {
  bool found = false;  // a limit cycle at the reported parameters
  std::string failure;
  std::vector<double> start;  // the base model's values (clamped into the box)
  std::vector<double> values;
  double cost = 0.0;
  std::vector<double> residuals, simulated, targets;
  std::vector<std::pair<std::string, std::string>> dependent;  // FitData::dependentResiduals
  LimitCycle cycle;                                            // with multipliers
  Eigen::MatrixXd jacobian;  // d residual / d parameter, physical units
  Identifiability identity;
  std::vector<FitSample> samples;  // this shard's global stage
  size_t samples_found = 0;
  int refine_iterations = 0;
  std::string refine_report;  // Ceres' brief report of the best start
  double global_seconds = 0.0, refine_seconds = 0.0;
};

// The base model's gait seeds every solve; the fit runs this shard's samples and refines its best.
FitResult fitModel(const GaitModel& base, const FitData& data, const FitOptions& options);

}  // namespace analysis
}  // namespace walker_sim

// The parameter studies built on the step map: the stable range of the gain k, sweeps of k and of
// the link parameters by continuation of the fixed point (Section 4.2, 4.3), orbit diagrams by
// simulation (the paper's method), and the basin of the gait in initial step length and support
// leg rate (Section 4.1).
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "walker_analysis/model_options.h"
#include "walker_analysis/parallel.h"
#include "walker_sim/gait/gait.h"

namespace walker_sim {
namespace analysis {
constexpr double kNotANumber = std::numeric_limits<double>::quiet_NaN();

// ------------------------------------------------------------------ stable range of k
struct GainRangeOptions {
  double k_min = 0.0;
  double k_max = 30.0;
  double coarse_step = 0.25;  // continuation step in k
  double resolution = 0.01;   // bisection to this width at each end
};

struct GainBoundary {
  double k_stable = kNotANumber;         // last k with a stable fixed point
  double k_beyond = kNotANumber;         // first k past it (unstable, or no fixed point)
  bool at_limit = false;                 // the scan limit was reached while still stable
  std::string how;                       // how stability is lost there
  double multiplier_real = kNotANumber;  // the dominant multiplier at k_beyond (when found)
  double multiplier_imag = kNotANumber;
  double multiplier_at_stable = kNotANumber;  // |largest| at k_stable
  double clearance_at_stable_m = kNotANumber;
  double step_length_at_stable_m = kNotANumber;
};

struct GainRange {
  bool found = false;
  std::string failure;
  double low = kNotANumber, high = kNotANumber, optimum = kNotANumber;
  GainBoundary lower, upper;
  Section seed_fixed_point = Section::Zero();  // the stable cycle the scan started from
  double seed_k = kNotANumber;
  int solves = 0;
};

// Starts from a stable cycle at k_seed (from `seed` when given, else a seed search; else nearby
// k), continues down and up in k and bisects each end. Changes the system's gain.
GainRange stableGainRange(GaitSystem& system, double k_seed, const Section* seed,
                          const GainRangeOptions& options, const LimitCycleOptions& cycle_options);

// ------------------------------------------------------------------ sweeps
enum class SweepParameter {
  kGain,
  kLegLength,
  kShankLengthRatio,
  kShankMassRatio,
};
const char* sweepParameterName(SweepParameter p);             // "k", "leg-length", ...
SweepParameter parseSweepParameter(const std::string& name);  // throws std::invalid_argument

struct SweepOptions {
  SweepParameter parameter = SweepParameter::kGain;
  double from = 3.0, to = 8.0, step = 0.05;
  MassScaling mass_scaling = MassScaling::kConstant;
  bool optimum_k = true;  // link sweeps: the gait at the middle of the stable k range
  bool multipliers = true;
  GainRangeOptions gain_range;
  LimitCycleOptions cycle;
  double tolerance = 1e-10;  // integrator
  Shard shard;
  size_t threads = 1;
  bool progress = false;
};

struct SweepPoint {
  size_t index = 0;
  double value = 0.0;
  WalkerParameters parameters;
  double k = kNotANumber;  // the gain of the gait reported
  LimitCycle gait;
  bool has_range = false;
  GainRange range;
};

// The grid from..to by step (inclusive within half a step).
std::vector<double> sweepGrid(double from, double to, double step);
// The value of the parameter in a model (the continuation starts from the grid point nearest it).
double parameterValue(const WalkerParameters& p, double k, SweepParameter parameter);
void applyParameter(WalkerParameters* p, SweepParameter parameter, double value,
                    MassScaling scaling);

// Runs this shard's points of the grid; rows come back in grid order.
std::vector<SweepPoint> runSweep(const GaitModel& base, const SweepOptions& options);

// ------------------------------------------------------------------ orbit diagram by simulation
struct OrbitOptions {
  double from = 3.0, to = 9.0, step = 0.05;
  int transient_steps = 100;
  int record_steps = 16;
  SimulatorOptions simulator = analysisSimulatorOptions();
  double seed_step_length_m = 0.22;
  Shard shard;
  size_t threads = 1;
  bool progress = false;
};

struct OrbitPoint {
  size_t index = 0;
  double k = 0.0;
  bool walking = false;
  std::string outcome;  // "walking" or the failure that stopped it
  int steps_walked = 0;
  std::vector<StepRecord> recorded;  // the last record_steps steps
};

// The paper's procedure: at each k start from the last state of the previous k (a fresh seed
// after a fall), walk transient_steps, record record_steps. Blocks of the grid run in parallel,
// each from its point nearest the model's k outward.
std::vector<OrbitPoint> runOrbitDiagram(const GaitModel& base, const OrbitOptions& options);

// ------------------------------------------------------------------ basin
struct BasinOptions {
  double length_from = 0.05, length_to = 0.30;
  size_t length_count = 50;
  double rate_from = 0.2, rate_to = 2.6;  // theta1' at the start, rad/s
  size_t rate_count = 50;
  int max_steps = 60;
  double distance = 1e-3;   // |x - x*| (inf norm) that counts as on the gait
  double tolerance = 1e-8;  // integrator
  Shard shard;
  size_t threads = 1;
  bool progress = false;
};

struct BasinCell {
  size_t index = 0;
  double step_length_m = 0.0;
  double omega1_radps = 0.0;
  bool converged = false;
  std::string outcome;  // "gait", "walking" (no convergence in max_steps) or the failure
  int steps = 0;        // steps walked (to convergence when converged)
};

struct BasinResult {
  LimitCycle gait;
  std::vector<BasinCell> cells;  // this shard's cells, row-major (length outer)
};

// Runs from paperInitialState(step length) with theta1' replaced by the grid's rate.
BasinResult runBasin(const GaitModel& base, const BasinOptions& options);
// One run from a start state: converged when the section comes within `distance` of the orbit.
BasinCell classifyStart(GaitSystem& system, const HybridState& start,
                        const std::vector<Section>& orbit, int max_steps, double distance);

}  // namespace analysis
}  // namespace walker_sim

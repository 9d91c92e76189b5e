// The periodic gait as a fixed point of the step map, and its Floquet multipliers.
//
// Poincare section: just after heel strike. There the new swing knee is on its stopper and the
// new swing foot on the floor, so theta2 and theta3 follow from theta1 and the section is
// 4-dimensional: x = (theta1, omega1, omega2, omega3) in the paper's coordinates. For a walker with
// two equal legs the map is one step (the legs swap roles, the coordinates do not); for unequal
// legs (the robot) it is two steps, from the inner leg standing back to it.
//
// The map's image is 3-dimensional (the phase-2 state just before heel strike has two angles and
// two rates on the 1-D touchdown condition, and the impact maps it one-to-one), so one multiplier
// is 0 up to rounding; the other three decide stability.
//
// Library walker_sim_gait (ROS-free, no Ceres: the core and the closed loop), shared by the
// analysis and the simulation nodelet's limit-cycle reset. The names stay in walker_sim::analysis,
// where the analysis and its tests use them.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "walker_sim/closed_loop.h"
#include "walker_sim/simulator.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
namespace analysis {
using Section = Eigen::Vector4d;
using SectionJacobian = Eigen::Matrix4d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Default simulator settings for the analysis: the adaptive integrator with exact events.
SimulatorOptions analysisSimulatorOptions(double tolerance = 1e-10);

struct StepMapResult {
  bool ok = false;
  EventType failure = EventType::kHeelStrike;  // when !ok: what stopped the walker
  int steps_done = 0;
  Section x = Section::Zero();
  HybridState end;
  std::vector<StepRecord> steps;
};

// The walker with its controller and a simulator, for evaluating step maps. Not thread-safe: one
// per thread. Not copyable (the torque source refers to the model it owns).
class GaitSystem {
 public:
  GaitSystem(const WalkerParameters& parameters,
             const walker_control::SelfExcitationConfig& control,
             const SimulatorOptions& options = analysisSimulatorOptions(), int map_steps = 0);
  GaitSystem(const GaitSystem&) = delete;
  GaitSystem& operator=(const GaitSystem&) = delete;

  const WalkerModel& model() const { return *model_; }
  const walker_control::SelfExcitationConfig& control() const { return control_; }
  const SimulatorOptions& simulatorOptions() const { return options_; }
  TorqueSource& torque() { return *torque_; }
  Simulator& simulator() { return *simulator_; }
  void setGain(double k);

  bool symmetric() const { return symmetric_; }
  int mapSteps() const { return map_steps_; }

  // The phase-1 state on the section: theta2 from the swing foot on the floor (the root with the
  // foot behind the stance foot), theta3 = theta2 - phi_off of the swing leg.
  HybridState stateFromSection(const Section& x, Leg stance = Leg::kInner) const;
  static Section sectionOf(const HybridState& state);

  // The step map (steps < 0: mapSteps()) from the section with `stance` standing.
  StepMapResult map(const Section& x, int steps = -1, Leg stance = Leg::kInner);
  // Simulate `steps` steps from any state and return the section after the last.
  StepMapResult run(const HybridState& start, int steps);

  // Jacobian of the map by central differences (8 maps); false if one of them fails.
  bool jacobianCentral(const Section& x, double h, SectionJacobian* jacobian, int steps = -1);

 private:
  std::unique_ptr<WalkerModel> model_;
  walker_control::SelfExcitationConfig control_;
  SimulatorOptions options_;
  std::unique_ptr<SelfExcitationTorque> torque_;
  std::unique_ptr<Simulator> simulator_;
  bool symmetric_ = false;
  int map_steps_ = 1;
};

enum class Stability {
  kStable,
  kFlip,           // a real multiplier below -1: period doubling (alternating steps)
  kFold,           // a real multiplier above +1: saddle-node / fold
  kNeimarkSacker,  // a complex pair outside the unit circle
};
const char* stabilityName(Stability s);

struct LimitCycleOptions {
  double tolerance = 1e-9;  // |P(x) - x| (inf norm) at convergence
  int max_iterations = 30;
  double fd_step = 1e-5;    // central differences of the map
  int transient_steps = 4;  // simulated from a seed state before Newton starts
  // Seeds tried in order when no section point is given: paperInitialState(step length, ratio).
  std::vector<double> seed_step_lengths = {0.22, 0.18, 0.25, 0.15, 0.28, 0.12, 0.32};
  std::vector<double> seed_omega_ratios = {7.53, 6.5, 8.5, 5.5, 10.0};
  bool search = true;       // try the seeds until one converges (else only the first)
  bool multipliers = true;  // the final Jacobian and its eigenvalues
  bool broyden = true;      // rank-one updates between Jacobians
};

struct LimitCycle {
  bool found = false;
  std::string failure;  // why not, when !found
  int iterations = 0;
  int map_evaluations = 0;
  double residual = 0.0;
  Section fixed_point = Section::Zero();
  HybridState start;  // the phase-1 state at the fixed point (inner leg standing)
  SectionJacobian jacobian = SectionJacobian::Zero();
  std::vector<std::complex<double>> multipliers;  // largest magnitude first
  bool has_multipliers = false;
  bool stable = false;
  Stability stability = Stability::kStable;
  std::vector<StepRecord> steps;  // one map period from the fixed point

  // The post-heel-strike state on the cycle with `stance` standing: start for the inner leg, the
  // state after the first step's heel strike for the outer leg. Only when found.
  HybridState startWith(Leg stance) const {
    return stance == Leg::kInner || steps.empty() ? start : steps.front().end_state;
  }

  // Over one map period (two steps make the walking period of the paper).
  double period_s = 0.0;
  double step_length_m = 0.0;
  double velocity_mps = 0.0;
  double power_paper_w = 0.0;
  double power_mechanical_w = 0.0;
  double efficiency_paper = 0.0;  // velocity / eq.-(9) power, the paper's "efficiency" (1/N)
  double min_clearance_m = 0.0;
  double stance_knee_torque_max_nm = 0.0;  // > 0: the stance knee unloads somewhere
  double swing_knee_torque_max_nm = 0.0;   // phase 2; > 0: the locked swing knee unloads
};

// Newton's method on P(x) - x from a section point.
LimitCycle solveLimitCycle(GaitSystem& system, const Section& seed,
                           const LimitCycleOptions& options);
// Seeds from simulated transients (paperInitialState), then Newton; the first that converges.
LimitCycle findLimitCycle(GaitSystem& system, const LimitCycleOptions& options);
// Fills the multipliers, the stability and the metrics of a converged cycle.
void describeLimitCycle(GaitSystem& system, const LimitCycleOptions& options, LimitCycle* cycle);
// The multipliers of a Jacobian, largest magnitude first, and what they say.
std::vector<std::complex<double>> multipliersOf(const SectionJacobian& jacobian);
Stability classify(const std::vector<std::complex<double>>& multipliers, bool* stable);

// The second method: the Jacobian of the same map from the variational equations along the
// hybrid orbit (integrator.h's Dormand-Prince, vector-field Jacobian by central differences of the
// model's accelerations), with the saltation matrix at each knee and heel strike, projected on the
// section along the flow.
struct VariationalResult {
  bool ok = false;
  std::string failure;
  SectionJacobian jacobian = SectionJacobian::Zero();
  Matrix6 monodromy = Matrix6::Zero();  // full state, from just after one impact to the next
  Section x_end = Section::Zero();
  std::vector<double> knee_strike_times_s;
  std::vector<double> heel_strike_times_s;
};
VariationalResult variationalJacobian(GaitSystem& system, const Section& x, int steps = -1,
                                      double tolerance = 1e-11);

}  // namespace analysis
}  // namespace walker_sim

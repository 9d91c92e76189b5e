// The hybrid simulator: continuous phases integrated with exact event location, impact maps at
// knee and heel strike, and every outcome a user must know about reported with time and state.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>

#include "walker_sim/events.h"
#include "walker_sim/hybrid_state.h"
#include "walker_sim/integrator.h"
#include "walker_sim/state_checks.h"
#include "walker_sim/torque_source.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
enum class IntegratorKind {
  kAdaptive,        // Dormand-Prince 5(4), dense output, events by root finding on it
  kFixedStep,       // RK4 at a fixed step; events located exactly inside the step
  kPaperFixedStep,  // RK4 at a fixed step; events at grid points by the paper's thresholds
};

struct IntegratorOptions {
  IntegratorKind kind = IntegratorKind::kAdaptive;
  double tolerance = 1e-10;       // adaptive: relative and absolute error per step
  double max_step_s = 0.02;       // adaptive
  double fixed_step_s = 0.25e-3;  // fixed-step kinds
  double paper_heel_height_m = 0.4e-3;
  double paper_knee_angle_rad = 0.007;
};

struct SimulatorOptions {
  IntegratorOptions integrator;
  double fall_hip_height_ratio = 0.7;  // fall: hip height below this share of the stance leg
  double max_step_duration_s = 5.0;    // a step that lasts longer is a stall
  // false: integrate the continuous phase only, with no events (tests of the integrators).
  bool events = true;
  // false: a swing tip below the floor in phase 1 is not a scuff (the paper does not say that it
  // checked); the walker goes on as if the floor were not there.
  bool detect_scuff = true;
  // Every state the simulator accepts (a step's end, an impact's) is checked against these
  // (state_checks.h, as MuJoCo's mj_checkPos/Vel/Acc in mj_step): one the model cannot integrate
  // stops the walker with kIntegrationFailed, the state left where it failed and the reason in
  // integrationFailure().
  bool check_integrable = true;
  StateLimits state_limits;
};

struct GaitEventRecord {
  EventType type;
  double time_s;
  Leg stance;         // before the event
  int step_index;     // before the event
  Vector3 theta_rad;  // at the event (knee strike: before the knee is set straight)
  Vector3 omega_before_radps;
  Vector3 omega_after_radps;  // impacts: after (heel strike: in the new coordinates)
  double energy_lost_j = 0.0;
  double step_length_m = 0.0;    // heel strike
  double step_duration_s = 0.0;  // heel strike
};

struct StepRecord {
  int step_index = 0;
  Leg stance = Leg::kInner;
  double start_time_s = 0.0;
  double duration_s = 0.0;
  double length_m = 0.0;  // along the floor, between the two footprints
  double mean_velocity_mps = 0.0;
  double input_energy_paper_j = 0.0;  // integral of |theta2' * T2|, eq. (9)
  double work_mechanical_j = 0.0;     // integral of T2 * (theta2' - theta1')
  double knee_strike_time_s = std::numeric_limits<double>::quiet_NaN();  // from step start
  Vector3 knee_strike_omega_before_radps =
      Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vector3 knee_strike_omega_after_radps =
      Vector3::Constant(std::numeric_limits<double>::quiet_NaN());
  double knee_strike_energy_lost_j = 0.0;
  double heel_strike_energy_lost_j = 0.0;
  Vector3 heel_strike_omega_before_radps = Vector3::Zero();
  // Lowest local minimum of the swing tip height over the step (NaN when it has none).
  double min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  double stance_knee_torque_min_nm = std::numeric_limits<double>::infinity();
  double stance_knee_torque_max_nm = -std::numeric_limits<double>::infinity();
  double swing_knee_torque_max_nm = -std::numeric_limits<double>::infinity();  // phase 2
  HybridState start_state;  // just after the previous heel strike
  HybridState end_state;    // just after this step's heel strike
};

// What a state sample carries beyond the hybrid state.
struct SampleExtras {
  double hip_torque_nm = 0.0;
  double input_power_paper_w = 0.0;
  double input_power_mechanical_w = 0.0;
  KneeTorques knee_torques;
};

class Simulator {
 public:
  using EventCallback = std::function<void(const GaitEventRecord&)>;
  using StepCallback = std::function<void(const StepRecord&)>;
  using SampleCallback = std::function<void(const HybridState&, const SampleExtras&)>;

  explicit Simulator(const WalkerModel& model,
                     const SimulatorOptions& options = SimulatorOptions());

  const WalkerModel& model() const { return model_; }
  const SimulatorOptions& options() const { return options_; }

  // Non-owning; nullptr means zero torque.
  void setTorqueSource(TorqueSource* source) { source_ = source; }
  void onEvent(EventCallback callback) { on_event_ = std::move(callback); }
  void onStep(StepCallback callback) { on_step_ = std::move(callback); }
  // Called every sample_period_s of simulated time (dense output; no effect on the steps).
  void onSample(double sample_period_s, SampleCallback callback);

  // Start from a state; phase 1 states begin with the swing foot on the floor.
  void reset(const HybridState& state);

  // Integrate to t_end_s, or until a failure stops the walker.
  void advanceTo(double t_end_s);
  // Integrate until `steps` more heel strikes happened, a failure stops the walker, or
  // max_time_s of simulated time passed. Returns the heel strikes done.
  int advanceSteps(int steps, double max_time_s = std::numeric_limits<double>::infinity());

  const HybridState& state() const { return state_; }
  bool stopped() const { return stopped_; }
  EventType stopReason() const { return stop_reason_; }
  // Why the state is not integrable (empty unless stopReason() is kIntegrationFailed).
  const std::string& integrationFailure() const { return integration_failure_; }
  const StepRecord& currentStep() const { return step_; }
  double hipTorqueNm();  // the source's torque at the current state
  SampleExtras extras();

  // Diagnostics for benchmarks and tests.
  long rhsEvaluations() const { return rhs_evaluations_; }
  long acceptedSteps() const { return accepted_steps_ + dopri_.acceptedSteps(); }
  long rejectedSteps() const { return dopri_.rejectedSteps(); }

  using Vector8 = Eigen::Matrix<double, 8, 1>;

 private:
  using EventValues = GuardValues;  // indexed by EventGuard (events.h)

  Vector8 packState() const;
  void unpackState(double t, const Vector8& y);
  void rhs(double t, const Vector8& y, Vector8* dy, KneeTorques* knees = nullptr,
           WalkerModel::EventKinematics* kinematics = nullptr);
  void eventValues(double t, const Vector8& y, EventValues* g, const KneeTorques* known = nullptr,
                   const WalkerModel::EventKinematics* known_kinematics = nullptr);
  double torqueAt(double t, const Vector3& theta, const Vector3& omega);

  void prepare();
  void stepAdaptive(double t_limit);
  void stepFixed(double t_limit, bool paper_events);
  Vector8 rk4(double t0, const Vector8& y0, const Vector8& k1, double h);
  // Runs the mode graph of events.h on [t0, t1]: locates the watched guards' crossings (by the
  // locating policy: ExactLocating or PaperLocating), reports samples and monitor events, and
  // applies the first terminal event; returns true when one cut the span short (the state is
  // then at the event).
  template <typename Locating, typename Interpolate>
  bool processSpan(const Locating& locating, double t0, const EventValues& g0, double t1,
                   const EventValues& g1, Interpolate interpolate);
  template <typename Locating, typename Interpolate>
  void reportMonitors(const LocatedCrossing* found, int n, const EventValues& g1,
                      Interpolate interpolate);
  void applyTerminal(EventType type, double t, const Vector8& y);
  void acceptSpan(double t1, const Vector8& y1, const Vector8& f1, const EventValues& g1,
                  bool move_arming);
  void accumulateMonitors(const EventValues& g);
  void kneeStrike(double t, const Vector8& y);
  void heelStrike(double t, const Vector8& y);
  // The entry checks of the phase the state is in (events.h), and what they call for.
  void enterPhase();
  void fail(EventType type, double t, const Vector8& y);
  // Stops the walker if the current state is not integrable; returns true then.
  bool failIfNotIntegrable();
  void emit(EventType type, double t, const Vector8& y);
  template <typename Interpolate>
  void emitSamples(double t0, double t1, Interpolate interpolate);
  void beginStep();

  const WalkerModel& model_;
  SimulatorOptions options_;
  TorqueSource* source_ = nullptr;
  EventCallback on_event_;
  StepCallback on_step_;
  SampleCallback on_sample_;
  double sample_period_s_ = 0.0;
  double next_sample_s_ = 0.0;
  double sample_origin_s_ = 0.0;
  long samples_emitted_ = 0;

  HybridState state_;
  double input_energy_paper_j_ = 0.0;
  double work_mechanical_j_ = 0.0;
  StepRecord step_;
  double step_energy_paper_start_j_ = 0.0;
  double step_work_start_j_ = 0.0;
  double grid_origin_s_ = 0.0;
  bool stopped_ = false;
  EventType stop_reason_ = EventType::kHeelStrike;
  std::string integration_failure_;
  IntegrabilityCheck integrability_;
  GuardArming arming_;
  Dopri5<8> dopri_;  // the adaptive kind's stepper (carries its step size between calls)
  bool have_derivative_ = false;
  Vector8 derivative_;      // f at the current state (FSAL)
  EventValues events_now_;  // g at the current state
  bool have_events_ = false;
  int heel_strikes_ = 0;
  SinCosCache trig_cache_;
  long rhs_evaluations_ = 0;
  long accepted_steps_ = 0;  // fixed-step kinds
};

// The paper's suggested start (Section 4.1): theta1 = pi - theta0, theta2 = theta0 (knee on its
// stopper), theta1' = omega_ratio * theta0, swing leg at rest, with theta0 from the step length.
HybridState paperInitialState(const WalkerModel& model, double step_length_m,
                              Leg stance = Leg::kInner, double omega_ratio = 7.53);

}  // namespace walker_sim

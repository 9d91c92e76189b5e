// Section 5's experiment on the core alone (no ROS, no real time): the robot on the slope with
// the hardware controller as the emulated chain runs it, or with the law on the model's true
// phase, from a grid of starts. walker_section5_core prints it.
#pragma once

#include <string>
#include <vector>

#include "walker_control/self_excitation_law.h"
#include "walker_sim/torque_source.h"
#include "walker_sim/walker_model.h"

namespace walker_sim {
namespace analysis {

// The hardware controller, sampled: every kSamplePeriod_s the joint angles the encoders give
// (quantised: 100000 counts per hip turn, 4000 per knee turn), walker_control's
// GaitPhaseEstimator (knee free/locked from the knee angles) and SelfExcitationLaw with the
// eq.-(10) estimate; the torque is held until the next sample. The phase estimator's stoppers
// are the model's knee offsets.
class SampledHardwareController : public TorqueSource {
 public:
  static constexpr double kSamplePeriod_s = 0.001;

  SampledHardwareController(const WalkerModel& model,
                            const walker_control::SelfExcitationConfig& law,
                            const walker_control::PhaseEstimatorConfig& knee);
  // The sample at the state s (the simulator's state at a sample time).
  void sample(const HybridState& s);
  double hipTorqueNm(const TorqueQuery&) override { return held_nm_; }

 private:
  const WalkerModel& model_;
  walker_control::SelfExcitationLaw law_;
  walker_control::GaitPhaseEstimator phase_;
  double held_nm_ = 0.0;
};

// One start of the search: paperInitialState(step length, theta1'/theta0, stance leg).
struct Section5Start {
  double step_length_m = 0.0;
  double omega_ratio = 0.0;
  Leg stance = Leg::kInner;
};

// The starts searched, in order: inner then outer leg standing, each step length 0.10 to 0.40 m
// by 0.02 m, each theta1'/theta0 2 to 12 by 0.5 (672 starts).
std::vector<Section5Start> section5Starts();

struct Section5Outcome {
  int steps = 0;
  bool fell = false;
  std::string reason;
  double period_s = 0.0;  // two steps, over the last steps
  double step_m = 0.0;
  double speed_mps = 0.0;
};

// Each step's time limit and the fixed RK4 step of the runs.
constexpr double kSection5StepTime_s = 3.0, kSection5IntegrationStep_s = 0.00025;

// A walk of at most max_steps steps from the start, at gain k with the eq.-(10) estimate: the
// sampled hardware controller (hardware) or the law on the model's true phase.
Section5Outcome runSection5Start(const WalkerModel& model, double k, bool hardware,
                                 const walker_control::PhaseEstimatorConfig& knee,
                                 const Section5Start& start, int max_steps);

}  // namespace analysis
}  // namespace walker_sim

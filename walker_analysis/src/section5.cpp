#include "walker_analysis/section5.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "walker_analysis/gait_statistics.h"
#include "walker_sim/closed_loop.h"
#include "walker_sim/constants.h"
#include "walker_sim/simulator.h"

namespace walker_sim {
namespace analysis {
namespace {
walker_control::PhaseEstimatorConfig withModelStoppers(
    const WalkerModel& model, const walker_control::PhaseEstimatorConfig& knee) {
  walker_control::PhaseEstimatorConfig pc = knee;
  pc.inner_stopper_rad = -model.parameters().leg(Leg::kInner).knee_offset_rad;
  pc.outer_stopper_rad = -model.parameters().leg(Leg::kOuter).knee_offset_rad;
  return pc;
}
}  // namespace

SampledHardwareController::SampledHardwareController(
    const WalkerModel& model, const walker_control::SelfExcitationConfig& law,
    const walker_control::PhaseEstimatorConfig& knee)
    : model_(model), law_(law), phase_(withModelStoppers(model, knee)) {}

void SampledHardwareController::sample(const HybridState& s) {
  const double hip_count = 2 * kPi / 1e5;
  const double knee_count = 2 * kPi / 4000.0;
  auto quantise = [](double x, double q) { return std::round(x / q) * q; };
  walker_control::JointAngles q = jointAngles(model_, s.stance, s.theta_rad);
  q.hip_rad = quantise(q.hip_rad, hip_count);
  q.inner_knee_rad = quantise(q.inner_knee_rad, knee_count);
  q.outer_knee_rad = quantise(q.outer_knee_rad, knee_count);
  phase_.update(q);
  held_nm_ = law_.hipMotorTorque(q, phase_.swingLeg(), phase_.swingKneeFree(), 0.0);
}

std::vector<Section5Start> section5Starts() {
  std::vector<Section5Start> starts;
  for (Leg stance : {Leg::kInner, Leg::kOuter})
    for (double step0 = 0.10; step0 < 0.405; step0 += 0.02)
      for (double ratio = 2.0; ratio < 12.05; ratio += 0.5)
        starts.push_back({step0, ratio, stance});
  return starts;
}

Section5Outcome runSection5Start(const WalkerModel& model, double k, bool hardware,
                                 const walker_control::PhaseEstimatorConfig& knee,
                                 const Section5Start& start, int max_steps) {
  SimulatorOptions so;
  so.integrator.kind = IntegratorKind::kFixedStep;
  so.integrator.fixed_step_s = kSection5IntegrationStep_s;
  Simulator sim(model, so);
  walker_control::SelfExcitationConfig lc;
  lc.gain_nm_per_rad = k;
  lc.theta3_source = walker_control::Theta3Source::kEstimate;
  SelfExcitationTorque ideal(model, lc);
  SampledHardwareController controller(model, lc, knee);
  sim.setTorqueSource(hardware ? static_cast<TorqueSource*>(&controller) : &ideal);
  std::vector<StepRecord> steps;
  sim.onStep([&steps](const StepRecord& s) { steps.push_back(s); });
  sim.reset(paperInitialState(model, start.step_length_m, start.stance, start.omega_ratio));

  const double max_time = kSection5StepTime_s * max_steps;
  if (hardware) {
    const double dt = SampledHardwareController::kSamplePeriod_s;
    for (int i = 1;
         i * dt < max_time && !sim.stopped() && static_cast<int>(steps.size()) < max_steps; ++i) {
      sim.advanceTo(i * dt);
      controller.sample(sim.state());
    }
  } else {
    sim.advanceSteps(max_steps, max_time);
  }
  Section5Outcome o;
  o.steps = static_cast<int>(steps.size());
  o.fell = sim.stopped();
  o.reason = sim.stopped() ? eventName(sim.stopReason()) : "";
  const std::size_t n = std::min<std::size_t>(10, steps.size() / 2);
  if (n >= 2) {
    const StepStatistics last(
        stepStatistics({steps.end() - static_cast<std::ptrdiff_t>(n), steps.end()}));
    o.period_s = 2.0 * last.duration_mean_s;
    o.step_m = last.length_mean_m;
    o.speed_mps = last.velocity_mps;
  }
  return o;
}

}  // namespace analysis
}  // namespace walker_sim

// The model's stride against a recorded walk's mean steps: the fit data of `fit --bag`.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "walker_analysis/recorded_walk.h"
#include "walker_analysis/report.h"

namespace walker_sim {
namespace analysis {
namespace {
constexpr double kSamplePeriodS = 0.5e-3;  // the simulated angles, interpolated linearly

struct StrideSample {
  double t_s;
  double hip_rad, swing_knee_rad;  // the swing knee relative to its stopper
};

// The angles at `phases` of one step from its samples (clamped to them).
void resample(const std::vector<StrideSample>& s, double t0, double duration,
              const std::vector<double>& phases, MeanStep* m) {
  for (double phase : phases) {
    const double t = t0 + phase * duration;
    auto it = std::lower_bound(s.begin(), s.end(), t,
                               [](const StrideSample& a, double b) { return a.t_s < b; });
    const StrideSample& b = it == s.end() ? s.back() : *it;
    const StrideSample& a = it == s.begin() || it == s.end() ? b : *(it - 1);
    const double w = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
    m->hip_rad.push_back(a.hip_rad + w * (b.hip_rad - a.hip_rad));
    m->swing_knee_rad.push_back(a.swing_knee_rad + w * (b.swing_knee_rad - a.swing_knee_rad));
  }
}

JointStateReader& reader() {
  static JointStateReader r;
  return r;
}
std::mutex reader_mutex;
}  // namespace

std::vector<MeanStep> simulatedStride(const GaitModel& model, const LimitCycle& cycle,
                                      size_t phase_points, double tolerance) {
  GaitSystem system(model.parameters, model.control, analysisSimulatorOptions(tolerance));
  Simulator& sim = system.simulator();
  const WalkerModel& walker = system.model();
  std::vector<std::vector<StrideSample>> samples(2);
  std::vector<StepRecord> steps;
  sim.reset(cycle.start);
  const int first_step = cycle.start.step_index;
  sim.onSample(kSamplePeriodS, [&](const HybridState& x, const SampleExtras&) {
    const size_t k = static_cast<size_t>(x.step_index - first_step);
    if (k >= samples.size()) return;
    const walker_control::JointAngles j = jointAngles(walker, x.stance, x.theta_rad);
    const Leg swing = x.swing();
    const double knee = swing == Leg::kInner ? j.inner_knee_rad : j.outer_knee_rad;
    samples[k].push_back(
        {x.time_s, j.hip_rad, knee + walker.parameters().leg(swing).knee_offset_rad});
  });
  sim.onStep([&](const StepRecord& r) { steps.push_back(r); });
  if (sim.advanceSteps(2) != 2 || steps.size() != 2) return {};
  const std::vector<double> phases = phasePoints(phase_points);
  std::vector<MeanStep> out;
  for (size_t k = 0; k < 2; ++k) {
    if (samples[k].empty()) return {};
    MeanStep m;
    m.stance = steps[k].stance;
    m.steps = 1;
    m.duration_s = steps[k].duration_s;
    resample(samples[k], steps[k].start_time_s, steps[k].duration_s, phases, &m);
    out.push_back(std::move(m));
  }
  return out;
}

RecordedWalkData::RecordedWalkData(RecordedWalk walk, double angle_sigma_rad, double time_sigma_s,
                                   double tolerance)
    : walk_(std::move(walk)),
      angle_sigma_rad_(angle_sigma_rad),
      time_sigma_s_(time_sigma_s),
      tolerance_(tolerance) {}

std::vector<std::string> RecordedWalkData::names() const {
  std::vector<std::string> n;
  for (const MeanStep& m : walk_.legs) {
    const std::string leg = std::string(legName(m.stance)) + "-stance/";
    const std::string knee = std::string(legName(otherLeg(m.stance))) + "_knee@";
    const std::vector<double> phases = phasePoints(m.hip_rad.size());
    for (double p : phases) n.push_back(leg + "hip@" + formatNumber(p, 4));
    for (double p : phases) n.push_back(leg + knee + formatNumber(p, 4));
    n.push_back(leg + "duration");
  }
  return n;
}

// In names()' order: per recorded stance leg, the hip, the swing knee, the duration.
std::vector<double> RecordedWalkData::values(const std::vector<MeanStep>& legs) const {
  std::vector<double> v;
  for (const MeanStep& recorded : walk_.legs) {
    auto it = std::find_if(legs.begin(), legs.end(),
                           [&](const MeanStep& m) { return m.stance == recorded.stance; });
    if (it == legs.end()) return {};
    v.insert(v.end(), it->hip_rad.begin(), it->hip_rad.end());
    v.insert(v.end(), it->swing_knee_rad.begin(), it->swing_knee_rad.end());
    v.push_back(it->duration_s);
  }
  return v;
}

std::vector<double> RecordedWalkData::targets() const { return values(walk_.legs); }

std::vector<double> RecordedWalkData::simulated(const GaitModel& model,
                                                const LimitCycle& cycle) const {
  const size_t points = walk_.legs.empty() ? 0 : walk_.legs.front().hip_rad.size();
  std::vector<double> v = values(simulatedStride(model, cycle, points, tolerance_));
  if (v.empty()) v.assign(size(), std::numeric_limits<double>::quiet_NaN());
  return v;
}

bool RecordedWalkData::residuals(const GaitModel& model, const LimitCycle& cycle,
                                 double* out) const {
  const std::vector<double> sim = simulated(model, cycle), rec = targets();
  size_t i = 0;
  for (const MeanStep& m : walk_.legs) {
    const size_t angles = 2 * m.hip_rad.size();
    for (size_t j = 0; j <= angles; ++j, ++i) {
      out[i] = (sim[i] - rec[i]) / (j < angles ? angle_sigma_rad_ : time_sigma_s_);
      if (!std::isfinite(out[i])) return false;
    }
  }
  return true;
}

void setJointStateReader(JointStateReader r) {
  std::lock_guard<std::mutex> lock(reader_mutex);
  reader() = std::move(r);
}

std::vector<JointSample> readJointStates(const std::string& path, const std::string& topic) {
  JointStateReader r;
  {
    std::lock_guard<std::mutex> lock(reader_mutex);
    r = reader();
  }
  if (!r) throw std::runtime_error("--bag: this build of walker_analysis cannot read bags");
  return r(path, topic);
}

}  // namespace analysis
}  // namespace walker_sim

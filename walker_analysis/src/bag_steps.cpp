// The steps of a recorded walk from its gait events or from its joint angles.
#include "walker_analysis/bag_steps.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "walker_sim/constants.h"

namespace walker_sim {
namespace analysis {
namespace {
GaitEventReader& eventReader() {
  static GaitEventReader r;
  return r;
}
std::mutex event_reader_mutex;
}  // namespace

void setGaitEventReader(GaitEventReader r) {
  std::lock_guard<std::mutex> lock(event_reader_mutex);
  eventReader() = std::move(r);
}

std::vector<RecordedHeelStrike> readGaitEvents(const std::string& path, const std::string& topic) {
  GaitEventReader r;
  {
    std::lock_guard<std::mutex> lock(event_reader_mutex);
    r = eventReader();
  }
  if (!r) throw std::runtime_error("--bag: this build of walker_analysis cannot read bags");
  return r(path, topic);
}

double footDistance(const WalkerModel& model, Leg stance, double hip_rad) {
  // The stance thigh upright (the distance does not depend on it); jointAngles' hip in reverse,
  // the swing knee on its stopper as the stance knee is (closed_loop.cpp).
  const double theta1 = kPi;
  const double theta2 = stance == Leg::kInner ? -hip_rad : hip_rad;
  const double theta3 = theta2 - model.parameters().leg(otherLeg(stance)).knee_offset_rad;
  return model.swingTipPosition(stance, Vector3(theta1, theta2, theta3)).norm();
}

std::vector<StepRecord> stepsOfEvents(const std::vector<RecordedHeelStrike>& events) {
  std::vector<StepRecord> out;
  for (const RecordedHeelStrike& e : events) {
    StepRecord r;
    r.step_index = static_cast<int>(out.size());
    r.stance = e.stance_before;
    r.start_time_s = e.t_s - e.step_duration_s;
    r.duration_s = e.step_duration_s;
    r.length_m = e.step_length_m;
    r.mean_velocity_mps = r.duration_s > 0.0 ? r.length_m / r.duration_s : 0.0;
    out.push_back(r);
  }
  return out;
}

std::vector<StepRecord> stepsOfJointStates(const std::vector<JointSample>& samples,
                                           const std::vector<HeelStrike>& hs,
                                           const WalkerModel& model) {
  std::vector<StepRecord> out;
  for (size_t k = 1; k < hs.size(); ++k) {
    StepRecord r;
    r.step_index = static_cast<int>(out.size());
    r.stance = hs[k - 1].stance;
    r.start_time_s = hs[k - 1].t_s;
    r.duration_s = hs[k].t_s - hs[k - 1].t_s;
    const JointSample at = walker_control::interpolateSample(samples, hs[k].t_s);
    r.length_m = footDistance(model, r.stance, at.hip_rad);
    r.mean_velocity_mps = r.duration_s > 0.0 ? r.length_m / r.duration_s : 0.0;
    // No absolute angle in the encoders: the paper's input energy (|theta2' T2|) is unknown.
    r.input_energy_paper_j = kNotANumber;
    out.push_back(r);
  }
  return out;
}

std::vector<StepRecord> steadySteps(const std::vector<StepRecord>& steps, size_t skip) {
  size_t first = std::min(skip, steps.size() / 2);
  if ((steps.size() - first) % 2 == 1) ++first;
  return std::vector<StepRecord>(steps.begin() + static_cast<long>(first), steps.end());
}

}  // namespace analysis
}  // namespace walker_sim

// A recorded walk's heel strikes and mean steps, from the encoder angles alone.
#include "walker_analysis/recorded_walk.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "walker_analysis/report.h"

namespace walker_sim {
namespace analysis {
namespace {
double kneeOf(const JointSample& s, Leg leg) {
  return leg == Leg::kInner ? s.inner_knee_rad : s.outer_knee_rad;
}

double spread(const std::vector<double>& v, double mean) {
  if (v.size() < 2) return 0.0;
  double s = 0.0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// The mean step of `stance` over the steps [hs[k], hs[k+1]) from k = skip on.
MeanStep meanStep(const std::vector<JointSample>& s, const std::vector<HeelStrike>& hs, Leg stance,
                  double locked_swing_knee, const RecordedWalkOptions& o) {
  MeanStep m;
  m.stance = stance;
  const std::vector<double> phases = phasePoints(o.phase_points);
  std::vector<std::vector<double>> hips(phases.size()), knees(phases.size());
  std::vector<double> durations;
  for (size_t k = o.skip_steps; k + 1 < hs.size(); ++k) {
    if (hs[k].stance != stance) continue;
    const double t0 = hs[k].t_s, duration = hs[k + 1].t_s - t0;
    durations.push_back(duration);
    for (size_t j = 0; j < phases.size(); ++j) {
      const JointSample x = walker_control::interpolateSample(s, t0 + phases[j] * duration);
      hips[j].push_back(x.hip_rad);
      knees[j].push_back(kneeOf(x, otherLeg(stance)) - locked_swing_knee);
    }
  }
  m.steps = durations.size();
  m.duration_s = mean(durations);
  m.duration_spread_s = spread(durations, m.duration_s);
  for (size_t j = 0; j < phases.size(); ++j) {
    m.hip_rad.push_back(mean(hips[j]));
    m.swing_knee_rad.push_back(mean(knees[j]));
    m.hip_spread_rad.push_back(spread(hips[j], m.hip_rad.back()));
    m.swing_knee_spread_rad.push_back(spread(knees[j], m.swing_knee_rad.back()));
  }
  return m;
}
}  // namespace

std::vector<double> phasePoints(size_t count) {
  std::vector<double> p;
  for (size_t j = 0; j < count; ++j)
    p.push_back((static_cast<double>(j) + 0.5) / static_cast<double>(count));
  return p;
}

std::vector<HeelStrike> detectHeelStrikes(const std::vector<JointSample>& samples,
                                          const HeelStrikeOptions& o) {
  std::vector<HeelStrike> out;
  for (const walker_control::DetectedHeelStrike& h : walker_control::locateHeelStrikes(samples, o))
    out.push_back(
        {h.t_s, h.new_swing == walker_control::SwingLeg::kInner ? Leg::kOuter : Leg::kInner});
  return out;
}

size_t sortByStampDroppingRepeats(std::vector<JointSample>* samples) {
  std::stable_sort(samples->begin(), samples->end(),
                   [](const JointSample& a, const JointSample& b) { return a.t_s < b.t_s; });
  const size_t read = samples->size();
  samples->erase(
      std::unique(samples->begin(), samples->end(),
                  [](const JointSample& a, const JointSample& b) { return a.t_s == b.t_s; }),
      samples->end());
  return read - samples->size();
}

RecordedWalk analyseRecordedWalk(std::vector<JointSample> samples, const RecordedWalkOptions& o) {
  // A driver publishes a state twice now and then (the same stamp): the first one is kept.
  RecordedWalk walk;
  walk.repeated_stamps = sortByStampDroppingRepeats(&samples);
  walk.duration_s = samples.size() > 1 ? samples.back().t_s - samples.front().t_s : 0.0;
  const std::vector<HeelStrike> hs = detectHeelStrikes(samples, o.heel_strikes);
  walk.heel_strikes = hs.size();
  const KneeLockedReadings locked = lockedReadings(samples);
  size_t counts[2] = {0, 0};
  for (Leg leg : {Leg::kInner, Leg::kOuter}) {
    const double swing_locked = otherLeg(leg) == Leg::kInner ? locked.inner_rad : locked.outer_rad;
    MeanStep m = meanStep(samples, hs, leg, swing_locked, o);
    counts[leg == Leg::kInner ? 0 : 1] = m.steps;
    if (m.steps > 0) walk.legs.push_back(std::move(m));
  }
  if (counts[0] < o.min_steps_per_leg || counts[1] < o.min_steps_per_leg)
    throw std::invalid_argument(
        "found " + std::to_string(hs.size()) + " heel strikes in " +
        formatNumber(walk.duration_s, 4) + " s of joint states; need at least " +
        std::to_string(o.min_steps_per_leg) + " steps with each leg standing after --skip-steps " +
        std::to_string(o.skip_steps) + " (got " + std::to_string(counts[0]) + " inner, " +
        std::to_string(counts[1]) + " outer)");
  return walk;
}

}  // namespace analysis
}  // namespace walker_sim

// A recorded walk's heel strikes and mean steps, from the encoder angles alone.
#include "walker_analysis/recorded_walk.h"

#include <Eigen/QR>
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

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The weighted squared misfit of the impact at t_hs: the hip a cubic on each side of t_hs
// (continuous there, its rate free to jump) over the samples [begin, hip_end), the new swing
// knee (relative to its locked reading) 0 before and a cubic from 0 after over [begin, knee_end).
double impactMisfit(const std::vector<JointSample>& s, size_t begin, size_t hip_end,
                    size_t knee_end, Leg swing, double locked, double t_hs,
                    const HeelStrikeOptions& o) {
  const double scale = 1.0 / o.window_before_s;  // tau in units of the window: conditioning
  auto tau = [&](size_t i) { return (s[i].t_s - t_hs) * scale; };
  const Eigen::Index n_hip = static_cast<Eigen::Index>(hip_end - begin);
  const Eigen::Index n_knee = static_cast<Eigen::Index>(knee_end - begin);
  Eigen::MatrixXd hip(n_hip, 7), knee(n_knee, 3);
  Eigen::VectorXd hip_y(n_hip), knee_y(n_knee);
  for (Eigen::Index r = 0; r < n_hip; ++r) {
    const double x = tau(begin + static_cast<size_t>(r));
    const double b = std::min(x, 0.0), a = std::max(x, 0.0);
    hip.row(r) << 1.0, b, b * b, b * b * b, a, a * a, a * a * a;
    hip_y[r] = s[begin + static_cast<size_t>(r)].hip_rad;
  }
  for (Eigen::Index r = 0; r < n_knee; ++r) {
    const double a = std::max(tau(begin + static_cast<size_t>(r)), 0.0);
    knee.row(r) << a, a * a, a * a * a;
    knee_y[r] = kneeOf(s[begin + static_cast<size_t>(r)], swing) - locked;
  }
  const Eigen::VectorXd hip_fit = hip * hip.colPivHouseholderQr().solve(hip_y);
  const Eigen::VectorXd knee_fit = knee * knee.colPivHouseholderQr().solve(knee_y);
  const double hip_var = o.hip_resolution_rad * o.hip_resolution_rad / 12.0;
  const double knee_var = o.knee_resolution_rad * o.knee_resolution_rad / 12.0;
  return (hip_fit - hip_y).squaredNorm() / hip_var + (knee_fit - knee_y).squaredNorm() / knee_var;
}

// The first sample at or after t.
size_t sampleIndexAt(const std::vector<JointSample>& s, double t) {
  return static_cast<size_t>(
      std::lower_bound(s.begin(), s.end(), t,
                       [](const JointSample& a, double b) { return a.t_s < b; }) -
      s.begin());
}

// The impact time before the first flexed sample `first` of the swing knee: the least misfit on
// a 0.5 ms grid, then on a 0.02 ms grid around it. NaN when the windows leave the samples.
double locateImpact(const std::vector<JointSample>& s, size_t first, Leg swing, double locked,
                    const HeelStrikeOptions& o) {
  const double tc = s[first].t_s;
  const double after = std::max(o.hip_window_after_s, o.knee_window_after_s);
  if (s.front().t_s > tc - o.window_before_s || s.back().t_s < tc + after)
    return std::numeric_limits<double>::quiet_NaN();
  const size_t begin = sampleIndexAt(s, tc - o.window_before_s);
  const size_t hip_end = sampleIndexAt(s, tc + o.hip_window_after_s);
  const size_t knee_end = sampleIndexAt(s, tc + o.knee_window_after_s);
  const double earliest = tc - 0.75 * o.window_before_s;
  auto best = [&](double from, double to, double step) {
    double best_t = to, best_cost = std::numeric_limits<double>::infinity();
    for (double t = to; t >= from - 1e-12; t -= step) {
      const double cost = impactMisfit(s, begin, hip_end, knee_end, swing, locked, t, o);
      if (cost < best_cost) best_cost = cost, best_t = t;
    }
    return best_t;
  };
  const double coarse = best(earliest, tc, 0.5e-3);
  return best(std::max(coarse - 0.5e-3, earliest), std::min(coarse + 0.5e-3, tc), 0.02e-3);
}

// Linear interpolation of the samples at t (clamped to their span).
JointSample sampleAt(const std::vector<JointSample>& s, double t) {
  auto it = std::lower_bound(s.begin(), s.end(), t,
                             [](const JointSample& a, double b) { return a.t_s < b; });
  if (it == s.begin()) return s.front();
  if (it == s.end()) return s.back();
  const JointSample &b = *it, &a = *(it - 1);
  const double w = b.t_s > a.t_s ? (t - a.t_s) / (b.t_s - a.t_s) : 0.0;
  return {t, a.hip_rad + w * (b.hip_rad - a.hip_rad),
          a.inner_knee_rad + w * (b.inner_knee_rad - a.inner_knee_rad),
          a.outer_knee_rad + w * (b.outer_knee_rad - a.outer_knee_rad)};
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
      const JointSample x = sampleAt(s, t0 + phases[j] * duration);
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

KneeLockedReadings lockedReadings(const std::vector<JointSample>& samples) {
  std::vector<double> inner, outer;
  for (const JointSample& s : samples) {
    inner.push_back(s.inner_knee_rad);
    outer.push_back(s.outer_knee_rad);
  }
  return {median(inner), median(outer)};
}

std::vector<HeelStrike> detectHeelStrikes(const std::vector<JointSample>& samples,
                                          const HeelStrikeOptions& o) {
  std::vector<HeelStrike> out;
  if (samples.empty()) return out;
  const KneeLockedReadings locked = lockedReadings(samples);
  const double locked_of[2] = {locked.inner_rad, locked.outer_rad};
  const double on_stopper = 0.5 * o.knee_resolution_rad;
  bool flexed[2] = {true, true};  // a flexion under way at the start has no onset in the data
  for (size_t i = 0; i < samples.size(); ++i) {
    for (Leg leg : {Leg::kInner, Leg::kOuter}) {
      const int l = leg == Leg::kInner ? 0 : 1;
      const double rel = kneeOf(samples[i], leg) - locked_of[l];
      if (flexed[l]) {
        flexed[l] = rel > on_stopper;
        continue;
      }
      if (rel <= o.flexed_above_rad) continue;
      flexed[l] = true;
      size_t first = i;  // the first sample off the stopper
      while (first > 0 && kneeOf(samples[first - 1], leg) - locked_of[l] > on_stopper) --first;
      const double t = locateImpact(samples, first, leg, locked_of[l], o);
      if (std::isfinite(t)) out.push_back({t, otherLeg(leg)});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const HeelStrike& a, const HeelStrike& b) { return a.t_s < b.t_s; });
  return out;
}

RecordedWalk analyseRecordedWalk(std::vector<JointSample> samples, const RecordedWalkOptions& o) {
  // A driver publishes a state twice now and then (the same stamp): the first one is kept.
  std::stable_sort(samples.begin(), samples.end(),
                   [](const JointSample& a, const JointSample& b) { return a.t_s < b.t_s; });
  const size_t read = samples.size();
  samples.erase(
      std::unique(samples.begin(), samples.end(),
                  [](const JointSample& a, const JointSample& b) { return a.t_s == b.t_s; }),
      samples.end());
  RecordedWalk walk;
  walk.repeated_stamps = read - samples.size();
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

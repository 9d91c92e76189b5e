// Heel strikes (a least-squares fit locating each impact) and knee strikes from the encoders.
#include "walker_control/gait_detection.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

namespace walker_control {
namespace {
double kneeOf(const JointSample& s, SwingLeg leg) {
  return leg == SwingLeg::kInner ? s.inner_knee_rad : s.outer_knee_rad;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The weighted squared misfit of the impact at t_hs: the hip a cubic on each side of t_hs
// (continuous there, its rate free to jump) over the samples [begin, hip_end), the new swing
// knee (relative to its locked reading) 0 before and a cubic from 0 after over [begin, knee_end).
double impactMisfit(const std::deque<JointSample>& s, size_t begin, size_t hip_end, size_t knee_end,
                    SwingLeg swing, double locked, double t_hs, const HeelStrikeOptions& o) {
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
size_t sampleIndexAt(const std::deque<JointSample>& s, double t) {
  return static_cast<size_t>(
      std::lower_bound(s.begin(), s.end(), t,
                       [](const JointSample& a, double b) { return a.t_s < b; }) -
      s.begin());
}

double afterWindow(const HeelStrikeOptions& o) {
  return std::max(o.hip_window_after_s, o.knee_window_after_s);
}
}  // namespace

KneeLockedReadings lockedReadings(const std::vector<JointSample>& samples) {
  std::vector<double> inner, outer;
  for (const JointSample& s : samples) {
    inner.push_back(s.inner_knee_rad);
    outer.push_back(s.outer_knee_rad);
  }
  return {median(inner), median(outer)};
}

GaitEventDetector::GaitEventDetector(const KneeLockedReadings& locked,
                                     const HeelStrikeOptions& options, double history_s)
    : locked_(locked),
      options_(options),
      // Never shorter than a fit's windows.
      history_s_(std::max(history_s, 2.0 * (options.window_before_s + afterWindow(options)))) {}

void GaitEventDetector::reset() { *this = GaitEventDetector(locked_, options_, history_s_); }

// The impact time before the first flexed sample `first` of the swing knee: the least misfit on
// a 0.5 ms grid, then on a 0.02 ms grid around it. NaN when the windows leave the samples.
double GaitEventDetector::locate(std::size_t first, SwingLeg swing) const {
  const HeelStrikeOptions& o = options_;
  const std::deque<JointSample>& s = buffer_;
  const double locked = swing == SwingLeg::kInner ? locked_.inner_rad : locked_.outer_rad;
  const double tc = at(first).t_s;
  if (first_t_s_ > tc - o.window_before_s || s.back().t_s < tc + afterWindow(o))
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

void GaitEventDetector::add(const JointSample& sample,
                            std::vector<DetectedHeelStrike>* heel_strikes,
                            std::vector<DetectedKneeStrike>* knee_strikes) {
  if (count_ == 0) first_t_s_ = sample.t_s;
  const std::size_t i = count_++;
  buffer_.push_back(sample);
  const double on_stopper = 0.5 * options_.knee_resolution_rad;
  for (SwingLeg leg : {SwingLeg::kInner, SwingLeg::kOuter}) {
    const int l = index(leg);
    const double rel = kneeOf(sample, leg) - (l == 0 ? locked_.inner_rad : locked_.outer_rad);
    // The current run of samples off the stopper (the flexion's first sample).
    const bool off = rel > on_stopper;
    if (off && !off_stopper_[l]) off_since_[l] = i;
    off_stopper_[l] = off;
    if (flexed_[l]) {
      flexed_[l] = off;
      if (!flexed_[l] && onset_seen_[l] && knee_strikes != nullptr)
        knee_strikes->push_back({sample.t_s, leg});
      continue;
    }
    if (rel <= options_.flexed_above_rad) continue;
    flexed_[l] = true;
    onset_seen_[l] = true;
    if (off_since_[l] >= dropped_) pending_.push_back({off_since_[l], leg});
  }
  // The flexions whose fit windows have passed.
  const double after = afterWindow(options_);
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (!(sample.t_s >= at(it->first).t_s + after)) {
      ++it;
      continue;
    }
    const double t = locate(it->first, it->leg);
    if (std::isfinite(t) && heel_strikes != nullptr)
      heel_strikes->push_back({t, it->leg, it->first});
    it = pending_.erase(it);
  }
  trim();
}

void GaitEventDetector::trim() {
  if (std::isinf(history_s_)) return;
  const double newest = buffer_.back().t_s;
  double keep_from = newest;
  for (int l = 0; l < 2; ++l)
    if (off_stopper_[l] && !flexed_[l] && off_since_[l] >= dropped_)
      keep_from = std::min(keep_from, at(off_since_[l]).t_s);
  for (const Pending& p : pending_) keep_from = std::min(keep_from, at(p.first).t_s);
  keep_from = std::max(keep_from - options_.window_before_s, newest - history_s_);
  while (buffer_.size() > 1 && buffer_.front().t_s < keep_from) {
    buffer_.pop_front();
    ++dropped_;
  }
}

std::vector<DetectedHeelStrike> locateHeelStrikes(const std::vector<JointSample>& samples,
                                                  const HeelStrikeOptions& o) {
  std::vector<DetectedHeelStrike> out;
  if (samples.empty()) return out;
  GaitEventDetector detector(lockedReadings(samples), o);
  for (const JointSample& s : samples) detector.add(s, &out, nullptr);
  std::sort(out.begin(), out.end(),
            [](const DetectedHeelStrike& a, const DetectedHeelStrike& b) { return a.t_s < b.t_s; });
  return out;
}

}  // namespace walker_control

// Heel strikes and knee strikes from the encoder angles alone (ROS-free: the controller's
// estimator walker_gait_estimator and walker_analysis fit --bag share this one implementation).
//
// Heel strikes: the plastic impact swaps the legs' roles, the new swing knee leaves its stopper at
// once (its rate jumps from 0) and the hip rate jumps. Neither the hip angle's extremum (it comes
// ms to tens of ms before the impact) nor the knee's first count is the impact itself: each knee
// flexion's onset is located by a least-squares fit around it of the hip angle (a cubic on each
// side, continuous, with a kink at the impact) and of the new swing knee (on its stopper before,
// a cubic after), weighted by the encoders' resolution. The fit needs the samples up to
// knee_window_after_s past the first sample off the stopper: a stream's heel strike is known that
// much later, stamped with the located impact time.
//
// Knee strikes: the swing knee back on its stopper (within half a count of its locked reading)
// after a flexion whose onset was seen.
//
// Knees are read relative to their locked reading: the driver zeroes the knee encoders with the
// knees on their stoppers and reports that pose as the URDF's stopper angle.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "walker_control/self_excitation_law.h"

namespace walker_control {
// One /joint_states sample: hip = inner thigh - outer thigh, the knees (URDF joint angles).
struct JointSample {
  double t_s = 0.0;
  double hip_rad = 0.0, inner_knee_rad = 0.0, outer_knee_rad = 0.0;
};

// The encoders' resolution (the robot's: 100000 counts per hip turn, 4000 per knee turn),
// weighting the hip and knee in the heel-strike fit.
struct HeelStrikeOptions {
  double hip_resolution_rad = 6.283185307179586e-5;
  double knee_resolution_rad = 1.5707963267948966e-3;
  double flexed_above_rad = 0.02;  // a knee this far off its locked reading is flexing
  // The fit's samples around the first sample off the stopper: the hip's before and after it,
  // the knee's after it (longer: a knee that leaves its stopper slowly reads 0 for ~15 ms).
  double window_before_s = 0.04, hip_window_after_s = 0.04, knee_window_after_s = 0.08;
};

// The locked reading of each knee.
struct KneeLockedReadings {
  double inner_rad = 0.0, outer_rad = 0.0;
};
// The median of each knee's readings (a knee is locked more than half of the time).
KneeLockedReadings lockedReadings(const std::vector<JointSample>& samples);

struct DetectedHeelStrike {
  double t_s = 0.0;                       // the located impact
  SwingLeg new_swing = SwingLeg::kInner;  // the leg whose knee flexes: the other one stands
  std::size_t first_flexed_sample = 0;    // the first sample off the stopper (index in the stream)
};

struct DetectedKneeStrike {
  double t_s = 0.0;  // the first sample back on the stopper
  SwingLeg swing = SwingLeg::kInner;
};

// The detector on a stream of samples in time order (equal stamps allowed; the caller refuses
// earlier and non-finite ones: walker_control::GaitEstimator does).
// A heel strike is reported once the sample at knee_window_after_s (hip_window_after_s, if later)
// past its knee's first flexed sample has come in; a knee strike when its sample comes in.
class GaitEventDetector {
 public:
  // history_s: how far back the samples of a pending flexion are kept (a knee held just off its
  // stopper for longer loses its onset); infinite: every sample (the batch form).
  GaitEventDetector(const KneeLockedReadings& locked, const HeelStrikeOptions& options,
                    double history_s = std::numeric_limits<double>::infinity());

  void add(const JointSample& sample, std::vector<DetectedHeelStrike>* heel_strikes,
           std::vector<DetectedKneeStrike>* knee_strikes);
  void reset();

  const KneeLockedReadings& locked() const { return locked_; }
  const HeelStrikeOptions& options() const { return options_; }
  // Whether `leg`'s knee is flexing (off its stopper since an onset, or since the stream began).
  bool flexed(SwingLeg leg) const { return flexed_[index(leg)]; }
  std::size_t samples() const { return count_; }
  // The samples kept (the last one is the newest); heel strikes' times lie within them.
  const std::deque<JointSample>& recent() const { return buffer_; }

 private:
  struct Pending {
    std::size_t first;  // stream index of the first flexed sample
    SwingLeg leg;
  };
  static int index(SwingLeg leg) { return leg == SwingLeg::kInner ? 0 : 1; }
  double locate(std::size_t first, SwingLeg leg) const;
  const JointSample& at(std::size_t stream_index) const { return buffer_[stream_index - dropped_]; }
  void trim();

  KneeLockedReadings locked_;
  HeelStrikeOptions options_;
  double history_s_;
  std::deque<JointSample> buffer_;
  std::size_t dropped_ = 0;  // stream index of buffer_.front()
  std::size_t count_ = 0;
  double first_t_s_ = 0.0;
  bool flexed_[2] = {true, true};  // a flexion under way at the start has no onset in the data
  bool onset_seen_[2] = {false, false};
  bool off_stopper_[2] = {false, false};
  std::size_t off_since_[2] = {0, 0};  // the first sample of the current run off the stopper
  std::vector<Pending> pending_;
};

// Every heel strike after the first knee flexion, in time order, of a whole recording (samples in
// time order): the stream detector on every sample with the median locked readings.
std::vector<DetectedHeelStrike> locateHeelStrikes(
    const std::vector<JointSample>& samples,
    const HeelStrikeOptions& options = HeelStrikeOptions());

// Linear interpolation of samples in time order (a std::vector or std::deque of JointSample) at
// t_s, clamped to their span; samples not empty.
template <typename Samples>
JointSample interpolateSample(const Samples& s, double t_s) {
  auto it = std::lower_bound(s.begin(), s.end(), t_s,
                             [](const JointSample& a, double b) { return a.t_s < b; });
  if (it == s.begin()) return s.front();
  if (it == s.end()) return s.back();
  const JointSample &b = *it, &a = *(it - 1);
  const double w = b.t_s > a.t_s ? (t_s - a.t_s) / (b.t_s - a.t_s) : 0.0;
  return {t_s, a.hip_rad + w * (b.hip_rad - a.hip_rad),
          a.inner_knee_rad + w * (b.inner_knee_rad - a.inner_knee_rad),
          a.outer_knee_rad + w * (b.outer_knee_rad - a.outer_knee_rad)};
}

}  // namespace walker_control

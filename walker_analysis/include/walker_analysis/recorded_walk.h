// A recorded walk as fit data: the joint angles the robot's encoders give (/joint_states of the
// driver or the simulator: no ground truth), cut into steps at the heel strikes found in them,
// each step resampled at normalized phases, the mean step per stance leg compared with the model's
// limit cycle (two steps simulated from LimitCycle::start).
//
// Heel strikes from the encoders alone: walker_control/gait_detection.h (the estimator's too).
//
// Knee calibration: the driver zeroes the knee encoders with the knees on their stoppers and
// reports that pose as the URDF's stopper angle, so a knee stopper that differs from the URDF's
// is not seen in the locked knee angle. Knees are therefore compared relative to their locked
// value: the recorded knee minus its locked reading (the median reading), the simulated knee
// minus the model's stopper (-phi_off). The hip angle is absolute.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "walker_analysis/fit.h"
#include "walker_control/gait_detection.h"

namespace walker_sim {
namespace analysis {
// The samples, the encoders' resolution and the detector: walker_control/gait_detection.h.
using walker_control::HeelStrikeOptions;
using walker_control::JointSample;
using walker_control::KneeLockedReadings;
using walker_control::lockedReadings;

struct HeelStrike {
  double t_s = 0.0;
  Leg stance = Leg::kInner;  // the leg standing after it (the other knee flexes)
};

// The samples in time order, a state published twice (the same stamp) kept once, the first;
// returns how many were dropped.
size_t sortByStampDroppingRepeats(std::vector<JointSample>* samples);

// Every heel strike after the first knee flexion, in time order (walker_control's
// locateHeelStrikes). Samples in time order.
std::vector<HeelStrike> detectHeelStrikes(const std::vector<JointSample>& samples,
                                          const HeelStrikeOptions& options = HeelStrikeOptions());

// The mean step of one stance leg: at phase (j + 0.5) / P of the step, the hip and the swing
// knee relative to its locked value; the mean duration; the spreads (standard deviations).
struct MeanStep {
  Leg stance = Leg::kInner;
  size_t steps = 0;
  std::vector<double> hip_rad, swing_knee_rad, hip_spread_rad, swing_knee_spread_rad;
  double duration_s = 0.0, duration_spread_s = 0.0;
};

struct RecordedWalkOptions {
  size_t skip_steps = 4;  // the first steps after the first heel strike (the transient)
  size_t phase_points = 40;
  size_t min_steps_per_leg = 2;
  HeelStrikeOptions heel_strikes;
};

struct RecordedWalk {
  double duration_s = 0.0;     // of the samples
  size_t repeated_stamps = 0;  // samples dropped: the stamp of one before them
  size_t heel_strikes = 0;
  std::vector<MeanStep> legs;  // one per stance leg present, inner first
};

// The samples in time order (a repeated stamp: the first sample kept). Throws
// std::invalid_argument naming what is wrong (too few steps).
RecordedWalk analyseRecordedWalk(std::vector<JointSample> samples,
                                 const RecordedWalkOptions& options);

std::vector<double> phasePoints(size_t count);  // (j + 0.5) / count

// The model's stride from its limit cycle: two steps from LimitCycle::start (the inner leg
// standing first), the same phases. Empty when a step does not end in a heel strike.
std::vector<MeanStep> simulatedStride(const GaitModel& model, const LimitCycle& cycle,
                                      size_t phase_points, double tolerance = 1e-10);

// Residuals, per stance leg present: (simulated - recorded) / angle_sigma of the hip and the
// swing knee at each phase, and (simulated - recorded) / time_sigma of the step's duration.
class RecordedWalkData : public FitData {
 public:
  RecordedWalkData(RecordedWalk walk, double angle_sigma_rad, double time_sigma_s,
                   double tolerance = 1e-10);
  std::vector<std::string> names() const override;
  bool residuals(const GaitModel& model, const LimitCycle& cycle, double* out) const override;
  std::vector<double> simulated(const GaitModel& model, const LimitCycle& cycle) const override;
  std::vector<double> targets() const override;
  bool inSigmaUnits() const override { return true; }
  const RecordedWalk& walk() const { return walk_; }

 private:
  std::vector<double> values(const std::vector<MeanStep>& legs) const;
  RecordedWalk walk_;
  double angle_sigma_rad_, time_sigma_s_, tolerance_;
};

// Reading /joint_states from a file: the bag reader (walker_analysis_bag) is set by the executable,
// so that this library stays ROS-free. Throws std::invalid_argument naming the option or topic.
using JointStateReader =
    std::function<std::vector<JointSample>(const std::string& path, const std::string& topic)>;
void setJointStateReader(JointStateReader reader);
std::vector<JointSample> readJointStates(const std::string& path, const std::string& topic);

}  // namespace analysis
}  // namespace walker_sim

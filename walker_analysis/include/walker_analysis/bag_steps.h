// The steps of a recorded walk, as walker_bag_report and `walker_analysis bag-steps` see them:
// from the bag's gait events (/walker/gait_event: the simulator's, or the gait estimator's on
// the robot) when it has heel strikes, else from its /joint_states alone, cut at the heel
// strikes walker_control's detector finds in them (recorded_walk.h: the one detector, also
// `fit --bag`'s and the gait estimator's). Each step's length then is the distance between the
// feet at its heel strike, from the recorded hip angle with both knees on their stoppers (the
// model's geometry). The figures over the steady steps: gait_statistics.h's stepStatistics.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "walker_analysis/gait_statistics.h"
#include "walker_analysis/model_options.h"
#include "walker_analysis/recorded_walk.h"

namespace walker_sim {
namespace analysis {
// A heel strike as a GaitEvent records it.
struct RecordedHeelStrike {
  double t_s = 0.0;
  Leg stance_before = Leg::kInner;
  double step_length_m = 0.0, step_duration_s = 0.0;
};

// The heel strikes of /walker/gait_event (type HEEL_STRIKE) in a bag, none when the bag has no
// such topic. Set by the executable (walker_analysis_bag's readGaitEventsBag), as the joint-state
// reader is; throws std::invalid_argument naming --bag and the topic.
using GaitEventReader = std::function<std::vector<RecordedHeelStrike>(const std::string& path,
                                                                      const std::string& topic)>;
void setGaitEventReader(GaitEventReader reader);
std::vector<RecordedHeelStrike> readGaitEvents(const std::string& path, const std::string& topic);

// The distance between the feet with the hip at `hip_rad` (the URDF's hip joint) and both knees
// on their stoppers, `stance` standing: the step length of a heel strike at that hip angle.
double footDistance(const WalkerModel& model, Leg stance, double hip_rad);

// One step per heel strike of the events (stance leg before it, length and duration as
// recorded), start times from the durations.
std::vector<StepRecord> stepsOfEvents(const std::vector<RecordedHeelStrike>& events);
// One step between each two consecutive detected heel strikes (the samples in time order): its
// stance leg, its duration, its length footDistance() at the hip angle at its end.
std::vector<StepRecord> stepsOfJointStates(const std::vector<JointSample>& samples,
                                           const std::vector<HeelStrike>& heel_strikes,
                                           const WalkerModel& model);

// walker_bag_report's steady steps: after min(skip, steps / 2) steps, whole periods (one more
// dropped at the start when an odd number is left).
std::vector<StepRecord> steadySteps(const std::vector<StepRecord>& steps, size_t skip);

}  // namespace analysis
}  // namespace walker_sim

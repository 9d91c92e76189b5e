// bag-steps: the steps of a recorded walk and their figures (walker_bag_report's, for a bag
// without gait events): from /walker/gait_event's heel strikes when the bag has them, else
// from /joint_states alone through walker_control's heel-strike detector.
#include <algorithm>
#include <cmath>

#include "command_parts.h"
#include "walker_analysis/bag_steps.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/fit_command.h"

namespace walker_sim {
namespace analysis {
namespace command {
void bagStepsOptions(OptionParser& p) {
  p.add("bag", "FILE",
        "the recorded walk (a rosbag: the robot's, the emulator's or the simulator's)");
  p.add("joint-states-topic", "TOPIC", "the bag's joint states (hip, inner_knee, outer_knee)",
        "/joint_states");
  p.add("gait-event-topic", "TOPIC", "the bag's gait events (walker_msgs/GaitEvent)",
        "/walker/gait_event");
  p.add("steps-from", "auto|gait_event|joint_states",
        "where the steps come from: the gait events' heel strikes when the bag has any (auto), "
        "or always from the one or the other",
        "auto");
  p.add("skip-steps", "N",
        "transient steps left out of the steady figures (at most half of them; whole periods)",
        "10");
  addModelOptions(p);
  addOutputOptions(p);
}

namespace {
Value legFigures(const std::vector<StepRecord>& steady, Leg leg) {
  size_t n = 0;
  double length = 0.0, duration = 0.0;
  for (const StepRecord& r : steady)
    if (r.stance == leg) {
      ++n;
      length += r.length_m;
      duration += r.duration_s;
    }
  Value v = Value::object();
  v.set("steps", n);
  v.set("step_length_m", n ? length / n : kNotANumber);
  v.set("step_duration_s", n ? duration / n : kNotANumber);
  return v;
}
}  // namespace

Report bagSteps(const OptionParser& p) {
  if (!p.has("bag")) throw UsageError("--bag FILE is required");
  const std::string bag = p.text("bag");
  const std::string from = p.choice("steps-from", "auto", {"auto", "gait_event", "joint_states"});
  const size_t skip = static_cast<size_t>(p.integer("skip-steps", 10, 0, 1000000));
  const std::string js_topic = p.text("joint-states-topic", "/joint_states");
  const std::string ev_topic = p.text("gait-event-topic", "/walker/gait_event");
  const GaitModel model = buildModel(modelSpec(p));
  const WalkerModel walker(model.parameters);

  // The joint states are read in every case: a bag the report cannot read is refused alike.
  std::vector<JointSample> samples = readJointStates(bag, js_topic);
  const std::vector<RecordedHeelStrike> events =
      from == "joint_states" ? std::vector<RecordedHeelStrike>() : readGaitEvents(bag, ev_topic);
  const bool use_events = from == "gait_event" || (from == "auto" && !events.empty());

  const size_t repeated = sortByStampDroppingRepeats(&samples);

  std::vector<StepRecord> steps;
  size_t heel_strikes = 0;
  if (use_events) {
    steps = stepsOfEvents(events);
    heel_strikes = events.size();
  } else {
    const std::vector<HeelStrike> hs = detectHeelStrikes(samples);
    heel_strikes = hs.size();
    steps = stepsOfJointStates(samples, hs, walker);
  }
  const std::vector<StepRecord> steady = steadySteps(steps, skip);
  const StepStatistics s = stepStatistics(steady);

  Report r;
  r.title = "Steps of a recorded walk";
  Value& m = r.summary;
  m.set("bag", bag);
  m.set("source", use_events ? "gait_event" : "joint_states");
  m.set("source_topic", use_events ? ev_topic : js_topic);
  m.set("model", model.name);
  m.set("joint_states", samples.size() + repeated);
  m.set("repeated_stamps", repeated);
  m.set("gait_event_heel_strikes", events.size());
  m.set("heel_strikes", heel_strikes);
  m.set("steps", steps.size());
  m.set("steady_steps", steady.size());
  m.set("skipped_steps", steps.size() - steady.size());
  m.set("skip_steps", skip);
  m.set("period_s", s.period_mean_s);
  m.set("period_min_s", s.period_min_s);
  m.set("period_max_s", s.period_max_s);
  m.set("step_duration_s", s.pairs ? s.period_mean_s / 2.0 : kNotANumber);
  m.set("step_length_m", s.length_mean_m);
  m.set("step_length_min_m", s.length_min_m);
  m.set("step_length_max_m", s.length_max_m);
  m.set("velocity_mps", s.velocity_mps);
  m.set("steady_from_s", steady.empty() ? kNotANumber : steady.front().start_time_s);
  m.set("steady_to_s",
        steady.empty() ? kNotANumber : steady.back().start_time_s + steady.back().duration_s);
  Value legs = Value::object();
  for (Leg leg : {Leg::kInner, Leg::kOuter})
    if (std::any_of(steady.begin(), steady.end(),
                    [&](const StepRecord& x) { return x.stance == leg; }))
      legs.set(legName(leg), legFigures(steady, leg));
  m.set("by_stance_leg", legs);
  // The swing foot's height needs the walker's absolute angle, which encoders do not give.
  m.set("clearance_m", Value());
  m.set("clearance", "not computable from joint angles or gait events (no absolute angle)");
  Table t("recorded_steps", {"step", "stance", "start_s", "duration_s", "length_m", "steady"});
  const size_t first_steady = steps.size() - steady.size();
  for (size_t k = 0; k < steps.size(); ++k)
    t.add({static_cast<unsigned long>(k), legName(steps[k].stance), steps[k].start_time_s,
           steps[k].duration_s, steps[k].length_m, k >= first_steady});
  r.tables.push_back(t);
  r.tables.back().bulk = true;
  r.csv_table = "recorded_steps";
  return r;
}

}  // namespace command

void registerBagStepsCommand() {
  setBagStepsCommand({command::bagStepsOptions, command::bagSteps});
}

}  // namespace analysis
}  // namespace walker_sim

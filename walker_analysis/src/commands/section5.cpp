// section5: Section 5's experiment on the core alone (walker_section5_core's search): from which
// of 672 starts the robot walks on the slope with the hardware controller (the encoders, the phase
// estimator, eq. 10, a 1 ms torque hold) or the ideal one, and its gait.
#include <cmath>

#include "command_parts.h"
#include "walker_analysis/section5.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
constexpr double kStarts = 672;  // section5Starts()
}  // namespace

void section5Options(OptionParser& p) {
  addModelOptions(p);
  p.section(
      "section 5 (defaults here: the robot's walker.urdf, --k 7, --slope-deg 0.8, "
      "--heel-strike-velocity-factor 0.94; theta3 is always eq. (10)'s estimate)");
  p.add("controller", "hardware|ideal",
        "hardware: the encoders, the phase estimator, the law, a 1 ms hold; ideal: the law on "
        "the model's phase",
        "hardware");
  p.add("steps", "N", "the steps each start may walk (at most 1240)", "60");
  const walker_control::PhaseEstimatorConfig knee;
  p.add("knee-free-above", "RAD", "the hardware controller's knee_free_above, [0, 0.5]",
        formatNumber(knee.free_above_rad));
  p.add("knee-locked-below", "RAD", "the hardware controller's knee_locked_below, [0, 0.5]",
        formatNumber(knee.locked_below_rad));
  addOutputOptions(p);
}

Report section5(const OptionParser& p) {
  ModelSpec spec = modelSpec(p);
  if (p.has("theta3"))
    throw UsageError("--theta3: section5 always uses eq. (10)'s estimate, as the robot does");
  if (!p.has("model") && !p.has("urdf")) spec.model = "robot";
  if (std::isnan(spec.value("k"))) spec.set("k", 7.0);
  if (std::isnan(spec.value("slope_deg"))) spec.set("slope_deg", 0.8);
  if (std::isnan(spec.value("heel_strike_velocity_factor")))
    spec.set("heel_strike_velocity_factor", 0.94);
  const bool hardware = p.choice("controller", "hardware", {"hardware", "ideal"}) == "hardware";
  const long max_steps = p.integer("steps", 60, 1, 1000000);
  requireWork(
      kStarts * kSection5StepTime_s * static_cast<double>(max_steps) / kSection5IntegrationStep_s,
      kMaxFixedSteps,
      "--steps " + std::to_string(max_steps) + " x 672 starts x 3 s (a step's time limit) / " +
          formatNumber(kSection5IntegrationStep_s) + " s",
      "RK4 steps", "use fewer --steps");
  walker_control::PhaseEstimatorConfig knee;
  knee.free_above_rad = p.number("knee-free-above", knee.free_above_rad, 0.0, 0.5);
  knee.locked_below_rad = p.number("knee-locked-below", knee.locked_below_rad, 0.0, 0.5);
  if (!(knee.locked_below_rad < knee.free_above_rad))
    throw UsageError("--knee-locked-below " + formatNumber(knee.locked_below_rad) +
                     " must be below --knee-free-above (" + formatNumber(knee.free_above_rad) +
                     " rad)");
  const GaitModel m = buildModel(spec);
  const WalkerModel model(m.parameters);
  const double k = m.control.gain_nm_per_rad;

  Report r;
  r.title = "Section 5 on the core alone: which starts walk, and the gait";
  Table starts("starts", {"step_length_m", "omega_ratio", "stance", "steps", "walks", "stopped",
                          "period_s", "walked_step_length_m", "velocity_mps"});
  starts.bulk = true;
  Table walking("walking", starts.columns);
  int walked = 0, best_steps = -1;
  Section5Outcome best;
  Section5Start best_start;
  for (const Section5Start& start : section5Starts()) {
    const Section5Outcome o =
        runSection5Start(model, k, hardware, knee, start, static_cast<int>(max_steps));
    const bool walks = !o.fell;
    const std::vector<Value> row = {start.step_length_m,
                                    start.omega_ratio,
                                    legName(start.stance),
                                    o.steps,
                                    walks,
                                    o.reason,
                                    o.period_s > 0.0 ? Value(o.period_s) : Value(),
                                    o.period_s > 0.0 ? Value(o.step_m) : Value(),
                                    o.period_s > 0.0 ? Value(o.speed_mps) : Value()};
    starts.add(row);
    if (walks) {
      ++walked;
      walking.add(row);
    }
    if (o.steps > best_steps) {
      best_steps = o.steps;
      best = o;
      best_start = start;
    }
  }
  r.summary.set("model", modelSummary(m));
  r.summary.set("controller", hardware ? "hardware" : "ideal");
  r.summary.set("steps", max_steps);
  r.summary.set("starts_tried", static_cast<int>(kStarts));
  r.summary.set("walking_starts", walked);
  Value longest = Value::object();
  longest.set("steps", best_steps);
  longest.set("step_length_m", best_start.step_length_m);
  longest.set("omega_ratio", best_start.omega_ratio);
  longest.set("stance", legName(best_start.stance));
  longest.set("stopped", best.reason);
  longest.set("period_s", best.period_s > 0.0 ? Value(best.period_s) : Value());
  longest.set("walked_step_length_m", best.period_s > 0.0 ? Value(best.step_m) : Value());
  longest.set("velocity_mps", best.period_s > 0.0 ? Value(best.speed_mps) : Value());
  r.summary.set("longest_walk", longest);
  r.tables.push_back(walking);
  r.tables.push_back(starts);
  r.csv_table = "starts";
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

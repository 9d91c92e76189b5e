// timestep: the paper's fixed-step scheme (2 ms, 0.25 ms) against exact event location (Sections
// 4.1 and 4.2).
#include <algorithm>

#include "command_parts.h"
#include "walker_analysis/gait_statistics.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
struct Scheme {
  std::string name;
  IntegratorKind kind;
  double dt;
  double heel_m = 0.4e-3;
  double knee_rad = 0.007;
};

// The paper's thresholds: 0.4 mm and 0.007 rad for its 2 ms step (Section 4.2); at 0.25 ms it
// reports an accuracy of 0.05 mm and 0.0002 rad (Section 4.1), used here as the finer thresholds.
const std::vector<Scheme>& schemes() {
  static const std::vector<Scheme> s{
      {"exact events, DOPRI5 tol 1e-10", IntegratorKind::kAdaptive, 0.0},
      {"exact events, RK4 0.25 ms", IntegratorKind::kFixedStep, 0.25e-3},
      {"exact events, RK4 2 ms", IntegratorKind::kFixedStep, 2e-3},
      {"paper thresholds 0.4 mm / 0.007 rad, RK4 2 ms", IntegratorKind::kPaperFixedStep, 2e-3},
      {"paper thresholds 0.4 mm / 0.007 rad, RK4 0.25 ms", IntegratorKind::kPaperFixedStep,
       0.25e-3},
      {"paper thresholds 0.05 mm / 0.0002 rad, RK4 0.25 ms", IntegratorKind::kPaperFixedStep,
       0.25e-3, 0.05e-3, 0.0002}};
  return s;
}

struct SchemeRun {
  std::vector<StepRecord> records;  // after the transient
  int steps_walked = 0;
  double heel_min_m = 1e9, heel_max_m = -1e9;  // swing-tip height at the heel strikes
  std::string outcome;
};

SchemeRun runScheme(const GaitModel& model, const Scheme& s, const HybridState& start,
                    int transient, int record) {
  SimulatorOptions so = analysisSimulatorOptions();
  so.integrator.kind = s.kind;
  if (s.dt > 0.0) so.integrator.fixed_step_s = s.dt;
  so.integrator.paper_heel_height_m = s.heel_m;
  so.integrator.paper_knee_angle_rad = s.knee_rad;
  GaitSystem system(model.parameters, model.control, so);
  Simulator& sim = system.simulator();
  const WalkerModel& m = system.model();
  SchemeRun run;
  int& n = run.steps_walked;
  sim.onStep([&](const StepRecord& rec) {
    if (n++ >= transient) run.records.push_back(rec);
  });
  sim.onEvent([&](const GaitEventRecord& e) {
    if (n < transient) return;
    if (e.type == EventType::kHeelStrike) {
      const double h = m.swingTipPosition(e.stance, e.theta_rad).y();
      run.heel_min_m = std::min(run.heel_min_m, h);
      run.heel_max_m = std::max(run.heel_max_m, h);
    }
  });
  sim.reset(start);
  sim.advanceSteps(transient + record, timeLimitOfSteps(so, transient + record));
  run.outcome = sim.stopped() ? eventName(sim.stopReason()) : "walking";
  return run;
}

std::vector<Value> schemeRow(const Scheme& s, const SchemeRun& run, const LimitCycle& exact) {
  const StepStatistics st = stepStatistics(run.records);
  return {s.name,
          s.dt > 0 ? Value(s.dt) : Value(),
          run.outcome,
          run.steps_walked,
          static_cast<int>(run.records.size()),
          st.period_mean_s,
          st.period_min_s,
          st.period_max_s,
          st.length_mean_m,
          st.length_min_m,
          st.length_max_m,
          st.velocity_mps,
          st.power_paper_w,
          run.heel_min_m < 1e8 ? run.heel_min_m : kNotANumber,
          run.heel_max_m > -1e8 ? run.heel_max_m : kNotANumber,
          st.period_mean_s - exact.period_s,
          st.length_mean_m - exact.step_length_m};
}
}  // namespace

void timestepOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("runs");
  p.add("transient", "N", "steps walked from the exact fixed point before recording", "20");
  p.add("steps", "N", "steps recorded", "40");
  addOutputOptions(p);
}

Report timestep(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const int transient = static_cast<int>(p.integer("transient", 20, 0, 100000));
  const int record = static_cast<int>(p.integer("steps", 40, 2, 100000));
  // The fixed-step schemes' RK4 steps: each scheme walks --transient + --steps steps.
  double rk4_steps_per_s = 0.0;
  for (const Scheme& s : schemes())
    if (s.dt > 0.0) rk4_steps_per_s += 1.0 / s.dt;
  const SimulatorOptions so = analysisSimulatorOptions();  // runScheme's time limits
  requireWork(timeLimitOfSteps(so, transient + record) * rk4_steps_per_s, kMaxFixedSteps,
              "(--transient " + std::to_string(transient) + " + --steps " + std::to_string(record) +
                  ")" + timeLimitText(so) + " x " + count(rk4_steps_per_s) +
                  " steps/s (the fixed-step schemes)",
              "RK4 steps", "use fewer --transient or --steps");
  GaitSystem exact(model.parameters, model.control);
  const LimitCycle c = findLimitCycle(exact, LimitCycleOptions());
  if (!c.found) throw std::runtime_error("no limit cycle to start from: " + c.failure);
  Report r;
  r.title = "Time-step sensitivity: the paper's fixed-step scheme against exact event location";
  Table t("schemes", {"scheme", "dt_s", "outcome", "steps_walked", "steps", "period_mean_s",
                      "period_min_s", "period_max_s", "step_length_mean_m", "step_length_min_m",
                      "step_length_max_m", "velocity_mps", "power_paper_w", "heel_height_min_m",
                      "heel_height_max_m", "period_error_s", "step_length_error_m"});
  Table steps("steps", {"scheme", "n", "duration_s", "length_m"});
  steps.bulk = true;
  for (const Scheme& s : schemes()) {
    const SchemeRun run = runScheme(model, s, c.start, transient, record);
    for (size_t i = 0; i < run.records.size(); ++i)
      steps.add({s.name, static_cast<int>(i), run.records[i].duration_s, run.records[i].length_m});
    t.add(schemeRow(s, run, c));
  }
  r.summary.set("model", modelSummary(model));
  r.summary.set("exact_period_s", c.period_s);
  r.summary.set("exact_step_length_m", c.step_length_m);
  r.summary.set("transient_steps", transient);
  r.summary.set("recorded_steps", record);
  r.tables.push_back(t);
  r.tables.push_back(steps);
  r.csv_table = "schemes";
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

// simulate: the time history of any run (stick figures, phase planes, comparison with bags).
#include <algorithm>
#include <cmath>

#include "command_parts.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
struct History {
  Table table{"samples",
              {"t_s",
               "step",
               "stance",
               "phase",
               "theta1_rad",
               "theta2_rad",
               "theta3_rad",
               "omega1_radps",
               "omega2_radps",
               "omega3_radps",
               "hip_torque_nm",
               "t2_nm",
               "power_paper_w",
               "power_mechanical_w",
               "stance_knee_torque_nm",
               "swing_knee_torque_nm",
               "hip_x_m",
               "hip_y_m",
               "stance_knee_x_m",
               "stance_knee_y_m",
               "swing_knee_x_m",
               "swing_knee_y_m",
               "swing_tip_x_m",
               "swing_tip_y_m",
               "stance_foot_x_m"}};
};

// Points in the world: x forward (the walking direction, the paper's -x), y up from the floor.
void addSample(const WalkerModel& m, const HybridState& s, const SampleExtras& e, Table* t,
               double time_offset = 0.0) {
  const Vector2 hip = m.hipPosition(s.stance, s.theta_rad);
  const Vector2 sk = m.stanceKneePosition(s.stance, s.theta_rad);
  const Vector2 wk = m.swingKneePosition(s.stance, s.theta_rad);
  const Vector2 tip = m.swingTipPosition(s.stance, s.theta_rad);
  const double f = s.stance_foot_m;
  t->add({s.time_s - time_offset,
          s.step_index,
          legName(s.stance),
          static_cast<int>(s.phase),
          s.theta_rad[0],
          s.theta_rad[1],
          s.theta_rad[2],
          s.omega_radps[0],
          s.omega_radps[1],
          s.omega_radps[2],
          e.hip_torque_nm,
          WalkerModel::swingTorque(s.stance, e.hip_torque_nm),
          e.input_power_paper_w,
          e.input_power_mechanical_w,
          e.knee_torques.stance_nm,
          s.phase == Phase::kKneeLocked ? Value(e.knee_torques.swing_nm) : Value(),
          f - hip.x(),
          hip.y(),
          f - sk.x(),
          sk.y(),
          f - wk.x(),
          wk.y(),
          f - tip.x(),
          tip.y(),
          f});
}

// Where the run starts, and what the report says about it.
HybridState startState(const OptionParser& p, const GaitModel& model, const GaitSystem& system,
                       Value* start_info) {
  HybridState start;
  if (p.flagSet("from-limit-cycle")) {
    GaitSystem exact(model.parameters, model.control);
    const LimitCycle c = findLimitCycle(exact, LimitCycleOptions());
    if (!c.found)
      throw std::runtime_error("--from-limit-cycle: no limit cycle found: " + c.failure);
    start = c.start;
    start_info->set("from", "limit cycle");
  } else {
    const double length = p.number("step-length", 0.22, 0.01, 1.5);
    const double ratio = p.number("omega-ratio", 7.53, 0.0, 100.0);
    const std::string stance = p.choice("stance", "inner", {"inner", "outer"});
    start = paperInitialState(system.model(), length, stance == "inner" ? Leg::kInner : Leg::kOuter,
                              ratio);
    if (p.has("omega1")) start.omega_radps[0] = p.number("omega1", 0.0, -20.0, 20.0);
    start_info->set("from", "paperInitialState");
    start_info->set("step_length_m", length);
    start_info->set("omega_ratio", ratio);
  }
  start_info->set("theta", vector3(start.theta_rad));
  start_info->set("omega", vector3(start.omega_radps));
  return start;
}

// The mean duration and length of the last (up to) four steps.
void lastSteps(const std::vector<StepRecord>& records, Value* summary) {
  if (records.empty()) return;
  const size_t n = std::min<size_t>(4, records.size());
  double d = 0.0, l = 0.0;
  for (size_t i = records.size() - n; i < records.size(); ++i) {
    d += records[i].duration_s;
    l += records[i].length_m;
  }
  summary->set("last_steps_mean_duration_s", d / n);
  summary->set("last_steps_mean_length_m", l / n);
}

Table eventTable() {
  return Table("events", {"t_s", "event", "step", "stance", "theta1_rad", "theta2_rad",
                          "theta3_rad", "omega1_before_radps", "omega2_before_radps",
                          "omega3_before_radps", "omega1_after_radps", "omega2_after_radps",
                          "omega3_after_radps", "energy_lost_j", "swing_tip_height_m"});
}

void addEvent(const WalkerModel& m, const GaitEventRecord& e, Table* events) {
  events->add({e.time_s, eventName(e.type), e.step_index, legName(e.stance), e.theta_rad[0],
               e.theta_rad[1], e.theta_rad[2], e.omega_before_radps[0], e.omega_before_radps[1],
               e.omega_before_radps[2], e.omega_after_radps[0], e.omega_after_radps[1],
               e.omega_after_radps[2], e.energy_lost_j,
               m.swingTipPosition(e.stance, e.theta_rad).y()});
}
}  // namespace

void simulateOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("run");
  p.add("step-length", "M", "initial step length of paperInitialState", "0.22");
  p.add("omega-ratio", "R", "theta1' = R theta0 at the start", "7.53");
  p.add("omega1", "RADPS", "theta1' at the start (overrides --omega-ratio)");
  p.add("stance", "inner|outer", "leg standing at the start", "inner");
  p.flag("from-limit-cycle", "start on the limit cycle instead");
  p.add("steps", "N", "heel strikes to simulate", "10");
  p.add("duration", "S", "simulate this long instead of --steps");
  p.add("sample-period", "S", "time-history sampling", "0.002");
  addIntegratorOptions(p, "1e-10");
  addOutputOptions(p);
}

Report simulate(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const SimulatorOptions so = integratorOptions(p, 1e-10);
  const int steps = static_cast<int>(p.integer("steps", 10, 0, 1000000));
  const double duration = p.number("duration", 0.0, 0.0, 1e6);
  const double period = p.number("sample-period", 0.002, 1e-5, 10.0);
  if (duration > 0.0)
    requireFixedSteps(so, duration, "--duration " + p.text("duration"),
                      "use a larger --dt or a shorter --duration");
  else
    requireFixedSteps(so, timeLimitOfSteps(so, steps),
                      "--steps " + std::to_string(steps) + timeLimitText(so),
                      "use a larger --dt or fewer --steps");
  if (duration > 0.0)
    requireRows(std::floor(duration / period) + 1.0, kMaxRows,
                "--duration " + p.text("duration") + " at --sample-period " +
                    p.text("sample-period", "0.002"),
                "use a larger --sample-period or a shorter --duration");
  GaitSystem system(model.parameters, model.control, so);
  Value start_info = Value::object();
  const HybridState start = startState(p, model, system, &start_info);
  Simulator& sim = system.simulator();
  History h;
  h.table.bulk = true;
  std::vector<StepRecord> records;
  Table events = eventTable();
  const WalkerModel& m = system.model();
  sim.onStep([&](const StepRecord& r) { records.push_back(r); });
  sim.onEvent([&](const GaitEventRecord& e) { addEvent(m, e, &events); });
  sim.reset(start);
  sim.onSample(period, [&](const HybridState& s, const SampleExtras& e) {
    // --steps: how many samples is known only as the walk goes.
    if (static_cast<double>(h.table.rows.size()) >= kMaxRows)
      throw UsageError("--steps " + std::to_string(steps) + " at --sample-period " +
                       p.text("sample-period", "0.002") + " gives more than " + count(kMaxRows) +
                       " rows, at most " + count(kMaxRows) +
                       " a run (each stays in memory until printed): use a larger "
                       "--sample-period or fewer --steps");
    addSample(m, s, e, &h.table);
  });
  if (duration > 0.0)
    sim.advanceTo(duration);
  else
    sim.advanceSteps(steps, timeLimitOfSteps(so, steps));
  Report r;
  r.title = "Simulation";
  r.summary.set("model", modelSummary(model));
  r.summary.set("integrator", p.text("integrator", "adaptive"));
  r.summary.set("start", start_info);
  r.summary.set("outcome", sim.stopped() ? eventName(sim.stopReason()) : "walking");
  r.summary.set("steps", static_cast<int>(records.size()));
  r.summary.set("end_time_s", sim.state().time_s);
  lastSteps(records, &r.summary);
  r.tables.push_back(h.table);
  r.tables.push_back(stepTable(records));
  r.tables.push_back(events);
  r.csv_table = "samples";
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

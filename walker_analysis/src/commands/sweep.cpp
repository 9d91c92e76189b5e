// sweep: parameter studies of Section 4 by continuation (Figs. 8, 10, 11, 12, 15).
#include <cmath>

#include "command_parts.h"
#include "walker_analysis/gait_statistics.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
SweepOptions sweepSettings(const OptionParser& p, const GaitModel& model) {
  SweepOptions o;
  if (!p.has("param"))
    throw UsageError("--param is required (k, leg-length, shank-length-ratio or shank-mass-ratio)");
  o.parameter = parseSweepParameter(p.text("param"));
  if (!p.has("from") || !p.has("to") || !p.has("step"))
    throw UsageError("--from, --to and --step are required");
  o.from = p.number("from", 0.0);
  o.to = p.number("to", 0.0);
  o.step = p.number("step", 0.0);
  o.mass_scaling = p.choice("mass-scaling", "constant", {"constant", "square"}) == "square"
                       ? MassScaling::kSquare
                       : MassScaling::kConstant;
  if (p.has("mass-scaling") && o.parameter != SweepParameter::kLegLength)
    throw UsageError("--mass-scaling applies to --param leg-length only");
  o.optimum_k = p.choice("k-mode", "optimum", {"optimum", "fixed"}) == "optimum";
  o.multipliers = !p.flagSet("no-multipliers");
  o.gain_range = rangeOptions(p);
  o.cycle = cycleOptions(p);
  o.tolerance = p.number("tolerance", 1e-10, 1e-14, 1e-3);
  o.shard = parseShard(p.text("shard", "0/1"));
  o.threads = threadsOf(p);
  o.progress = progressOf(p);
  // Validate the grid, its work and the parameter values before starting.
  const std::vector<double> grid = sweepGrid(o.from, o.to, o.step);
  const double points = static_cast<double>(o.shard.end(grid.size()) - o.shard.begin(grid.size()));
  if (o.parameter != SweepParameter::kGain)  // a k range at each point
    requireWork(
        points * continuationPoints(o.gain_range), kMaxCycleSolves,
        count(points) + " values of --param (--from, --to, --step) x " + continuationText(p),
        "limit-cycle solves",
        "use a larger --step or --k-coarse-step, a narrower --k-min..--k-max or --shard i/n");
  for (double v : grid) {
    WalkerParameters test = model.parameters;
    applyParameter(&test, o.parameter, v, o.mass_scaling);
    const std::string error = validate(test);
    if (!error.empty())
      throw std::invalid_argument("--param " + p.text("param") + " = " + formatNumber(v) + ": " +
                                  error);
  }
  return o;
}

std::vector<std::string> sweepColumns(SweepParameter parameter) {
  const bool gain = parameter == SweepParameter::kGain;
  std::vector<std::string> columns{"index", gain ? "k" : sweepParameterName(parameter)};
  if (!gain)
    for (const char* c : {"thigh_length_m", "shank_length_m", "thigh_mass_kg", "shank_mass_kg",
                          "k_low", "k_high", "k_optimum", "lost_low", "lost_high", "k"})
      columns.push_back(c);
  for (const char* c : {"found",
                        "stable",
                        "stability",
                        "multiplier_1",
                        "multiplier_2",
                        "multiplier_3",
                        "multiplier_4",
                        "multiplier_1_abs",
                        "multiplier_2_abs",
                        "multiplier_3_abs",
                        "multiplier_4_abs",
                        "dominant_real",
                        "dominant_imag",
                        "period_s",
                        "step_length_m",
                        "velocity_mps",
                        "power_paper_w",
                        "power_mechanical_w",
                        "efficiency_paper",
                        "min_clearance_m",
                        "stance_knee_torque_max_nm",
                        "omega3_knee_before_degps",
                        "omega3_knee_after_degps",
                        "theta1",
                        "omega1",
                        "omega2",
                        "omega3",
                        "failure"})
    columns.push_back(c);
  return columns;
}

std::vector<Value> sweepRow(const SweepPoint& pt, bool gain) {
  const LimitCycle& c = pt.gait;
  const bool stable = stableGait(c);
  std::vector<Value> row{pt.index, pt.value};
  if (!gain) {
    const LegParameters& leg = pt.parameters.leg(Leg::kInner);
    row.insert(row.end(), {leg.thigh.length_m, leg.shank.length_m, leg.thigh.mass_kg,
                           leg.shank.mass_kg, pt.range.low, pt.range.high, pt.range.optimum,
                           pt.range.lower.how, pt.range.upper.how, pt.k});
  }
  // Signed (NaN for each of a complex pair) and moduli; NaN without multipliers.
  auto mult = [&](size_t i) {
    return i < c.multipliers.size() ? signedMultiplier(c.multipliers[i]) : kNotANumber;
  };
  auto modulus = [&](size_t i) {
    return i < c.multipliers.size() ? std::abs(c.multipliers[i]) : kNotANumber;
  };
  const std::complex<double> dom = c.multipliers.empty()
                                       ? std::complex<double>(kNotANumber, kNotANumber)
                                       : c.multipliers.front();
  const StepRecord* s0 = c.steps.empty() ? nullptr : &c.steps.front();
  row.insert(row.end(), {c.found,
                         stable,
                         c.found && c.has_multipliers ? stabilityName(c.stability) : "not found",
                         mult(0),
                         mult(1),
                         mult(2),
                         mult(3),
                         modulus(0),
                         modulus(1),
                         modulus(2),
                         modulus(3),
                         dom.real(),
                         dom.imag(),
                         c.found ? c.period_s : kNotANumber,
                         c.found ? c.step_length_m : kNotANumber,
                         c.found ? c.velocity_mps : kNotANumber,
                         c.found ? c.power_paper_w : kNotANumber,
                         c.found ? c.power_mechanical_w : kNotANumber,
                         c.found ? c.efficiency_paper : kNotANumber,
                         c.found ? c.min_clearance_m : kNotANumber,
                         c.found ? nanIfInfinite(c.stance_knee_torque_max_nm) : kNotANumber,
                         s0 ? s0->knee_strike_omega_before_radps[2] * kDegPerRad : kNotANumber,
                         s0 ? s0->knee_strike_omega_after_radps[2] * kDegPerRad : kNotANumber,
                         c.found ? c.fixed_point[0] : kNotANumber,
                         c.found ? c.fixed_point[1] : kNotANumber,
                         c.found ? c.fixed_point[2] : kNotANumber,
                         c.found ? c.fixed_point[3] : kNotANumber,
                         c.found ? "" : c.failure.substr(0, 160)});
  return row;
}

Value stabilitySummary(const StabilityChanges& changes, Value* transitions) {
  Value intervals = Value::array();
  for (const auto& interval : changes.stable_intervals)
    intervals.push(Value(Value::Array{Value(interval.first), Value(interval.second)}));
  *transitions = Value::array();
  for (const StateTransition& t : changes.transitions) {
    Value tr = Value::object();
    tr.set("between", Value(Value::Array{Value(t.before), Value(t.after)}));
    tr.set("from", t.from);
    tr.set("to", t.to);
    transitions->push(tr);
  }
  return intervals;
}
}  // namespace

void sweepOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("sweep");
  p.add("param", "NAME", "k, leg-length, shank-length-ratio or shank-mass-ratio");
  p.add("from", "X", "first value");
  p.add("to", "X", "last value");
  p.add("step", "DX", "grid step");
  p.add("mass-scaling", "constant|square",
        "leg-length: leg mass constant (Fig. 10) or ~ length^2 (Fig. 11)", "constant");
  p.add("k-mode", "optimum|fixed",
        "link sweeps: gait at the middle of the stable k range, or at --k", "optimum");
  p.flag("no-multipliers", "k sweep: skip the multipliers (faster; no stability)");
  addRangeOptions(p);
  addCycleOptions(p);
  addIntegratorTolerance(p, "1e-10");
  addParallelOptions(p, true);
  addOutputOptions(p);
}

Report sweep(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const SweepOptions o = sweepSettings(p, model);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SweepPoint> points = runSweep(model, o);
  const double elapsed = secondsSince(t0);

  Report r;
  r.title = std::string("Sweep of ") + sweepParameterName(o.parameter);
  const bool gain = o.parameter == SweepParameter::kGain;
  Table t("points", sweepColumns(o.parameter));
  for (const SweepPoint& pt : points) t.add(sweepRow(pt, gain));
  Value transitions;
  const Value intervals = stabilitySummary(stabilityChanges(points), &transitions);
  r.summary.set("model", modelSummary(model));
  r.summary.set("param", sweepParameterName(o.parameter));
  r.summary.set("from", o.from);
  r.summary.set("to", o.to);
  r.summary.set("step", o.step);
  r.summary.set("mass_scaling", o.mass_scaling == MassScaling::kSquare ? "square" : "constant");
  r.summary.set("k_mode",
                gain ? "swept" : (o.optimum_k ? "optimum (middle of the stable range)" : "fixed"));
  r.summary.set("shard", shardText(o.shard));
  r.summary.set("points", points.size());
  r.summary.set("stable_intervals", intervals);
  r.summary.set("transitions", transitions);
  r.summary.set("threads", o.threads);
  r.summary.set("elapsed_s", elapsed);
  r.tables.push_back(t);
  r.csv_table = "points";
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

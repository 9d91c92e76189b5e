// bifurcation: the orbit diagram in k by simulation (period doubling).
#include "command_parts.h"
#include "walker_analysis/gait_statistics.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
void requireOrbitRows(const OrbitOptions& o) {
  const size_t n = sweepGrid(o.from, o.to, o.step).size();
  requireRows(static_cast<double>(o.shard.end(n) - o.shard.begin(n)) * o.record_steps, kMaxRows,
              std::to_string(o.shard.end(n) - o.shard.begin(n)) +
                  " values of k (--from, --to, --step) x --record " +
                  std::to_string(o.record_steps),
              "use a larger --step, a smaller --record or --shard i/n");
}

// Each value of k walks --transient + --record steps.
void requireOrbitWork(const OrbitOptions& o) {
  const size_t n = sweepGrid(o.from, o.to, o.step).size();
  const double values = static_cast<double>(o.shard.end(n) - o.shard.begin(n));
  const double steps = static_cast<double>(o.transient_steps) + o.record_steps;
  const std::string what = std::to_string(o.shard.end(n) - o.shard.begin(n)) +
                           " values of k (--from, --to, --step) x (--transient " +
                           std::to_string(o.transient_steps) + " + --record " +
                           std::to_string(o.record_steps) + ")";
  const std::string fix = "use a larger --step, fewer steps or --shard i/n";
  requireWork(values * steps, kMaxWalkedSteps, what, "steps", fix);
  requireFixedSteps(o.simulator, values * timeLimitOfSteps(o.simulator, steps),
                    what + timeLimitText(o.simulator), fix + " or a larger --dt");
}
}  // namespace

void bifurcationOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("orbit diagram");
  p.add("from", "K", "first k", "3");
  p.add("to", "K", "last k", "9");
  p.add("step", "DK", "k step", "0.05");
  p.add("transient", "N", "steps walked before recording", "100");
  p.add("record", "N", "steps recorded", "16");
  p.add("seed-step-length", "M", "initial step length of each block and after a fall", "0.22");
  addIntegratorOptions(p, "1e-10");
  addParallelOptions(p, true);
  addOutputOptions(p);
}

Report bifurcation(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  OrbitOptions o;
  o.from = p.number("from", 3.0);
  o.to = p.number("to", 9.0);
  o.step = p.number("step", 0.05);
  o.transient_steps = static_cast<int>(p.integer("transient", 100, 0, 100000));
  o.record_steps = static_cast<int>(p.integer("record", 16, 1, 10000));
  o.simulator = integratorOptions(p, 1e-10);
  o.seed_step_length_m = p.number("seed-step-length", 0.22, 0.01, 1.0);
  o.shard = parseShard(p.text("shard", "0/1"));
  o.threads = threadsOf(p);
  o.progress = progressOf(p);
  requireOrbitRows(o);
  requireOrbitWork(o);
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<OrbitPoint> points = runOrbitDiagram(model, o);
  const double elapsed = secondsSince(t0);
  Report r;
  r.title =
      "Orbit diagram in k by simulation (the paper's procedure: each k starts where the previous "
      "ended)";
  Table t("orbit", {"index", "k", "n", "step_length_m", "duration_s", "velocity_mps", "outcome",
                    "steps_walked"});
  Value summary = Value::array();
  for (const OrbitPoint& pt : points) {
    if (pt.recorded.empty())
      t.add(
          {pt.index, pt.k, 0, kNotANumber, kNotANumber, kNotANumber, pt.outcome, pt.steps_walked});
    std::vector<double> lengths;
    for (size_t n = 0; n < pt.recorded.size(); ++n) {
      const StepRecord& s = pt.recorded[n];
      t.add({pt.index, pt.k, static_cast<int>(n), s.length_m, s.duration_s, s.mean_velocity_mps,
             pt.outcome, pt.steps_walked});
      lengths.push_back(s.length_m);
    }
    Value v = Value::object();
    v.set("k", pt.k);
    v.set("outcome", pt.outcome);
    // How many distinct step lengths the recorded steps show (1: period 1, 2: period 2, ...).
    v.set("distinct_step_lengths", static_cast<int>(distinctValues(lengths, 1e-4)));
    summary.push(v);
  }
  r.summary.set("model", modelSummary(model));
  r.summary.set("integrator", p.text("integrator", "adaptive"));
  r.summary.set("transient_steps", o.transient_steps);
  r.summary.set("record_steps", o.record_steps);
  r.summary.set("shard", shardText(o.shard));
  r.summary.set("per_k", summary);
  r.summary.set("elapsed_s", elapsed);
  r.tables.push_back(t);
  r.csv_table = "orbit";
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

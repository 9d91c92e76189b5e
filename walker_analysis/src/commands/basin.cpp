// basin: which initial step lengths and support-leg rates reach the gait (a grid).
#include <cmath>
#include <map>

#include "command_parts.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
BasinOptions basinSettings(const OptionParser& p) {
  BasinOptions o;
  o.length_from = p.number("length-from", o.length_from, 0.005, 1.5);
  o.length_to = p.number("length-to", o.length_to, 0.005, 1.5);
  o.length_count = static_cast<size_t>(p.integer("length-count", 50, 1, 100000));
  o.rate_from = p.number("rate-from", o.rate_from, -20.0, 20.0);
  o.rate_to = p.number("rate-to", o.rate_to, -20.0, 20.0);
  o.rate_count = static_cast<size_t>(p.integer("rate-count", 50, 1, 100000));
  o.max_steps = static_cast<int>(p.integer("max-steps", 60, 1, 100000));
  o.distance = p.number("distance", o.distance, 1e-9, 1.0);
  o.tolerance = p.number("tolerance", o.tolerance, 1e-14, 1e-3);
  o.shard = parseShard(p.text("shard", "0/1"));
  o.threads = threadsOf(p);
  o.progress = progressOf(p);
  if (o.length_to < o.length_from) throw UsageError("--length-to must be >= --length-from");
  if (o.rate_to < o.rate_from) throw UsageError("--rate-to must be >= --rate-from");
  const size_t points = o.length_count * o.rate_count;  // <= 10^10: no overflow
  const double here = static_cast<double>(o.shard.end(points) - o.shard.begin(points));
  requireRows(here, kMaxRows,
              "--length-count " + std::to_string(o.length_count) + " x --rate-count " +
                  std::to_string(o.rate_count) +
                  (o.shard.count > 1 ? " (shard " + p.text("shard") + ")" : std::string()),
              "use fewer points or split the grid with --shard i/n, n >= " +
                  count(std::ceil(static_cast<double>(points) / kMaxRows)));
  requireWork(here * o.max_steps, kMaxWalkedSteps,
              count(here) + " cells (--length-count x --rate-count" +
                  (o.shard.count > 1 ? ", shard " + p.text("shard") : std::string()) +
                  ") x --max-steps " + std::to_string(o.max_steps),
              "steps",
              "use fewer points or --max-steps, or split the grid with --shard i/n, n >= " +
                  count(std::ceil(static_cast<double>(points) * o.max_steps / kMaxWalkedSteps)));
  return o;
}

// Section 4.1's line: theta1' = 7.53 theta0, step lengths 0.05..0.30 m.
void paperLine(const GaitModel& model, const BasinOptions& o, const LimitCycle& gait,
               Value* summary) {
  GaitSystem system(model.parameters, model.control, analysisSimulatorOptions(o.tolerance));
  std::vector<Section> orbit{gait.fixed_point};
  if (gait.steps.size() >= 2) orbit.push_back(GaitSystem::sectionOf(gait.steps[0].end_state));
  Value line = Value::array();
  Value conv = Value::array();
  for (double length : sweepGrid(0.05, 0.30, 0.01)) {
    const BasinCell c = classifyStart(system, paperInitialState(system.model(), length), orbit,
                                      o.max_steps, o.distance);
    Value v = Value::object();
    v.set("step_length_m", length);
    v.set("outcome", c.outcome);
    v.set("steps", c.steps);
    line.push(v);
    if (c.converged) conv.push(length);
  }
  summary->set("paper_line_7_53", line);
  summary->set("paper_line_converging_step_lengths_m", conv);
}
}  // namespace

void basinOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("grid");
  p.add("length-from", "M", "initial step length from", "0.05");
  p.add("length-to", "M", "initial step length to", "0.30");
  p.add("length-count", "N", "points", "50");
  p.add("rate-from", "RADPS", "initial theta1' from", "0.2");
  p.add("rate-to", "RADPS", "initial theta1' to", "2.6");
  p.add("rate-count", "N", "points", "50");
  p.add("max-steps", "N", "steps before a run counts as not converged", "60");
  p.add("distance", "D", "section distance to the fixed point that counts as the gait", "1e-3");
  p.flag("no-paper-line", "skip the 7.53 theta0 line of Section 4.1");
  addIntegratorTolerance(p, "1e-8");
  addParallelOptions(p, true);
  addOutputOptions(p);
}

Report basin(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const BasinOptions o = basinSettings(p);
  const auto t0 = std::chrono::steady_clock::now();
  const BasinResult b = runBasin(model, o);
  const double elapsed = secondsSince(t0);
  Report r;
  r.title = "Basin of the gait: initial step length x initial support-leg rate";
  Table t("cells", {"index", "step_length_m", "omega1_radps", "omega_ratio", "converged", "outcome",
                    "steps"});
  std::map<std::string, int> counts;
  int converged = 0;
  for (const BasinCell& c : b.cells) {
    const double theta0 = std::asin(
        std::min(1.0, 0.5 * c.step_length_m / model.parameters.leg(Leg::kInner).length_m()));
    t.add({c.index, c.step_length_m, c.omega1_radps,
           theta0 > 0 ? c.omega1_radps / theta0 : kNotANumber, c.converged, c.outcome, c.steps});
    ++counts[c.outcome];
    converged += c.converged ? 1 : 0;
  }
  r.summary.set("model", modelSummary(model));
  r.summary.set("gait_found", b.gait.found);
  if (b.gait.found) {
    r.summary.set("gait_step_length_m", b.gait.step_length_m);
    r.summary.set("gait_period_s", b.gait.period_s);
  }
  r.summary.set("cells", b.cells.size());
  r.summary.set("converged_fraction",
                b.cells.empty() ? 0.0 : static_cast<double>(converged) / b.cells.size());
  Value outcome = Value::object();
  for (const auto& kv : counts) outcome.set(kv.first, kv.second);
  r.summary.set("outcomes", outcome);
  // Shard 0 only.
  if (o.shard.index == 0 && b.gait.found && !p.flagSet("no-paper-line"))
    paperLine(model, o, b.gait, &r.summary);
  r.summary.set("shard", shardText(o.shard));
  r.summary.set("threads", o.threads);
  r.summary.set("elapsed_s", elapsed);
  t.bulk = b.cells.size() > 200;
  r.tables.push_back(t);
  r.csv_table = "cells";
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

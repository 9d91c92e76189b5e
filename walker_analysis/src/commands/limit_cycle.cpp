// limit-cycle: the gait as a fixed point of the step map, its multipliers, optionally continued
// from another model.
#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "command_parts.h"
#include "walker_analysis/continuation.h"

namespace walker_sim {
namespace analysis {
namespace command {
// --continue-from NAME=VALUE[,..]: the model the continuation starts from. NAME is any registry
// parameter (model_registry.h) under any of its names; values are decimal only and held to its
// range, as --NAME VALUE is.
ModelSpec continuationStart(const OptionParser& p) {
  ModelSpec from = modelSpec(p);
  std::stringstream in(p.text("continue-from"));
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw UsageError("--continue-from: expected NAME=VALUE[,NAME=VALUE..], got '" + item + "'");
    const std::string name = item.substr(0, eq), text = item.substr(eq + 1);
    const ModelParameter* parameter = findModelParameter(name);
    if (!parameter || name.empty())
      throw UsageError("--continue-from: " + name +
                       " cannot be continued: not a model parameter (walker_analysis limit-cycle "
                       "--help lists them)");
    from.set(name, decimalInRange("--continue-from " + name, text, parameter->min, parameter->max));
  }
  return from;
}

void addContinuationOptions(OptionParser& p) {
  p.add("continue-from", "NAME=V[,..]",
        "continue the gait from these values of model parameters (k, knee-offset-deg, slope-deg, "
        "heel-strike-velocity-factor, knee-damping, ...) to the requested model");
  p.add("continuation-steps", "N", "steps of that continuation (halved on failure)", "20");
}

namespace {
Value continuationPath(const std::vector<ContinuationPoint>& path) {
  Value homotopy = Value::array();
  for (const ContinuationPoint& point : path) {
    Value v = Value::object();
    v.set("lambda", point.lambda);
    v.set("found", point.found);
    v.set("stable", point.stable);
    v.set("step_length_m", point.step_length_m);
    v.set("min_clearance_m", point.min_clearance_m);
    v.set("largest_multiplier", point.largest_multiplier);
    homotopy.push(v);
  }
  return homotopy;
}

// The multipliers of the variational equations, beside or instead of the finite differences'.
void variationalMultipliers(GaitSystem& system, const LimitCycle& c, const std::string& method,
                            double tol, Value* summary) {
  const VariationalResult v = variationalJacobian(system, c.fixed_point, -1, std::min(tol, 1e-11));
  if (!v.ok) {
    summary->set("variational_failure", v.failure);
    return;
  }
  const auto mv = multipliersOf(v.jacobian);
  setMultipliers(summary, "floquet_multipliers_variational", mv);
  if (method == "both" && c.has_multipliers) {
    summary->set("jacobian_max_difference", (v.jacobian - c.jacobian).cwiseAbs().maxCoeff());
    double d = 0.0;
    for (size_t i = 0; i < mv.size() && i < c.multipliers.size(); ++i)
      d = std::max(d, std::abs(mv[i] - c.multipliers[i]));
    summary->set("multiplier_max_difference", d);
  }
  if (method == "variational") {
    setMultipliers(summary, "floquet_multipliers", mv);
    bool stable = false;
    const Stability st = classify(mv, &stable);
    summary->set("stable", stable);
    summary->set("stability", stabilityName(st));
  }
}
}  // namespace

void limitCycleOptions(OptionParser& p) {
  addModelOptions(p);
  addCycleOptions(p);
  p.add("method", "fd|variational|both", "Jacobian for the multipliers", "fd");
  addContinuationOptions(p);
  addIntegratorTolerance(p, "1e-10");
  addOutputOptions(p);
}

Report limitCycle(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const int map_steps = static_cast<int>(p.integer("map-steps", 0, 0, 2));
  const double tol = p.number("tolerance", 1e-10, 1e-14, 1e-3);
  GaitSystem system(model.parameters, model.control, analysisSimulatorOptions(tol), map_steps);
  const LimitCycleOptions o = cycleOptions(p);
  const std::string method = p.choice("method", "fd", {"fd", "variational", "both"});
  const auto t0 = std::chrono::steady_clock::now();
  LimitCycle c;
  Continuation continuation;
  if (p.has("continue-from")) {
    const GaitModel start_model = buildModel(continuationStart(p));
    const int n = static_cast<int>(p.integer("continuation-steps", 20, 1, 10000));
    continuation = continueLimitCycle(start_model, model, n, o, tol, map_steps);
    c = continuation.cycle;
  } else
    c = findLimitCycle(system, o);
  const double elapsed = secondsSince(t0);
  Report r;
  r.title = "Limit cycle (fixed point of the step map, section just after heel strike)";
  cycleSummary(c, &r.summary);
  if (p.has("continue-from")) {
    r.summary.set("continuation", continuationPath(continuation.path));
    if (!continuation.end.empty()) r.summary.set("continuation_end", continuation.end);
  }
  r.summary.set("model", modelSummary(model));
  r.summary.set("map_steps", system.mapSteps());
  r.summary.set("jacobian_method", method == "fd" ? "central differences"
                                   : method == "variational"
                                       ? "variational equations with saltation"
                                       : "both");
  if (c.found && method != "fd") variationalMultipliers(system, c, method, tol, &r.summary);
  r.summary.set("elapsed_s", elapsed);
  r.tables.push_back(stepTable(c.steps));
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

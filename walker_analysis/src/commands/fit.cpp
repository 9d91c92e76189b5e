// fit: free model parameters within bounds fitted to gait figures or a recorded walk (issue 11).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "fit_parts.h"
#include "walker_analysis/commands.h"
#include "walker_analysis/continuation.h"
#include "walker_analysis/fit.h"
#include "walker_analysis/fit_command.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
// "a=1,b=2" into (name, value text) pairs; throws naming the option.
std::vector<std::pair<std::string, std::string>> items(const OptionParser& p,
                                                       const std::string& option,
                                                       const std::string& form) {
  if (!p.has(option)) throw UsageError("--" + option + " is required: " + form);
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream in(p.text(option));
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--" + option + ": expected " + form + ", got '" + item + "'");
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  if (out.empty()) throw UsageError("--" + option + ": expected " + form);
  return out;
}

std::vector<FreeParameter> freeParameters(const OptionParser& p, const GaitModel& model) {
  std::vector<FreeParameter> free;
  for (const auto& [name, range] : items(p, "free", "NAME=MIN:MAX|P%|-A%:+B%[,NAME=MIN:MAX..]")) {
    const FitParameter* parameter = findFitParameter(name);
    if (!parameter)
      throw UsageError("--free: unknown parameter '" + name +
                       "' (walker_analysis fit --help lists them)");
    FreeParameter f{name};
    parseBounds(name, range, parameter->get(model), &f.lower, &f.upper);
    if (!(f.lower < f.upper))
      throw UsageError("--free: " + name + ": min " + formatNumber(f.lower) + " must be < max " +
                       formatNumber(f.upper));
    free.push_back(f);
  }
  return free;
}

std::vector<GaitFigureTarget> targets(const OptionParser& p) {
  std::vector<GaitFigureTarget> t;
  const auto& known = gaitFigureNames();
  for (const auto& [name, text] : items(p, "target", "FIGURE=VALUE[,FIGURE=VALUE..]")) {
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw UsageError("--target: unknown figure '" + name + "' (" + list + ")");
    }
    const double v = decimalOf(text, "--target " + name);
    if (!(v > 0.0)) throw UsageError("--target: " + name + " must be > 0");
    for (const GaitFigureTarget& other : t)
      if (other.name == name) throw UsageError("--target: " + name + " is given twice");
    t.push_back({name, v});
  }
  return t;
}

FitOptions fitSettings(const OptionParser& p, const GaitModel& model) {
  FitOptions o;
  o.free = freeParameters(p, model);
  o.samples = static_cast<size_t>(p.integer("samples", static_cast<long>(o.samples), 1, 100000));
  o.refine_starts =
      static_cast<size_t>(p.integer("refine", static_cast<long>(o.refine_starts), 1, 100));
  o.max_iterations = static_cast<int>(p.integer("max-iterations", o.max_iterations, 1, 1000));
  o.step = p.number("diff-step", o.step, 1e-7, 0.1);
  o.target_sigma = p.number("target-sigma", o.target_sigma, 1e-9, 10.0);
  o.tolerance = p.number("tolerance", o.tolerance, 1e-14, 1e-3);
  o.cycle = cycleOptions(p);
  o.map_steps = static_cast<int>(p.integer("map-steps", 0, 0, 2));
  o.stable_only = p.flagSet("stable-only");
  o.shard = parseShard(p.text("shard", "0/1"));
  o.threads = threadsOf(p);
  o.progress = progressOf(p);
  // This shard's samples, then each refined start: an evaluation and its Jacobian (2 per free
  // parameter) per iteration and the last; and the identifiability at the best point.
  const double evaluations = 2.0 * static_cast<double>(o.free.size()) + 1.0;
  const double samples = static_cast<double>(o.shard.end(o.samples) - o.shard.begin(o.samples));
  requireWork(samples + (o.refine_starts * (o.max_iterations + 1.0) + 1.0) * evaluations,
              kMaxCycleSolves,
              "--samples " + std::to_string(o.samples) +
                  (o.shard.count > 1 ? " (shard " + p.text("shard") + ")" : std::string()) +
                  " + (--refine " + std::to_string(o.refine_starts) + " x (--max-iterations " +
                  std::to_string(o.max_iterations) + " + 1) + 1) x (2 x " +
                  std::to_string(o.free.size()) + " free + 1)",
              "limit-cycle solves", "use fewer --samples, --refine or --max-iterations");
  return o;
}

Table parameterTable(const FitOptions& o, const FitResult& f) {
  Table t("parameters", {"name", "unit", "lower", "upper", "start", "value", "standard_error",
                         "determined", "identified"});
  for (size_t j = 0; j < o.free.size(); ++j) {
    const bool have = j < f.identity.standard_error.size();
    t.add({o.free[j].name, findFitParameter(o.free[j].name)->unit, o.free[j].lower, o.free[j].upper,
           f.start[j], j < f.values.size() ? f.values[j] : kNotANumber,
           have ? f.identity.standard_error[j] : kNotANumber,
           have ? Value(static_cast<bool>(f.identity.determined[j])) : Value(),
           have ? Value(static_cast<bool>(f.identity.identified[j])) : Value()});
  }
  return t;
}

Table targetTable(const std::vector<std::string>& names, const FitOptions& o, const FitResult& f) {
  std::vector<std::string> columns{"figure", "target", "simulated", "residual"};
  for (const FreeParameter& q : o.free) columns.push_back("d_residual_d_" + q.name);
  Table t("targets", columns);
  for (size_t i = 0; i < names.size(); ++i) {
    std::vector<Value> row{names[i], f.targets[i],
                           i < f.simulated.size() ? f.simulated[i] : kNotANumber,
                           i < f.residuals.size() ? f.residuals[i] : kNotANumber};
    for (size_t j = 0; j < o.free.size(); ++j)
      row.push_back(f.jacobian.rows() > 0 ? Value(f.jacobian(i, j)) : Value());
    t.add(row);
  }
  return t;
}

// --continue-from: the start model's gait continued from another model's.
void startGait(const OptionParser& p, const GaitModel& model, FitOptions* o) {
  const GaitModel from = buildModel(continuationStart(p));
  const int steps = static_cast<int>(p.integer("continuation-steps", 20, 1, 10000));
  const Continuation c =
      continueLimitCycle(from, model, steps, o->cycle, o->tolerance, o->map_steps);
  if (!c.cycle.found)
    throw std::runtime_error("--continue-from: no gait continued to the start model (" + c.end +
                             ")");
  o->has_start_gait = true;
  o->start_gait = c.cycle.fixed_point;
}

// The global stage's points (merge shards by their cost).
Table sampleTable(const FitOptions& o, const FitResult& f) {
  std::vector<std::string> columns{"index"};
  for (const FreeParameter& q : o.free) columns.push_back(q.name);
  columns.insert(columns.end(), {"found", "cost"});
  Table t("samples", columns);
  for (const FitSample& s : f.samples) {
    std::vector<Value> row{s.index};
    for (double v : s.values) row.push_back(v);
    row.push_back(s.found);
    row.push_back(s.found ? s.cost : kNotANumber);
    t.add(row);
  }
  return t;
}

// The combinations the data do not determine, and the strongly correlated pairs.
void identifiabilitySummary(const FitOptions& o, const Identifiability& id, Value* s) {
  Value combos = Value::array();
  for (const std::vector<double>& v : id.null_combinations) {
    Value c = Value::object();
    for (size_t j = 0; j < v.size(); ++j)
      if (std::abs(v[j]) > 0.1) c.set(o.free[j].name, v[j]);
    combos.push(c);
  }
  Value pairs = Value::array();
  for (Eigen::Index a = 0; a < id.correlation.rows(); ++a)
    for (Eigen::Index b = a + 1; b < id.correlation.cols(); ++b)
      if (std::abs(id.correlation(a, b)) > 0.95)
        pairs.push(Value(Value::Array{Value(o.free[a].name), Value(o.free[b].name),
                                      Value(id.correlation(a, b))}));
  // The combinations the data determine, best first, with their standard errors (range-scaled).
  Value determined = Value::array();
  for (size_t k = 0; k < id.determined_combinations.size(); ++k) {
    Value c = Value::object();
    Value components = Value::object();
    const std::vector<double>& v = id.determined_combinations[k];
    for (size_t j = 0; j < v.size(); ++j)
      if (std::abs(v[j]) > 0.1) components.set(o.free[j].name, v[j]);
    c.set("components", components);
    c.set("standard_error", id.determined_combination_errors[k]);
    determined.push(c);
  }
  s->set("determined_combinations", determined);
  s->set("condition_number",
         std::isfinite(id.condition_number) ? Value(id.condition_number) : Value("inf"));
  s->set("jtj_eigenvalues", Value::numbers(id.eigenvalues));
  s->set("undetermined_combinations", combos);
  Value unidentified = Value::array();
  for (size_t j = 0; j < id.identified.size(); ++j)
    if (!id.identified[j]) unidentified.push(Value(o.free[j].name));
  s->set("not_identified", unidentified);
  s->set("correlated_pairs", pairs);
}
}  // namespace

void fitOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("fit");
  std::string names;
  for (const FitParameter& q : fitParameters()) names += (names.empty() ? "" : ", ") + q.name;
  p.add("free", "NAME=MIN:MAX[,..]",
        "the free parameters and their bounds, absolute (MIN:MAX) or around the start model's "
        "value (P%: v (1 -+ P/100); -A%:+B%): " +
            names);
  p.add("target", "FIGURE=V[,..]",
        "gait figures to match: period (s, two steps), step-length, step-length-inner, "
        "step-length-outer (m), velocity (m/s), step-duration-inner, step-duration-outer (s, "
        "the steps with that leg standing), clearance (m); one that is a function of others "
        "(the period of both durations, the velocity of period and step length) adds no "
        "information to the standard errors");
  addRecordedWalkOptions(p);
  p.add("samples", "N", "points of the global stage (a Halton sample of the box)", "256");
  p.add("refine", "N", "best points refined by least squares (Ceres)", "3");
  p.add("max-iterations", "N", "least-squares iterations per start", "25");
  p.add("diff-step", "H", "difference step, as a fraction of each parameter's range", "1e-3");
  p.add("target-sigma", "REL", "--target: relative uncertainty of each figure (standard errors)",
        "0.01");
  p.flag("stable-only", "only stable gaits count (multipliers at every solve: slower)");
  addCycleOptions(p);
  addContinuationOptions(p);
  addIntegratorTolerance(p, "1e-10");
  addParallelOptions(p, true);
  addOutputOptions(p);
}

namespace {
// The data: gait figures (--target) or a recorded walk (--bag), exactly one of them.
std::unique_ptr<FitData> fitData(const OptionParser& p, const FitOptions& o) {
  if (p.has("bag") == p.has("target"))
    throw UsageError(std::string(p.has("bag") ? "give either --bag or --target, not both"
                                              : "--target or --bag is required") +
                     ": --target FIGURE=VALUE[,..] (gait figures) or --bag FILE (a recorded walk)");
  if (p.has("target")) return std::make_unique<GaitFigureData>(targets(p));
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<RecordedWalkData> data = recordedWalkData(p, o.tolerance);
  if (o.progress)
    std::cerr << "fit: " << p.text("bag") << ": " << data->walk().heel_strikes
              << " heel strikes in " << formatNumber(data->walk().duration_s, 4) << " s, read in "
              << formatNumber(secondsSince(t0), 3) << " s\n";
  return data;
}

void resultSummary(const FitOptions& o, const FitResult& f, Value* s) {
  s->set("cost", f.cost);
  s->set("stable", f.cycle.has_multipliers && f.cycle.stable);
  s->set("stability", f.cycle.has_multipliers ? stabilityName(f.cycle.stability) : "unknown");
  setMultipliers(s, "floquet_multipliers", f.cycle.multipliers);
  Value best = Value::object();
  for (size_t j = 0; j < o.free.size(); ++j) best.set(o.free[j].name, f.values[j]);
  s->set("best", best);
  identifiabilitySummary(o, f.identity, s);
  // A target that is a function of others is fitted, but adds no information: its error is
  // theirs (the standard errors and J^T J count it so).
  Value dependent = Value::object();
  for (const auto& d : f.dependent) dependent.set(d.first, d.second);
  s->set("dependent_targets", dependent);
  if (!f.failure.empty()) s->set("warning", f.failure);
  s->set("sample_count", f.samples.size());
  s->set("samples_with_gait", f.samples_found);
  s->set("refine_iterations", f.refine_iterations);
  s->set("refine_report", f.refine_report);
  s->set("shard", shardText(o.shard));
  s->set("threads", o.threads);
  s->set("global_s", f.global_seconds);
  s->set("refine_s", f.refine_seconds);
}
}  // namespace

Report fit(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  FitOptions o = fitSettings(p, model);
  checkFreeParameters(model, o.free);
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<FitData> data = fitData(p, o);
  const auto* walk = dynamic_cast<const RecordedWalkData*>(data.get());
  if (p.has("continue-from")) startGait(p, model, &o);
  const FitResult f = fitModel(model, *data, o);
  if (!f.found) throw std::runtime_error("fit: " + f.failure);
  Report r;
  r.title = walk ? "Fit of the model to a recorded walk" : "Fit of the model to gait figures";
  r.summary.set("model", modelSummary(model));
  if (walk)
    recordedWalkSummary(p, *walk, &r.summary);
  else
    r.summary.set("target_sigma", o.target_sigma);
  resultSummary(o, f, &r.summary);
  r.summary.set("elapsed_s", secondsSince(t0));
  r.tables.push_back(parameterTable(o, f));
  if (walk) r.tables.push_back(residualGroupTable(*walk, f));
  r.tables.push_back(targetTable(data->names(), o, f));
  r.tables.back().bulk = walk != nullptr;  // 2 x (2 P + 1) rows: JSON and CSV only
  r.tables.push_back(sampleTable(o, f));
  r.csv_table = "parameters";
  return r;
}

}  // namespace command

void registerFitCommand() { setFitCommand({command::fitOptions, command::fit}); }

}  // namespace analysis
}  // namespace walker_sim

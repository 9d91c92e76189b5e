// The option tables several subcommands share, and their readers.
#include "command_parts.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace walker_sim {
namespace analysis {
namespace command {
std::string count(double n) {
  std::ostringstream out;
  out.precision(15);
  out << n;
  return out.str();
}

void requireRows(double rows, double limit, const std::string& what, const std::string& fix) {
  if (!(rows <= limit))
    throw UsageError(what + " gives " + count(rows) + " rows, at most " + count(limit) +
                     " a run (each stays in memory until printed): " + fix);
}

namespace {
// A count as the refusals show it: whole below 10^6, else 3 significant digits ("2.52e+07").
std::string compact(double n) {
  if (std::abs(n) < 1e6) return count(std::round(n));
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", n);
  return text;
}
}  // namespace

void requireWork(double work, double limit, const std::string& what, const std::string& unit,
                 const std::string& fix) {
  if (!(work <= limit))
    throw UsageError(what + " = " + compact(work) + " " + unit + ": at most " + compact(limit) +
                     " a run: " + fix);
}

double fixedSteps(const SimulatorOptions& o, double simulated_s) {
  if (o.integrator.kind == IntegratorKind::kAdaptive) return 0.0;
  return simulated_s / o.integrator.fixed_step_s;
}

void requireFixedSteps(const SimulatorOptions& o, double simulated_s, const std::string& what,
                       const std::string& fix) {
  requireWork(fixedSteps(o, simulated_s), kMaxFixedSteps,
              what + " / --dt " + formatNumber(o.integrator.fixed_step_s), "RK4 steps", fix);
}

double timeLimitOfSteps(const SimulatorOptions& o, double steps) {
  return steps * o.max_step_duration_s + 1.0;
}

std::string timeLimitText(const SimulatorOptions& o) {
  return " x " + formatNumber(o.max_step_duration_s) + " s (a step's time limit)";
}

double continuationPoints(const GainRangeOptions& o) { return (o.k_max - o.k_min) / o.coarse_step; }

std::string continuationText(const OptionParser& p) {
  return "(--k-max " + p.text("k-max", "30") + " - --k-min " + p.text("k-min", "0") +
         ") / --k-coarse-step " + p.text("k-coarse-step", "0.25");
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {
std::string metavar(const std::string& unit) {
  static const std::pair<const char*, const char*> names[] = {{"deg", "DEG"},
                                                              {"N m/rad", "NM_PER_RAD"},
                                                              {"N m s/rad", "NMS_PER_RAD"},
                                                              {"N m", "NM"},
                                                              {"rad/s", "RADPS"},
                                                              {"kg m^2", "KGM2"},
                                                              {"kg", "KG"},
                                                              {"m", "M"},
                                                              {"", "FACTOR"}};
  for (const auto& n : names)
    if (unit == n.first) return n.second;
  return "VALUE";
}
}  // namespace

void addModelOptions(OptionParser& p) {
  p.section("model");
  p.add("model", "uniform|robot|identified",
        "Table 1's uniform walker, the robot (walker.urdf, Table 2) or the robot's identified set "
        "(walker_identified.urdf, fitted to Section 5.3)",
        "uniform");
  p.add("urdf", "PATH", "load the walker from this URDF instead of --model");
  p.add("theta3", "true|estimate", "theta3 fed back: the true shank angle or eq. (10)",
        "true uniform, estimate robot");
  p.add("leg-length", "M", "both legs: uniform bars, thigh = shank = half of it (Section 4.3)");
  p.add("shank-length-ratio", "R", "both legs: l3 / (l2 + l3), leg length kept");
  p.add("shank-mass-ratio", "R", "both legs: m3 / (m2 + m3), leg mass kept");
  p.add("leg-mass-scaling", "constant|square", "with --leg-length: leg mass constant or ~ length^2",
        "constant");
  p.section("model parameters (the registry, docs/model.md; after the link changes above)");
  for (const ModelParameter& r : modelParameters()) {
    const std::string option = ModelParameter::optionName(r.name);
    p.add(option, metavar(r.unit), r.meaning + ", " + r.rangeText(), r.default_text);
    for (const std::string& alias : r.aliases)
      p.add(ModelParameter::optionName(alias), metavar(r.unit), "the same as --" + option);
  }
}

ModelSpec modelSpec(const OptionParser& p) {
  ModelSpec s;
  s.model = p.choice("model", "uniform", {"uniform", "robot", "identified"});
  s.urdf_path = p.text("urdf");
  for (const ModelParameter& r : modelParameters()) {
    std::vector<std::string> names = {r.name};
    names.insert(names.end(), r.aliases.begin(), r.aliases.end());
    std::string given;
    for (const std::string& name : names) {
      const std::string option = ModelParameter::optionName(name);
      if (!p.has(option)) continue;
      if (!given.empty())
        throw UsageError("--" + option + ": " + given + " sets the same parameter: give one");
      given = "--" + option;
      s.settings.push_back({&r, p.number(option, 0.0, r.min, r.max), given});
    }
  }
  if (p.has("theta3")) s.theta3 = p.choice("theta3", "true", {"true", "estimate"});
  s.leg_length_m = p.number("leg-length", s.leg_length_m, 0.05, 5.0);
  s.shank_length_ratio = p.number("shank-length-ratio", s.shank_length_ratio, 1e-3, 0.999);
  s.shank_mass_ratio = p.number("shank-mass-ratio", s.shank_mass_ratio, 1e-3, 0.999);
  s.mass_scaling = p.choice("leg-mass-scaling", "constant", {"constant", "square"});
  return s;
}

void addOutputOptions(OptionParser& p) {
  p.section("output");
  p.flag("json", "print one JSON object");
  p.flag("csv", "print CSV (the main table)");
  p.flag("no-header", "CSV without its header line (to append shards)");
}

void addParallelOptions(OptionParser& p, bool shards) {
  p.section("execution");
  p.add("threads", "N", "worker threads", "all cores");
  p.flag("progress", "progress bar on stderr even when it is not a terminal");
  p.flag("no-progress", "no progress bar");
  if (shards)
    p.add("shard", "I/N",
          "run only part I of N of the grid (contiguous; concatenate the CSVs in order)", "0/1");
}

size_t threadsOf(const OptionParser& p) {
  return static_cast<size_t>(
      p.integer("threads", static_cast<long>(defaultThreadCount()), 1, 1024));
}

bool progressOf(const OptionParser& p) {
  if (p.flagSet("no-progress")) return false;
  return p.flagSet("progress") || stderrIsTerminal();
}

void addIntegratorTolerance(OptionParser& p, const std::string& fallback) {
  p.add("tolerance", "TOL", "adaptive integrator tolerance (relative and absolute)", fallback);
}
LimitCycleOptions cycleOptions(const OptionParser& p) {
  LimitCycleOptions o;
  o.tolerance = p.number("newton-tol", o.tolerance, 1e-14, 1e-2);
  o.fd_step = p.number("fd-step", o.fd_step, 1e-9, 1e-2);
  if (p.has("seed-step-length"))
    o.seed_step_lengths = p.numbers("seed-step-length", o.seed_step_lengths);
  if (p.has("seed-omega-ratio"))
    o.seed_omega_ratios = p.numbers("seed-omega-ratio", o.seed_omega_ratios);
  requireWork(static_cast<double>(o.seed_step_lengths.size() * o.seed_omega_ratios.size()),
              kMaxSeedStarts,
              "--seed-step-length (" + std::to_string(o.seed_step_lengths.size()) +
                  " values) x --seed-omega-ratio (" + std::to_string(o.seed_omega_ratios.size()) +
                  " values)",
              "seed starts", "give fewer seeds");
  o.search = !p.flagSet("no-search");
  return o;
}

void addCycleOptions(OptionParser& p) {
  p.section("limit cycle");
  p.add("newton-tol", "TOL", "|P(x) - x| at convergence", "1e-9");
  p.add("fd-step", "H", "central-difference step of the map's Jacobian", "1e-5");
  p.add("seed-step-length", "M[,M..]", "initial step lengths of the seed transients",
        "0.22,0.18,0.25,...");
  p.add("seed-omega-ratio", "R[,R..]", "theta1'/theta0 of the seeds (Section 4.1: 7.53)",
        "7.53,6.5,8.5,5.5,10");
  p.flag("no-search", "try only the first seed");
  p.add("map-steps", "0|1|2", "steps per map: 1 equal legs, 2 unequal (0: automatic)", "0");
}
GainRangeOptions rangeOptions(const OptionParser& p) {
  GainRangeOptions o;
  o.k_min = p.number("k-min", o.k_min, -200.0, 200.0);
  o.k_max = p.number("k-max", o.k_max, -200.0, 200.0);
  o.coarse_step = p.number("k-coarse-step", o.coarse_step, 1e-4, 10.0);
  o.resolution = p.number("k-resolution", o.resolution, 1e-6, 10.0);
  if (!(o.k_max > o.k_min)) throw UsageError("--k-max must be > --k-min");
  requireWork(continuationPoints(o), kMaxCycleSolves, continuationText(p), "limit-cycle solves",
              "use a larger --k-coarse-step or a narrower --k-min..--k-max");
  return o;
}

void addRangeOptions(OptionParser& p) {
  p.section("stable range of k");
  p.add("k-min", "K", "lower end of the scan", "0");
  p.add("k-max", "K", "upper end of the scan", "30");
  p.add("k-coarse-step", "DK", "continuation step in k", "0.25");
  p.add("k-resolution", "DK", "bisection width at each end", "0.01");
}
SimulatorOptions integratorOptions(const OptionParser& p, double default_tolerance) {
  SimulatorOptions o =
      analysisSimulatorOptions(p.number("tolerance", default_tolerance, 1e-14, 1e-3));
  const std::string kind = p.choice("integrator", "adaptive", {"adaptive", "rk4", "paper"});
  o.integrator.kind = kind == "adaptive" ? IntegratorKind::kAdaptive
                                         : (kind == "rk4" ? IntegratorKind::kFixedStep
                                                          : IntegratorKind::kPaperFixedStep);
  o.integrator.fixed_step_s = p.number("dt", kind == "paper" ? 2e-3 : 0.25e-3, 1e-6, 0.05);
  return o;
}

void addIntegratorOptions(OptionParser& p, const std::string& tolerance) {
  p.section("integrator");
  p.add("integrator", "adaptive|rk4|paper",
        "DOPRI5 with exact events, RK4 with exact events, or RK4 with the paper's event thresholds",
        "adaptive");
  p.add("dt", "S", "fixed step of rk4 and paper", "0.25e-3 (rk4), 2e-3 (paper)");
  p.add("tolerance", "TOL", "adaptive integrator tolerance", tolerance);
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

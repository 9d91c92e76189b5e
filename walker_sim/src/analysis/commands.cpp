#include "walker_sim/analysis/commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <new>
#include <sstream>

#include "walker_sim/analysis/cli.h"
#include "walker_sim/analysis/gait.h"
#include "walker_sim/analysis/model_options.h"
#include "walker_sim/analysis/parallel.h"
#include "walker_sim/analysis/studies.h"
#include "walker_sim/analysis/swing_leg.h"

namespace walker_sim {
namespace analysis {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = 180.0 / kPi;
const char* kProgram = "walker_analysis";
// A run holds every row it prints (basin cells, recorded steps, samples) in memory until it
// prints them: measured, ~1.5 kB a basin cell with --csv and ~2.4 kB with --json, ~5-8 kB a
// simulate sample. kMaxTableRows (10^6) rows a run therefore stay under ~8 GB; a grid that needs
// more is refused before anything is computed (exit 2), naming the options to change.
constexpr double kMaxRows = static_cast<double>(kMaxTableRows);
// Histories that are only measured, not printed (swing-sim's small cycle): ~80 bytes a sample.
constexpr double kMaxUnprintedSamples = 1e7;

std::string count(double n) {
  std::ostringstream out;
  out.precision(15);
  out << n;
  return out.str();
}

// Refuses a run that would hold more than `limit` rows.
void requireRows(double rows, double limit, const std::string& what, const std::string& fix) {
  if (!(rows <= limit))
    throw UsageError(what + " gives " + count(rows) + " rows, at most " + count(limit) +
                     " a run (each stays in memory until printed): " + fix);
}

// ------------------------------------------------------------------ shared options
void addModelOptions(OptionParser& p) {
  p.section("model");
  p.add("model", "uniform|robot", "Table 1's uniform walker or the robot (walker.urdf, Table 2)",
        "uniform");
  p.add("urdf", "PATH", "load the walker from this URDF instead of --model");
  p.add("k", "NM_PER_RAD", "feedback gain of T2 = -k theta3", "6 uniform, 3 robot");
  p.add("gamma", "NMS_PER_RAD", "knee damping gamma3 of both knees", "0.15");
  p.add("slope-deg", "DEG", "floor inclination, > 0 downhill", "0");
  p.add("restitution", "FACTOR", "heel-strike velocity factor in (0, 1] (the paper's 0.94)", "1");
  p.add("knee-offset-deg", "DEG", "knee stopper offset phi_off of both knees",
        "0 uniform, 2 robot");
  p.add("theta3", "true|estimate", "theta3 fed back: the true shank angle or eq. (10)",
        "true uniform, estimate robot");
  p.add("max-torque", "NM", "saturation of |T2|", "20");
  p.add("leg-length", "M", "both legs: uniform bars, thigh = shank = half of it (Section 4.3)");
  p.add("shank-length-ratio", "R", "both legs: l3 / (l2 + l3), leg length kept");
  p.add("shank-mass-ratio", "R", "both legs: m3 / (m2 + m3), leg mass kept");
  p.add("leg-mass-scaling", "constant|square", "with --leg-length: leg mass constant or ~ length^2",
        "constant");
}

ModelSpec modelSpec(const OptionParser& p) {
  ModelSpec s;
  s.model = p.choice("model", "uniform", {"uniform", "robot"});
  s.urdf_path = p.text("urdf");
  s.k = p.number("k", s.k, -200.0, 200.0);
  s.gamma_nms = p.number("gamma", s.gamma_nms, 0.0, 100.0);
  s.slope_deg = p.number("slope-deg", s.slope_deg, -15.0, 15.0);
  s.restitution = p.number("restitution", s.restitution, 1e-6, 1.0);
  s.knee_offset_deg = p.number("knee-offset-deg", s.knee_offset_deg, -20.0, 20.0);
  if (p.has("theta3")) s.theta3 = p.choice("theta3", "true", {"true", "estimate"});
  s.max_torque_nm = p.number("max-torque", 20.0, 1e-6, 1e6);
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

Value modelSummary(const GaitModel& m) {
  Value v = Value::object();
  v.set("name", m.name);
  v.set("k", m.control.gain_nm_per_rad);
  v.set("theta3", m.control.theta3_source == walker_control::Theta3Source::kGroundTruth
                      ? "true"
                      : "estimate");
  v.set("gamma_nms", m.parameters.leg(Leg::kInner).knee_damping_nms);
  v.set("slope_deg", m.parameters.slope_rad * kDeg);
  v.set("restitution", m.parameters.heel_strike_velocity_factor);
  v.set("knee_offset_deg", m.parameters.leg(Leg::kInner).knee_offset_rad * kDeg);
  const LegParameters& leg = m.parameters.leg(Leg::kInner);
  v.set("leg_length_m", leg.length_m());
  v.set("shank_length_ratio", leg.shank.length_m / leg.length_m());
  v.set("shank_mass_ratio", leg.shank.mass_kg / leg.mass_kg());
  v.set("leg_mass_kg", leg.mass_kg());
  return v;
}

Value complexArray(const std::vector<std::complex<double>>& ms) {
  Value a = Value::array();
  for (const auto& m : ms) a.push(Value(Value::Array{Value(m.real()), Value(m.imag())}));
  return a;
}

Value magnitudes(const std::vector<std::complex<double>>& ms) {
  Value a = Value::array();
  for (const auto& m : ms) a.push(std::abs(m));
  return a;
}

Value vector3(const Vector3& v) {
  return Value(Value::Array{Value(v[0]), Value(v[1]), Value(v[2])});
}

double nanIfInfinite(double x) { return std::isfinite(x) ? x : kNotANumber; }

// The keys the issue names for limit-cycle, and more.
void cycleSummary(const LimitCycle& c, Value* s) {
  s->set("found", c.found);
  s->set("stable", c.found && c.has_multipliers && c.stable);
  s->set("stability", c.found && c.has_multipliers ? stabilityName(c.stability) : "unknown");
  s->set("period_s", c.found ? c.period_s : kNotANumber);
  s->set("step_length_m", c.found ? c.step_length_m : kNotANumber);
  s->set("velocity_mps", c.found ? c.velocity_mps : kNotANumber);
  s->set("power_paper_w", c.found ? c.power_paper_w : kNotANumber);
  s->set("power_mechanical_w", c.found ? c.power_mechanical_w : kNotANumber);
  s->set("efficiency_paper", c.found ? c.efficiency_paper : kNotANumber);
  s->set("min_clearance_m", c.found ? c.min_clearance_m : kNotANumber);
  s->set("floquet_multipliers", magnitudes(c.multipliers));
  s->set("floquet_multipliers_complex", complexArray(c.multipliers));
  Value fp = Value::object();
  fp.set("theta", c.found ? vector3(c.start.theta_rad) : Value());
  fp.set("omega", c.found ? vector3(c.start.omega_radps) : Value());
  s->set("fixed_point", fp);
  if (c.found && !c.steps.empty()) {
    const StepRecord& first = c.steps.front();
    Value knee = Value::object();
    knee.set("time_from_step_start_s", first.knee_strike_time_s);
    knee.set("omega3_before_degps", first.knee_strike_omega_before_radps[2] * kDeg);
    knee.set("omega3_after_degps", first.knee_strike_omega_after_radps[2] * kDeg);
    knee.set("omega1_before_degps", first.knee_strike_omega_before_radps[0] * kDeg);
    knee.set("omega1_after_degps", first.knee_strike_omega_after_radps[0] * kDeg);
    s->set("knee_strike", knee);
    Value heel = Value::object();
    heel.set("omega3_before_degps", first.heel_strike_omega_before_radps[2] * kDeg);
    heel.set("omega1_after_degps", first.end_state.omega_radps[0] * kDeg);
    s->set("heel_strike", heel);
  }
  s->set("stance_knee_torque_max_nm",
         c.found ? nanIfInfinite(c.stance_knee_torque_max_nm) : kNotANumber);
  s->set("swing_knee_torque_max_nm",
         c.found ? nanIfInfinite(c.swing_knee_torque_max_nm) : kNotANumber);
  s->set("newton_iterations", c.iterations);
  s->set("residual", c.residual);
  s->set("map_evaluations", c.map_evaluations);
  if (!c.found) s->set("failure", c.failure);
}

Table stepTable(const std::vector<StepRecord>& steps) {
  Table t("steps",
          {"step", "stance", "duration_s", "length_m", "velocity_mps", "energy_paper_j",
           "work_mechanical_j", "min_clearance_m", "knee_strike_s", "omega3_knee_before_degps",
           "omega3_knee_after_degps", "stance_knee_torque_max_nm", "swing_knee_torque_max_nm"});
  for (const StepRecord& s : steps)
    t.add({s.step_index, legName(s.stance), s.duration_s, s.length_m, s.mean_velocity_mps,
           s.input_energy_paper_j, s.work_mechanical_j, s.min_clearance_m, s.knee_strike_time_s,
           s.knee_strike_omega_before_radps[2] * kDeg, s.knee_strike_omega_after_radps[2] * kDeg,
           nanIfInfinite(s.stance_knee_torque_max_nm), nanIfInfinite(s.swing_knee_torque_max_nm)});
  return t;
}

LimitCycleOptions cycleOptions(const OptionParser& p) {
  LimitCycleOptions o;
  o.tolerance = p.number("newton-tol", o.tolerance, 1e-14, 1e-2);
  o.fd_step = p.number("fd-step", o.fd_step, 1e-9, 1e-2);
  if (p.has("seed-step-length"))
    o.seed_step_lengths = p.numbers("seed-step-length", o.seed_step_lengths);
  if (p.has("seed-omega-ratio"))
    o.seed_omega_ratios = p.numbers("seed-omega-ratio", o.seed_omega_ratios);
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

// ------------------------------------------------------------------ swing-linear
Report swingLinear(const OptionParser& p) {
  const ModelSpec spec = modelSpec(p);
  const GaitModel model = buildModel(spec);
  const std::string which = p.choice("leg", "inner", {"inner", "outer"});
  SwingLegParameters sp = SwingLegParameters::fromLeg(
      model.parameters.leg(which == "inner" ? Leg::kInner : Leg::kOuter),
      model.parameters.gravity_mps2);
  SwingLegModel leg(sp);
  const SwingLinearAnalysis a = leg.analyseLinear();
  Report r;
  r.title = "Section 2: linear analysis of the two-link swing leg (fixed hip, T2 = -k theta3)";
  Value& s = r.summary;
  s.set("k_critical_positive", a.k_critical_positive);
  s.set("k_critical_negative", a.k_critical_negative);
  s.set("frequency_hz_positive", a.frequency_hz_positive);
  s.set("frequency_hz_negative", a.frequency_hz_negative);
  s.set("undamped_unstable_range",
        Value(Value::Array{Value(a.undamped_flutter_low), Value(a.undamped_flutter_high)}));
  s.set("mode_ratio_magnitude", std::abs(a.mode_ratio_positive));
  s.set("mode_ratio_phase_deg", std::arg(a.mode_ratio_positive) * kDeg);
  s.set("mode_ratio_negative_magnitude", std::abs(a.mode_ratio_negative));
  s.set("mode_ratio_negative_phase_deg", std::arg(a.mode_ratio_negative) * kDeg);
  s.set("undamped_note",
        "flutter (a complex pair leaves the imaginary axis) inside the range; above it the "
        "undamped leg diverges statically (real positive root)");
  // Check on the state matrix: the largest real part changes sign at both critical gains.
  const double gam = sp.knee_damping_nms;
  Value check = Value::object();
  check.set("growth_rate_below_positive", leg.growthRate(a.k_critical_positive - 0.01, gam));
  check.set("growth_rate_above_positive", leg.growthRate(a.k_critical_positive + 0.01, gam));
  check.set("growth_rate_above_negative", leg.growthRate(a.k_critical_negative + 0.01, gam));
  check.set("growth_rate_below_negative", leg.growthRate(a.k_critical_negative - 0.01, gam));
  s.set("eigenvalue_check", check);
  Value legv = Value::object();
  legv.set("thigh_mass_kg", sp.thigh.mass_kg);
  legv.set("thigh_length_m", sp.thigh.length_m);
  legv.set("thigh_com_m", sp.thigh.com_m);
  legv.set("thigh_inertia_kgm2", sp.thigh.inertia_kgm2);
  legv.set("shank_mass_kg", sp.shank.mass_kg);
  legv.set("shank_length_m", sp.shank.length_m);
  legv.set("shank_com_m", sp.shank.com_m);
  legv.set("shank_inertia_kgm2", sp.shank.inertia_kgm2);
  legv.set("gamma3_nms", gam);
  legv.set("gravity_mps2", sp.gravity_mps2);
  s.set("swing_leg", legv);
  const std::array<double, 5> poly = leg.characteristicPolynomial(a.k_critical_positive);
  s.set("polynomial_at_k_critical_positive",
        Value::numbers(std::vector<double>(poly.begin(), poly.end())));
  if (p.has("k")) {
    const double k = model.control.gain_nm_per_rad;
    Value e = Value::array();
    for (const auto& l : leg.eigenvalues(k, gam))
      e.push(Value(Value::Array{Value(l.real()), Value(l.imag())}));
    s.set("eigenvalues_at_k", e);
  }
  const double k_from = p.number("k-from", -6.0), k_to = p.number("k-to", 10.0),
               k_step = p.number("k-step", 0.05, 1e-4, 10.0);
  Table t("growth", {"k", "growth_rate_per_s", "frequency_hz", "growth_rate_undamped_per_s"});
  for (double k : sweepGrid(k_from, k_to, k_step)) {
    const auto e = leg.eigenvalues(k, gam);
    t.add({k, e[0].real(), std::abs(e[0].imag()) / (2.0 * kPi), leg.growthRate(k, 0.0)});
  }
  t.bulk = true;
  r.tables.push_back(t);
  r.csv_table = "growth";
  return r;
}

// ------------------------------------------------------------------ swing-sim
Report swingSim(const OptionParser& p) {
  const ModelSpec spec = modelSpec(p);
  const GaitModel model = buildModel(spec);
  SwingLegModel leg(SwingLegParameters::fromLeg(model.parameters.leg(Leg::kInner),
                                                model.parameters.gravity_mps2));
  const std::string which = p.choice("case", "all", {"all", "fig3", "fig4", "small"});
  const double k = p.has("k") ? model.control.gain_nm_per_rad : 6.0;
  const double k_small = p.number("small-k", 1.6);
  const double sample = p.number("sample-period", 0.005, 1e-4, 1.0);
  const double tol = p.number("tolerance", 1e-10, 1e-14, 1e-3);
  {
    const double figures = which == "all" ? 2.0 : (which == "small" ? 0.0 : 1.0);
    const double per_figure = std::floor(p.number("duration", 10.0, 0.1, 1e5) / sample) + 1.0;
    const bool small = which == "all" || which == "small";
    const double small_samples =
        small ? std::floor(p.number("small-duration", 5000.0, 1.0, 1e6) / std::max(sample, 0.01)) +
                    1.0
              : 0.0;
    const std::string at = " at --sample-period " + p.text("sample-period", "0.005");
    requireRows(small_samples, kMaxUnprintedSamples,
                "--small-duration " + p.text("small-duration", "5000") + at,
                "use a shorter --small-duration");
    requireRows(figures * per_figure + (p.flagSet("small-history") ? small_samples : 0.0), kMaxRows,
                "--case " + which + ", --duration " + p.text("duration", "10") + at +
                    (p.flagSet("small-history") ? " and --small-history" : ""),
                "use a larger --sample-period or shorter durations");
  }
  Report r;
  r.title = "Section 2: the self-excited swing leg (Figs. 3, 4) and the small limit cycle";
  Table hist("history", {"case", "t_s", "theta2_rad", "theta3_rad", "omega2_radps", "omega3_radps",
                         "torque_nm", "knee_locked", "knee_x_m", "knee_y_m", "tip_x_m", "tip_y_m"});
  hist.bulk = true;
  auto add = [&](const std::string& name, const SwingSimulation& sim) {
    const double l2 = leg.parameters().thigh.length_m, l3 = leg.parameters().shank.length_m;
    for (const SwingSample& x : sim.samples) {
      const double kx = l2 * std::sin(x.theta2_rad), ky = -l2 * std::cos(x.theta2_rad);
      hist.add({name, x.time_s, x.theta2_rad, x.theta3_rad, x.omega2_radps, x.omega3_radps,
                x.torque_nm, x.knee_locked, kx, ky, kx + l3 * std::sin(x.theta3_rad),
                ky - l3 * std::cos(x.theta3_rad)});
    }
  };
  auto oscillation = [](const SwingOscillation& o) {
    Value v = Value::object();
    v.set("valid", o.valid);
    v.set("period_s", o.period_s);
    v.set("amplitude_theta2_rad", o.amplitude2_rad);
    v.set("amplitude_theta3_rad", o.amplitude3_rad);
    v.set("amplitude_ratio_2_over_3",
          o.amplitude3_rad > 0 ? o.amplitude2_rad / o.amplitude3_rad : kNotANumber);
    v.set("peak_theta2_rad", o.peak2_rad);
    v.set("peak_theta3_rad", o.peak3_rad);
    v.set("theta3_lag_deg", o.lag3_deg);
    v.set("theta3_peak_growth_per_cycle", o.growth_per_cycle);
    return v;
  };
  if (which == "all" || which == "fig3") {
    SwingSimOptions o;
    o.gain_nm_per_rad = k;
    o.stopper = false;
    o.theta2_rad = o.theta3_rad = 0.01;
    o.duration_s = p.number("duration", 10.0, 0.1, 1e5);
    o.sample_period_s = sample;
    o.tolerance = tol;
    const SwingSimulation sim = leg.simulate(o);
    Value v = Value::object();
    v.set("k", k);
    v.set("stopper", false);
    // The paper's stick figure shows 7.9-9.0 s: the last whole cycle before 9 s.
    v.set("last_cycle_before_9_s", oscillation(measureOscillation(sim.samples, 5.0, 9.0, 1)));
    v.set("last_cycle_before_end",
          oscillation(measureOscillation(sim.samples, 0.0, o.duration_s, 1)));
    r.summary.set("fig3", v);
    add("fig3", sim);
  }
  if (which == "all" || which == "fig4") {
    SwingSimOptions o;
    o.gain_nm_per_rad = k;
    o.stopper = true;
    o.theta2_rad = 0.0;
    o.theta3_rad = 0.4;
    o.duration_s = p.number("duration", 10.0, 0.1, 1e5);
    o.sample_period_s = sample;
    o.tolerance = tol;
    const SwingSimulation sim = leg.simulate(o);
    Value v = Value::object();
    v.set("k", k);
    v.set("stopper", true);
    v.set("knee_strikes", sim.knee_strikes);
    v.set("knee_releases", sim.knee_releases);
    v.set("energy_lost_at_knee_j", sim.energy_lost_at_knee_j);
    // The paper's stick figure shows 7.7-8.5 s: the last whole cycle before 8.5 s.
    v.set("last_cycle_before_8_5_s", oscillation(measureOscillation(sim.samples, 4.0, 8.5, 1)));
    v.set("last_cycle_before_end",
          oscillation(measureOscillation(sim.samples, 0.0, o.duration_s, 1)));
    r.summary.set("fig4", v);
    add("fig4", sim);
  }
  if (which == "all" || which == "small") {
    SwingSimOptions o;
    o.gain_nm_per_rad = k_small;
    o.stopper = p.flagSet("small-stopper");
    o.theta2_rad = o.theta3_rad = 0.01;
    if (o.stopper) o.theta3_rad = 0.02;
    o.duration_s = p.number("small-duration", 5000.0, 1.0, 1e6);
    o.sample_period_s = std::max(sample, 0.01);
    o.tolerance = tol;
    const SwingSimulation sim = leg.simulate(o);
    Value v = Value::object();
    v.set("k", k_small);
    v.set("stopper", o.stopper);
    v.set("duration_s", o.duration_s);
    const double t_end = o.duration_s;
    const SwingOscillation last = measureOscillation(sim.samples, t_end - 20.0, t_end);
    v.set("last_20_s", oscillation(last));
    v.set("first_20_s", oscillation(measureOscillation(sim.samples, 0.0, 20.0)));
    v.set("steady", last.valid && std::abs(last.growth_per_cycle - 1.0) < 1e-4);
    const SwingLinearAnalysis a = leg.analyseLinear();
    v.set("linear_growth_rate_per_s", leg.growthRate(k_small, leg.parameters().knee_damping_nms));
    v.set("linear_mode_ratio_magnitude", std::abs(a.mode_ratio_positive));
    v.set("linear_mode_ratio_phase_deg", std::arg(a.mode_ratio_positive) * kDeg);
    r.summary.set("small", v);
    if (p.flagSet("small-history")) add("small", sim);
  }
  r.tables.push_back(hist);
  r.csv_table = "history";
  return r;
}

// ------------------------------------------------------------------ limit-cycle
Report limitCycle(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const int map_steps = static_cast<int>(p.integer("map-steps", 0, 0, 2));
  const double tol = p.number("tolerance", 1e-10, 1e-14, 1e-3);
  GaitSystem system(model.parameters, model.control, analysisSimulatorOptions(tol), map_steps);
  const LimitCycleOptions o = cycleOptions(p);
  const std::string method = p.choice("method", "fd", {"fd", "variational", "both"});
  const auto t0 = std::chrono::steady_clock::now();
  LimitCycle c;
  Value homotopy = Value::array();
  std::string homotopy_end;
  if (p.has("continue-from")) {
    // Natural-parameter continuation from a model that has a gait to the requested one: the named
    // options start at the given values and move linearly to the requested ones.
    const ModelSpec target = modelSpec(p);
    ModelSpec from = target;
    std::stringstream in(p.text("continue-from"));
    std::string item;
    while (std::getline(in, item, ',')) {
      const size_t eq = item.find('=');
      char* end = nullptr;
      const double value = eq == std::string::npos ? 0.0 : std::strtod(item.c_str() + eq + 1, &end);
      if (eq == std::string::npos || !end || *end != '\0')
        throw UsageError("--continue-from: expected NAME=VALUE[,NAME=VALUE..], got '" + item + "'");
      const std::string name = item.substr(0, eq);
      if (name == "k")
        from.k = value;
      else if (name == "knee-offset-deg")
        from.knee_offset_deg = value;
      else if (name == "slope-deg")
        from.slope_deg = value;
      else if (name == "restitution")
        from.restitution = value;
      else if (name == "gamma")
        from.gamma_nms = value;
      else
        throw UsageError("--continue-from: " + name +
                         " cannot be continued (k, knee-offset-deg, slope-deg, "
                         "restitution, gamma)");
    }
    const GaitModel start_model = buildModel(from);
    const WalkerParameters& a = start_model.parameters;
    const WalkerParameters& b = model.parameters;
    const double ka = start_model.control.gain_nm_per_rad, kb = model.control.gain_nm_per_rad;
    const int n = static_cast<int>(p.integer("continuation-steps", 20, 1, 10000));
    auto at = [&](double lambda) {
      WalkerParameters q = b;
      for (int leg = 0; leg < 2; ++leg) {
        q.legs[leg].knee_offset_rad =
            a.legs[leg].knee_offset_rad +
            lambda * (b.legs[leg].knee_offset_rad - a.legs[leg].knee_offset_rad);
        q.legs[leg].knee_damping_nms =
            a.legs[leg].knee_damping_nms +
            lambda * (b.legs[leg].knee_damping_nms - a.legs[leg].knee_damping_nms);
      }
      q.slope_rad = a.slope_rad + lambda * (b.slope_rad - a.slope_rad);
      q.heel_strike_velocity_factor =
          a.heel_strike_velocity_factor +
          lambda * (b.heel_strike_velocity_factor - a.heel_strike_velocity_factor);
      return q;
    };
    {
      GaitSystem s0(at(0.0), start_model.control, analysisSimulatorOptions(tol), map_steps);
      c = findLimitCycle(s0, o);
    }
    double lambda = 0.0, dl = 1.0 / n;
    auto record = [&](double l, const LimitCycle& cycle) {
      Value v = Value::object();
      v.set("lambda", l);
      v.set("found", cycle.found);
      v.set("stable", cycle.found && cycle.stable);
      v.set("step_length_m", cycle.found ? cycle.step_length_m : kNotANumber);
      v.set("min_clearance_m", cycle.found ? cycle.min_clearance_m : kNotANumber);
      v.set("largest_multiplier",
            cycle.multipliers.empty() ? kNotANumber : std::abs(cycle.multipliers.front()));
      homotopy.push(v);
    };
    record(0.0, c);
    if (!c.found)
      homotopy_end = "no gait at the start of the continuation: " + c.failure.substr(0, 200);
    while (c.found && lambda < 1.0 - 1e-12) {
      const double next = std::min(1.0, lambda + dl);
      walker_control::SelfExcitationConfig control = model.control;
      control.gain_nm_per_rad = ka + next * (kb - ka);
      GaitSystem sl(at(next), control, analysisSimulatorOptions(tol), map_steps);
      LimitCycle cn = solveLimitCycle(sl, c.fixed_point, o);
      if (!cn.found) {
        if (dl > 1.0 / (16.0 * n)) {
          dl *= 0.5;
          continue;
        }
        homotopy_end = "the branch ends between lambda = " + formatNumber(lambda, 4) + " and " +
                       formatNumber(next, 4) + ": " + cn.failure.substr(0, 200);
        record(next, cn);
        c = cn;
        break;
      }
      lambda = next;
      c = cn;
      record(lambda, c);
    }
  } else
    c = findLimitCycle(system, o);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Report r;
  r.title = "Limit cycle (fixed point of the step map, section just after heel strike)";
  cycleSummary(c, &r.summary);
  if (p.has("continue-from")) {
    r.summary.set("continuation", homotopy);
    if (!homotopy_end.empty()) r.summary.set("continuation_end", homotopy_end);
  }
  r.summary.set("model", modelSummary(model));
  r.summary.set("map_steps", system.mapSteps());
  r.summary.set("jacobian_method", method == "fd" ? "central differences"
                                   : method == "variational"
                                       ? "variational equations with saltation"
                                       : "both");
  if (c.found && method != "fd") {
    const VariationalResult v =
        variationalJacobian(system, c.fixed_point, -1, std::min(tol, 1e-11));
    if (v.ok) {
      const auto mv = multipliersOf(v.jacobian);
      r.summary.set("floquet_multipliers_variational", magnitudes(mv));
      r.summary.set("floquet_multipliers_variational_complex", complexArray(mv));
      if (method == "both" && c.has_multipliers) {
        r.summary.set("jacobian_max_difference", (v.jacobian - c.jacobian).cwiseAbs().maxCoeff());
        double d = 0.0;
        for (size_t i = 0; i < mv.size() && i < c.multipliers.size(); ++i)
          d = std::max(d, std::abs(mv[i] - c.multipliers[i]));
        r.summary.set("multiplier_max_difference", d);
      }
      if (method == "variational") {
        r.summary.set("floquet_multipliers", magnitudes(mv));
        r.summary.set("floquet_multipliers_complex", complexArray(mv));
        bool stable = false;
        const Stability st = classify(mv, &stable);
        r.summary.set("stable", stable);
        r.summary.set("stability", stabilityName(st));
      }
    } else
      r.summary.set("variational_failure", v.failure);
  }
  r.summary.set("elapsed_s", elapsed);
  r.tables.push_back(stepTable(c.steps));
  return r;
}

// ------------------------------------------------------------------ k-range
GainRangeOptions rangeOptions(const OptionParser& p) {
  GainRangeOptions o;
  o.k_min = p.number("k-min", o.k_min, -200.0, 200.0);
  o.k_max = p.number("k-max", o.k_max, -200.0, 200.0);
  o.coarse_step = p.number("k-coarse-step", o.coarse_step, 1e-4, 10.0);
  o.resolution = p.number("k-resolution", o.resolution, 1e-6, 10.0);
  if (!(o.k_max > o.k_min)) throw UsageError("--k-max must be > --k-min");
  return o;
}

void addRangeOptions(OptionParser& p) {
  p.section("stable range of k");
  p.add("k-min", "K", "lower end of the scan", "0");
  p.add("k-max", "K", "upper end of the scan", "30");
  p.add("k-coarse-step", "DK", "continuation step in k", "0.25");
  p.add("k-resolution", "DK", "bisection width at each end", "0.01");
}

Value boundaryValue(const GainBoundary& b) {
  Value v = Value::object();
  v.set("k_last_stable", b.k_stable);
  v.set("k_first_unstable", b.k_beyond);
  v.set("at_scan_limit", b.at_limit);
  v.set("how", b.how);
  v.set("multiplier_beyond",
        Value(Value::Array{Value(b.multiplier_real), Value(b.multiplier_imag)}));
  v.set("largest_multiplier_at_last_stable", b.multiplier_at_stable);
  v.set("clearance_at_last_stable_m", b.clearance_at_stable_m);
  v.set("step_length_at_last_stable_m", b.step_length_at_stable_m);
  return v;
}

Report kRange(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const double tol = p.number("tolerance", 1e-10, 1e-14, 1e-3);
  GaitSystem system(model.parameters, model.control, analysisSimulatorOptions(tol),
                    static_cast<int>(p.integer("map-steps", 0, 0, 2)));
  const GainRange g = stableGainRange(system, model.control.gain_nm_per_rad, nullptr,
                                      rangeOptions(p), cycleOptions(p));
  Report r;
  r.title = "Stable range of the gain k (continuation and bisection of the fixed point)";
  r.summary.set("model", modelSummary(model));
  r.summary.set("found", g.found);
  r.summary.set("k_low", g.low);
  r.summary.set("k_high", g.high);
  r.summary.set("k_optimum", g.optimum);
  r.summary.set("lower", boundaryValue(g.lower));
  r.summary.set("upper", boundaryValue(g.upper));
  r.summary.set("limit_cycle_solves", g.solves);
  if (!g.found) r.summary.set("failure", g.failure);
  return r;
}

// ------------------------------------------------------------------ sweep
Report sweep(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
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
  // Validate the grid and the parameter values before starting.
  for (double v : sweepGrid(o.from, o.to, o.step)) {
    WalkerParameters test = model.parameters;
    applyParameter(&test, o.parameter, v, o.mass_scaling);
    const std::string error = validate(test);
    if (!error.empty())
      throw std::invalid_argument("--param " + p.text("param") + " = " + formatNumber(v) + ": " +
                                  error);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<SweepPoint> points = runSweep(model, o);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Report r;
  r.title = std::string("Sweep of ") + sweepParameterName(o.parameter);
  const bool gain = o.parameter == SweepParameter::kGain;
  std::vector<std::string> columns{"index", gain ? "k" : sweepParameterName(o.parameter)};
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
  Table t("points", columns);
  Value intervals = Value::array();
  Value transitions = Value::array();
  bool in_stable = false;
  double interval_start = 0.0, last_stable = 0.0;
  std::string previous_state;
  double previous_value = 0.0;
  for (const SweepPoint& pt : points) {
    const LimitCycle& c = pt.gait;
    const bool stable = c.found && c.has_multipliers && c.stable;
    std::vector<Value> row{pt.index, pt.value};
    if (!gain) {
      const LegParameters& leg = pt.parameters.leg(Leg::kInner);
      row.insert(row.end(), {leg.thigh.length_m, leg.shank.length_m, leg.thigh.mass_kg,
                             leg.shank.mass_kg, pt.range.low, pt.range.high, pt.range.optimum,
                             pt.range.lower.how, pt.range.upper.how, pt.k});
    }
    auto mult = [&](size_t i) {
      return i < c.multipliers.size() ? Value(std::abs(c.multipliers[i])) : Value();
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
                           s0 ? s0->knee_strike_omega_before_radps[2] * kDeg : kNotANumber,
                           s0 ? s0->knee_strike_omega_after_radps[2] * kDeg : kNotANumber,
                           c.found ? c.fixed_point[0] : kNotANumber,
                           c.found ? c.fixed_point[1] : kNotANumber,
                           c.found ? c.fixed_point[2] : kNotANumber,
                           c.found ? c.fixed_point[3] : kNotANumber,
                           c.found ? "" : c.failure.substr(0, 160)});
    t.add(row);
    const std::string state =
        !c.found ? "no fixed point" : (stable ? "stable" : stabilityName(c.stability));
    if (!previous_state.empty() && state != previous_state) {
      Value tr = Value::object();
      tr.set("between", Value(Value::Array{Value(previous_value), Value(pt.value)}));
      tr.set("from", previous_state);
      tr.set("to", state);
      transitions.push(tr);
    }
    previous_state = state;
    previous_value = pt.value;
    if (stable && !in_stable) {
      in_stable = true;
      interval_start = pt.value;
    }
    if (stable) last_stable = pt.value;
    if (!stable && in_stable) {
      in_stable = false;
      intervals.push(Value(Value::Array{Value(interval_start), Value(last_stable)}));
    }
  }
  if (in_stable) intervals.push(Value(Value::Array{Value(interval_start), Value(last_stable)}));
  r.summary.set("model", modelSummary(model));
  r.summary.set("param", sweepParameterName(o.parameter));
  r.summary.set("from", o.from);
  r.summary.set("to", o.to);
  r.summary.set("step", o.step);
  r.summary.set("mass_scaling", o.mass_scaling == MassScaling::kSquare ? "square" : "constant");
  r.summary.set("k_mode",
                gain ? "swept" : (o.optimum_k ? "optimum (middle of the stable range)" : "fixed"));
  r.summary.set("shard", std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count));
  r.summary.set("points", points.size());
  r.summary.set("stable_intervals", intervals);
  r.summary.set("transitions", transitions);
  r.summary.set("threads", o.threads);
  r.summary.set("elapsed_s", elapsed);
  r.tables.push_back(t);
  r.csv_table = "points";
  return r;
}

// ------------------------------------------------------------------ bifurcation (orbit diagram)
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
  {
    const size_t n = sweepGrid(o.from, o.to, o.step).size();
    requireRows(static_cast<double>(o.shard.end(n) - o.shard.begin(n)) * o.record_steps, kMaxRows,
                std::to_string(o.shard.end(n) - o.shard.begin(n)) +
                    " values of k (--from, --to, --step) x --record " +
                    std::to_string(o.record_steps),
                "use a larger --step, a smaller --record or --shard i/n");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<OrbitPoint> points = runOrbitDiagram(model, o);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
    // How many distinct step lengths the recorded steps show (1: period 1, 2: period 2, ...).
    std::vector<double> distinct;
    for (double l : lengths) {
      bool seen = false;
      for (double d : distinct) seen = seen || std::abs(d - l) < 1e-4;
      if (!seen) distinct.push_back(l);
    }
    Value v = Value::object();
    v.set("k", pt.k);
    v.set("outcome", pt.outcome);
    v.set("distinct_step_lengths", static_cast<int>(distinct.size()));
    summary.push(v);
  }
  r.summary.set("model", modelSummary(model));
  r.summary.set("integrator", p.text("integrator", "adaptive"));
  r.summary.set("transient_steps", o.transient_steps);
  r.summary.set("record_steps", o.record_steps);
  r.summary.set("shard", std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count));
  r.summary.set("per_k", summary);
  r.summary.set("elapsed_s", elapsed);
  r.tables.push_back(t);
  r.csv_table = "orbit";
  return r;
}

// ------------------------------------------------------------------ simulate and its helpers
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

Report simulate(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const SimulatorOptions so = integratorOptions(p, 1e-10);
  GaitSystem system(model.parameters, model.control, so);
  HybridState start;
  Value start_info = Value::object();
  if (p.flagSet("from-limit-cycle")) {
    GaitSystem exact(model.parameters, model.control);
    const LimitCycle c = findLimitCycle(exact, LimitCycleOptions());
    if (!c.found)
      throw std::runtime_error("--from-limit-cycle: no limit cycle found: " + c.failure);
    start = c.start;
    start_info.set("from", "limit cycle");
  } else {
    const double length = p.number("step-length", 0.22, 0.01, 1.5);
    const double ratio = p.number("omega-ratio", 7.53, 0.0, 100.0);
    const std::string stance = p.choice("stance", "inner", {"inner", "outer"});
    start = paperInitialState(system.model(), length, stance == "inner" ? Leg::kInner : Leg::kOuter,
                              ratio);
    if (p.has("omega1")) start.omega_radps[0] = p.number("omega1", 0.0, -20.0, 20.0);
    start_info.set("from", "paperInitialState");
    start_info.set("step_length_m", length);
    start_info.set("omega_ratio", ratio);
  }
  start_info.set("theta", vector3(start.theta_rad));
  start_info.set("omega", vector3(start.omega_radps));
  const int steps = static_cast<int>(p.integer("steps", 10, 0, 1000000));
  const double duration = p.number("duration", 0.0, 0.0, 1e6);
  const double period = p.number("sample-period", 0.002, 1e-5, 10.0);
  if (duration > 0.0)
    requireRows(std::floor(duration / period) + 1.0, kMaxRows,
                "--duration " + p.text("duration") + " at --sample-period " +
                    p.text("sample-period", "0.002"),
                "use a larger --sample-period or a shorter --duration");
  Simulator& sim = system.simulator();
  History h;
  h.table.bulk = true;
  std::vector<StepRecord> records;
  Table events("events", {"t_s", "event", "step", "stance", "theta1_rad", "theta2_rad",
                          "theta3_rad", "omega1_before_radps", "omega2_before_radps",
                          "omega3_before_radps", "omega1_after_radps", "omega2_after_radps",
                          "omega3_after_radps", "energy_lost_j", "swing_tip_height_m"});
  const WalkerModel& m = system.model();
  sim.onStep([&](const StepRecord& r) { records.push_back(r); });
  sim.onEvent([&](const GaitEventRecord& e) {
    events.add({e.time_s, eventName(e.type), e.step_index, legName(e.stance), e.theta_rad[0],
                e.theta_rad[1], e.theta_rad[2], e.omega_before_radps[0], e.omega_before_radps[1],
                e.omega_before_radps[2], e.omega_after_radps[0], e.omega_after_radps[1],
                e.omega_after_radps[2], e.energy_lost_j,
                m.swingTipPosition(e.stance, e.theta_rad).y()});
  });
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
    sim.advanceSteps(steps, steps * so.max_step_duration_s + 1.0);
  Report r;
  r.title = "Simulation";
  r.summary.set("model", modelSummary(model));
  r.summary.set("integrator", p.text("integrator", "adaptive"));
  r.summary.set("start", start_info);
  r.summary.set("outcome", sim.stopped() ? eventName(sim.stopReason()) : "walking");
  r.summary.set("steps", static_cast<int>(records.size()));
  r.summary.set("end_time_s", sim.state().time_s);
  if (!records.empty()) {
    const size_t n = std::min<size_t>(4, records.size());
    double d = 0.0, l = 0.0;
    for (size_t i = records.size() - n; i < records.size(); ++i) {
      d += records[i].duration_s;
      l += records[i].length_m;
    }
    r.summary.set("last_steps_mean_duration_s", d / n);
    r.summary.set("last_steps_mean_length_m", l / n);
  }
  r.tables.push_back(h.table);
  r.tables.push_back(stepTable(records));
  r.tables.push_back(events);
  r.csv_table = "samples";
  return r;
}

// ------------------------------------------------------------------ knee-torque (Fig. 7)
Report kneeTorque(const OptionParser& p) {
  ModelSpec spec = modelSpec(p);
  const std::vector<double> offsets = p.numbers("offsets-deg", {0.0, 2.0});
  const double period = p.number("sample-period", 0.001, 1e-5, 1.0);
  Report r;
  r.title = "Fig. 7: knee torques over one step (negative: the stopper holds the knee straight)";
  Table t("samples", {"knee_offset_deg", "motion", "t_s", "phase", "theta1_minus_pi_rad",
                      "theta2_rad", "theta3_rad", "stance_knee_torque_nm", "swing_knee_torque_nm"});
  t.bulk = true;
  struct Sample {
    HybridState state;
    double hip_torque_nm;
  };
  // One step of a cycle, sampled.
  auto sampleStep = [&](GaitSystem& system, const LimitCycle& c) {
    std::vector<Sample> samples;
    Simulator& sim = system.simulator();
    sim.onStep(nullptr);
    sim.onEvent(nullptr);
    sim.reset(c.start);
    sim.onSample(period, [&](const HybridState& s, const SampleExtras& e) {
      samples.push_back({s, e.hip_torque_nm});
    });
    sim.advanceSteps(1);
    sim.onSample(0.0, nullptr);
    return samples;
  };
  struct Summary {
    double max = -1e300, min = 1e300, unloaded = 0.0, swing_max = -1e300;
  };
  auto addRows = [&](double off, const std::string& motion, const WalkerModel& m,
                     const std::vector<Sample>& samples) {
    Summary sum;
    const double offset = m.parameters().leg(Leg::kInner).knee_offset_rad;
    for (size_t i = 0; i < samples.size(); ++i) {
      const HybridState& s = samples[i].state;
      Vector3 theta = s.theta_rad;
      if (s.phase == Phase::kKneeLocked)
        theta[2] = theta[1] - offset;  // the locked swing knee sits on this model's stopper
      const KneeTorques k =
          m.kneeTorques(s.stance, s.phase, theta, s.omega_radps, samples[i].hip_torque_nm);
      t.add({off, motion, s.time_s, static_cast<int>(s.phase), theta[0] - kPi, theta[1], theta[2],
             k.stance_nm, s.phase == Phase::kKneeLocked ? Value(k.swing_nm) : Value()});
      sum.max = std::max(sum.max, k.stance_nm);
      sum.min = std::min(sum.min, k.stance_nm);
      if (k.stance_nm > 0.0 && i > 0) sum.unloaded += s.time_s - samples[i - 1].state.time_s;
      if (s.phase == Phase::kKneeLocked) sum.swing_max = std::max(sum.swing_max, k.swing_nm);
    }
    Value v = Value::object();
    v.set("stance_knee_torque_max_nm", sum.max);
    v.set("stance_knee_torque_min_nm", sum.min);
    v.set("stance_knee_unloaded_s", sum.unloaded);
    v.set("swing_knee_torque_max_phase2_nm", sum.swing_max > -1e299 ? sum.swing_max : kNotANumber);
    return v;
  };
  // The paper's reading: the motion of the offset-free gait, the torques of a stopper with the
  // offset.
  ModelSpec base_spec = spec;
  base_spec.knee_offset_deg = 0.0;
  const GaitModel base = buildModel(base_spec);
  GaitSystem base_system(base.parameters, base.control);
  const LimitCycle c0 = findLimitCycle(base_system, LimitCycleOptions());
  if (!c0.found) throw std::runtime_error("no limit cycle without knee offset: " + c0.failure);
  const std::vector<Sample> base_samples = sampleStep(base_system, c0);
  Value per = Value::array();
  for (double off : offsets) {
    spec.knee_offset_deg = off;
    const GaitModel model = buildModel(spec);
    WalkerModel m(model.parameters);
    Value v = Value::object();
    v.set("knee_offset_deg", off);
    v.set("on_offset_free_gait", addRows(off, "offset-free gait", m, base_samples));
    // And the gait of the model with the offset itself, when it has one.
    GaitSystem system(model.parameters, model.control);
    const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
    v.set("own_gait_found", c.found);
    if (c.found)
      v.set("own_gait", addRows(off, "own gait", system.model(), sampleStep(system, c)));
    else
      v.set("own_gait_failure", c.failure.substr(0, 300));
    per.push(v);
  }
  r.summary.set("k", base.control.gain_nm_per_rad);
  r.summary.set("step_duration_s", c0.steps.empty() ? kNotANumber : c0.steps.front().duration_s);
  r.summary.set("per_offset", per);
  r.tables.push_back(t);
  r.csv_table = "samples";
  return r;
}

// ------------------------------------------------------------------ clearance (Figs. 9, 14, 16)
Report clearance(const OptionParser& p) {
  const ModelSpec spec = modelSpec(p);
  const GaitModel base = buildModel(spec);
  const SweepParameter param = parseSweepParameter(p.text("param", "k"));
  std::vector<double> defaults;
  switch (param) {
    case SweepParameter::kGain:
      defaults = {5.0, 6.0, 7.0};
      break;
    case SweepParameter::kLegLength:
      defaults = {0.6, 0.8, 1.0};
      break;
    case SweepParameter::kShankLengthRatio:
      defaults = {0.44, 0.5, 0.62, 0.75};
      break;
    case SweepParameter::kShankMassRatio:
      defaults = {0.1, 0.3, 0.5, 0.7};
      break;
  }
  const std::vector<double> values = p.numbers("values", defaults);
  const bool optimum = p.choice("k-mode", "optimum", {"optimum", "fixed"}) == "optimum";
  const MassScaling scaling =
      p.choice("mass-scaling", "constant", {"constant", "square"}) == "square"
          ? MassScaling::kSquare
          : MassScaling::kConstant;
  const double period = p.number("sample-period", 0.002, 1e-5, 1.0);
  Report r;
  r.title = "Swing-tip clearance over one step of the limit cycle";
  Table t("clearance", {"value", "k", "t_s", "phase", "tip_height_m", "tip_x_m"});
  t.bulk = true;
  Value per = Value::array();
  for (double value : values) {
    WalkerParameters params = base.parameters;
    applyParameter(&params, param, value, scaling);
    const std::string error = validate(params);
    if (!error.empty())
      throw std::invalid_argument("--values " + formatNumber(value) + ": " + error);
    walker_control::SelfExcitationConfig control = base.control;
    if (param == SweepParameter::kGain) control.gain_nm_per_rad = value;
    GaitSystem system(params, control);
    Value v = Value::object();
    v.set("value", value);
    if (param != SweepParameter::kGain && optimum) {
      const GainRange g = stableGainRange(system, control.gain_nm_per_rad, nullptr,
                                          GainRangeOptions(), LimitCycleOptions());
      v.set("k_low", g.low);
      v.set("k_high", g.high);
      if (g.found) system.setGain(g.optimum);
    }
    const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
    v.set("k", system.control().gain_nm_per_rad);
    v.set("found", c.found);
    v.set("min_clearance_m", c.found ? c.min_clearance_m : kNotANumber);
    per.push(v);
    if (!c.found) continue;
    Simulator& sim = system.simulator();
    const WalkerModel& m = system.model();
    sim.onStep(nullptr);
    sim.onEvent(nullptr);
    sim.reset(c.start);
    const double k = system.control().gain_nm_per_rad;
    sim.onSample(period, [&](const HybridState& s, const SampleExtras&) {
      const Vector2 tip = m.swingTipPosition(s.stance, s.theta_rad);
      t.add({value, k, s.time_s, static_cast<int>(s.phase), tip.y(), s.stance_foot_m - tip.x()});
    });
    sim.advanceSteps(1);
    sim.onSample(0.0, nullptr);
  }
  r.summary.set("model", modelSummary(base));
  r.summary.set("param", sweepParameterName(param));
  r.summary.set("per_value", per);
  r.tables.push_back(t);
  r.csv_table = "clearance";
  return r;
}

// ------------------------------------------------------------------ basin
Report basin(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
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
  {
    const size_t points = o.length_count * o.rate_count;  // <= 10^10: no overflow
    const double here = static_cast<double>(o.shard.end(points) - o.shard.begin(points));
    requireRows(here, kMaxRows,
                "--length-count " + std::to_string(o.length_count) + " x --rate-count " +
                    std::to_string(o.rate_count) +
                    (o.shard.count > 1 ? " (shard " + p.text("shard") + ")" : std::string()),
                "use fewer points or split the grid with --shard i/n, n >= " +
                    count(std::ceil(static_cast<double>(points) / kMaxRows)));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const BasinResult b = runBasin(model, o);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  // Section 4.1's line: theta1' = 7.53 theta0, step lengths 0.05..0.30 m (shard 0 only).
  if (o.shard.index == 0 && b.gait.found && !p.flagSet("no-paper-line")) {
    GaitSystem system(model.parameters, model.control, analysisSimulatorOptions(o.tolerance));
    std::vector<Section> orbit{b.gait.fixed_point};
    if (b.gait.steps.size() >= 2) orbit.push_back(GaitSystem::sectionOf(b.gait.steps[0].end_state));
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
    r.summary.set("paper_line_7_53", line);
    r.summary.set("paper_line_converging_step_lengths_m", conv);
  }
  r.summary.set("shard", std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count));
  r.summary.set("threads", o.threads);
  r.summary.set("elapsed_s", elapsed);
  t.bulk = b.cells.size() > 200;
  r.tables.push_back(t);
  r.csv_table = "cells";
  return r;
}

// ------------------------------------------------------------------ timestep (Section 4.1 / 4.2)
Report timestep(const OptionParser& p) {
  const GaitModel model = buildModel(modelSpec(p));
  const int transient = static_cast<int>(p.integer("transient", 20, 0, 100000));
  const int record = static_cast<int>(p.integer("steps", 40, 2, 100000));
  GaitSystem exact(model.parameters, model.control);
  const LimitCycle c = findLimitCycle(exact, LimitCycleOptions());
  if (!c.found) throw std::runtime_error("no limit cycle to start from: " + c.failure);
  struct Scheme {
    std::string name;
    IntegratorKind kind;
    double dt;
    double heel_m = 0.4e-3;
    double knee_rad = 0.007;
  };
  // The paper's thresholds: 0.4 mm and 0.007 rad for its 2 ms step (Section 4.2); at 0.25 ms it
  // reports an accuracy of 0.05 mm and 0.0002 rad (Section 4.1), used here as the finer thresholds.
  const std::vector<Scheme> schemes{
      {"exact events, DOPRI5 tol 1e-10", IntegratorKind::kAdaptive, 0.0},
      {"exact events, RK4 0.25 ms", IntegratorKind::kFixedStep, 0.25e-3},
      {"exact events, RK4 2 ms", IntegratorKind::kFixedStep, 2e-3},
      {"paper thresholds 0.4 mm / 0.007 rad, RK4 2 ms", IntegratorKind::kPaperFixedStep, 2e-3},
      {"paper thresholds 0.4 mm / 0.007 rad, RK4 0.25 ms", IntegratorKind::kPaperFixedStep,
       0.25e-3},
      {"paper thresholds 0.05 mm / 0.0002 rad, RK4 0.25 ms", IntegratorKind::kPaperFixedStep,
       0.25e-3, 0.05e-3, 0.0002}};
  Report r;
  r.title = "Time-step sensitivity: the paper's fixed-step scheme against exact event location";
  Table t("schemes", {"scheme", "dt_s", "outcome", "steps_walked", "steps", "period_mean_s",
                      "period_min_s", "period_max_s", "step_length_mean_m", "step_length_min_m",
                      "step_length_max_m", "velocity_mps", "power_paper_w", "heel_height_min_m",
                      "heel_height_max_m", "period_error_s", "step_length_error_m"});
  Table steps("steps", {"scheme", "n", "duration_s", "length_m"});
  steps.bulk = true;
  double exact_period = c.period_s, exact_length = c.step_length_m;
  for (const Scheme& s : schemes) {
    SimulatorOptions so = analysisSimulatorOptions();
    so.integrator.kind = s.kind;
    if (s.dt > 0.0) so.integrator.fixed_step_s = s.dt;
    so.integrator.paper_heel_height_m = s.heel_m;
    so.integrator.paper_knee_angle_rad = s.knee_rad;
    GaitSystem system(model.parameters, model.control, so);
    Simulator& sim = system.simulator();
    std::vector<StepRecord> records;
    double hmin = 1e9, hmax = -1e9;
    const WalkerModel& m = system.model();
    int n = 0;
    sim.onStep([&](const StepRecord& rec) {
      if (n++ >= transient) records.push_back(rec);
    });
    sim.onEvent([&](const GaitEventRecord& e) {
      if (n < transient) return;
      if (e.type == EventType::kHeelStrike) {
        const double h = m.swingTipPosition(e.stance, e.theta_rad).y();
        hmin = std::min(hmin, h);
        hmax = std::max(hmax, h);
      }
    });
    sim.reset(c.start);
    sim.advanceSteps(transient + record, (transient + record) * so.max_step_duration_s + 1.0);
    double pmin = 1e9, pmax = -1e9, psum = 0.0, lmin = 1e9, lmax = -1e9, lsum = 0.0, tt = 0.0,
           e = 0.0;
    for (size_t i = 0; i + 1 < records.size(); i += 2) {
      const double period = records[i].duration_s + records[i + 1].duration_s;
      pmin = std::min(pmin, period);
      pmax = std::max(pmax, period);
      psum += period;
    }
    for (size_t i = 0; i < records.size(); ++i) {
      lmin = std::min(lmin, records[i].length_m);
      lmax = std::max(lmax, records[i].length_m);
      lsum += records[i].length_m;
      tt += records[i].duration_s;
      e += records[i].input_energy_paper_j;
      steps.add({s.name, static_cast<int>(i), records[i].duration_s, records[i].length_m});
    }
    const size_t pairs = records.size() / 2;
    const double pmean = pairs ? psum / pairs : kNotANumber;
    const double lmean = records.empty() ? kNotANumber : lsum / records.size();
    t.add({s.name, s.dt > 0 ? Value(s.dt) : Value(),
           sim.stopped() ? eventName(sim.stopReason()) : "walking", n,
           static_cast<int>(records.size()), pmean, pairs ? pmin : kNotANumber,
           pairs ? pmax : kNotANumber, lmean, records.empty() ? kNotANumber : lmin,
           records.empty() ? kNotANumber : lmax, tt > 0 ? lsum / tt : kNotANumber,
           tt > 0 ? e / tt : kNotANumber, hmin < 1e8 ? hmin : kNotANumber,
           hmax > -1e8 ? hmax : kNotANumber, pmean - exact_period, lmean - exact_length});
  }
  r.summary.set("model", modelSummary(model));
  r.summary.set("exact_period_s", exact_period);
  r.summary.set("exact_step_length_m", exact_length);
  r.summary.set("transient_steps", transient);
  r.summary.set("recorded_steps", record);
  r.tables.push_back(t);
  r.tables.push_back(steps);
  r.csv_table = "schemes";
  return r;
}

// ------------------------------------------------------------------ dispatch
struct Command {
  CommandInfo info;
  std::function<void(OptionParser&)> options;
  std::function<Report(const OptionParser&)> run;
};

const std::vector<Command>& table() {
  static const std::vector<Command> t = {
      {{"swing-linear",
        "Section 2's linear analysis: critical gains, frequencies, undamped range, modal ratio"},
       [](OptionParser& p) {
         addModelOptions(p);
         p.section("swing leg");
         p.add("leg", "inner|outer", "which leg of the model hangs from the fixed hip", "inner");
         p.add("k-from", "K", "growth-rate table from", "-6");
         p.add("k-to", "K", "growth-rate table to", "10");
         p.add("k-step", "DK", "growth-rate table step", "0.05");
         addOutputOptions(p);
       },
       swingLinear},
      {{"swing-sim",
        "Section 2's swing leg in time: Fig. 3 (no stopper), Fig. 4 (stopper), the k = 1.6 cycle"},
       [](OptionParser& p) {
         addModelOptions(p);
         p.section("swing leg");
         p.add("case", "all|fig3|fig4|small", "which simulation", "all");
         p.add("duration", "S", "length of Figs. 3 and 4", "10");
         p.add("small-k", "K", "gain of the small limit cycle", "1.6");
         p.add("small-duration", "S", "length of the small-cycle run (it grows for ~4000 s)",
               "5000");
         p.flag("small-stopper", "run the small cycle with the knee stopper");
         p.flag("small-history", "include the small cycle's time history in the table");
         p.add("sample-period", "S", "time-history sampling", "0.005");
         p.add("tolerance", "TOL", "integrator tolerance", "1e-10");
         addOutputOptions(p);
       },
       swingSim},
      {{"limit-cycle",
        "the periodic gait: fixed point of the step map, Floquet multipliers, gait figures"},
       [](OptionParser& p) {
         addModelOptions(p);
         addCycleOptions(p);
         p.add("method", "fd|variational|both", "Jacobian for the multipliers", "fd");
         p.add("continue-from", "NAME=V[,..]",
               "continue the gait from these values of k, knee-offset-deg, slope-deg, restitution, "
               "gamma to the "
               "requested model");
         p.add("continuation-steps", "N", "steps of that continuation (halved on failure)", "20");
         addIntegratorTolerance(p, "1e-10");
         addOutputOptions(p);
       },
       limitCycle},
      {{"k-range", "the stable range of k around --k, and how stability is lost at each end"},
       [](OptionParser& p) {
         addModelOptions(p);
         addRangeOptions(p);
         addCycleOptions(p);
         addIntegratorTolerance(p, "1e-10");
         addOutputOptions(p);
       },
       kRange},
      {{"sweep", "parameter studies of Section 4 by continuation (Figs. 8, 10, 11, 12, 15)"},
       [](OptionParser& p) {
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
       },
       sweep},
      {{"bifurcation",
        "orbit diagram in k by simulation: step lengths after a transient (period doubling)"},
       [](OptionParser& p) {
         addModelOptions(p);
         p.section("orbit diagram");
         p.add("from", "K", "first k", "3");
         p.add("to", "K", "last k", "9");
         p.add("step", "DK", "k step", "0.05");
         p.add("transient", "N", "steps walked before recording", "100");
         p.add("record", "N", "steps recorded", "16");
         p.add("seed-step-length", "M", "initial step length of each block and after a fall",
               "0.22");
         addIntegratorOptions(p, "1e-10");
         addParallelOptions(p, true);
         addOutputOptions(p);
       },
       bifurcation},
      {{"knee-torque",
        "Fig. 7: stance and swing knee torques over a step, knee offsets 0 and 2 deg"},
       [](OptionParser& p) {
         addModelOptions(p);
         p.section("knee torque");
         p.add("offsets-deg", "D[,D..]", "knee stopper offsets", "0,2");
         p.add("sample-period", "S", "sampling", "0.001");
         addOutputOptions(p);
       },
       kneeTorque},
      {{"clearance",
        "swing-tip height over a step for several values of a parameter (Figs. 9, 14, 16)"},
       [](OptionParser& p) {
         addModelOptions(p);
         p.section("clearance");
         p.add("param", "NAME", "k, leg-length, shank-length-ratio or shank-mass-ratio", "k");
         p.add("values", "X[,X..]", "parameter values", "k: 5,6,7");
         p.add("k-mode", "optimum|fixed", "link parameters: at the optimum k or at --k", "optimum");
         p.add("mass-scaling", "constant|square", "for leg-length", "constant");
         p.add("sample-period", "S", "sampling", "0.002");
         addOutputOptions(p);
       },
       clearance},
      {{"basin", "which initial step lengths and support-leg rates reach the gait (a grid)"},
       [](OptionParser& p) {
         addModelOptions(p);
         p.section("grid");
         p.add("length-from", "M", "initial step length from", "0.05");
         p.add("length-to", "M", "initial step length to", "0.30");
         p.add("length-count", "N", "points", "50");
         p.add("rate-from", "RADPS", "initial theta1' from", "0.2");
         p.add("rate-to", "RADPS", "initial theta1' to", "2.6");
         p.add("rate-count", "N", "points", "50");
         p.add("max-steps", "N", "steps before a run counts as not converged", "60");
         p.add("distance", "D", "section distance to the fixed point that counts as the gait",
               "1e-3");
         p.flag("no-paper-line", "skip the 7.53 theta0 line of Section 4.1");
         addIntegratorTolerance(p, "1e-8");
         addParallelOptions(p, true);
         addOutputOptions(p);
       },
       basin},
      {{"timestep", "the paper's fixed-step scheme (2 ms, 0.25 ms) against exact event location"},
       [](OptionParser& p) {
         addModelOptions(p);
         p.section("runs");
         p.add("transient", "N", "steps walked from the exact fixed point before recording", "20");
         p.add("steps", "N", "steps recorded", "40");
         addOutputOptions(p);
       },
       timestep},
      {{"simulate",
        "time history of any run as CSV (stick figures, phase planes, comparison with bags)"},
       [](OptionParser& p) {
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
       },
       simulate},
  };
  return t;
}

std::string toolHelp() {
  std::ostringstream out;
  out << "usage: " << kProgram << " COMMAND [options]   (" << kProgram
      << " COMMAND --help for its options)\n\n"
      << "Gait analysis of the self-excited kneed biped (Ono, Takahashi, Shimada, IJRR 2001).\n"
      << "Every command prints a table, one JSON object with --json, or CSV with "
         "--csv.\n\ncommands:\n";
  for (const Command& c : table())
    out << "  " << c.info.name << std::string(14 - c.info.name.size(), ' ') << c.info.summary
        << "\n";
  return out.str();
}
}  // namespace

const std::vector<CommandInfo>& commands() {
  static std::vector<CommandInfo> infos;
  if (infos.empty())
    for (const Command& c : table()) infos.push_back(c.info);
  return infos;
}

CommandOutput runCommand(const std::string& name, const std::vector<std::string>& args) {
  for (const Command& c : table()) {
    if (c.info.name != name) continue;
    OptionParser p(kProgram, name, c.info.summary);
    c.options(p);
    p.parse(args);
    CommandOutput out;
    if (p.helpRequested()) {
      out.help = true;
      out.help_text = p.help();
      return out;
    }
    if (p.flagSet("json") && p.flagSet("csv"))
      throw UsageError("--json and --csv exclude each other");
    out.format =
        p.flagSet("json") ? Format::kJson : (p.flagSet("csv") ? Format::kCsv : Format::kText);
    out.csv_header = !p.flagSet("no-header");
    out.report = c.run(p);
    return out;
  }
  throw UsageError("unknown command '" + name + "'\n\n" + toolHelp());
}

namespace {
// The one-line message on stderr; with --json also one JSON object on stdout, so that a caller
// that parses stdout always gets an object: {"error": ..., "exit_code": ..., "command": ...}.
int failure(const std::string& name, const std::string& message, int exit_code, bool json) {
  std::cerr << kProgram << " " << name << ": " << (exit_code == 1 ? "error: " : "") << message
            << "\n";
  if (json) {
    Value v = Value::object();
    v.set("error", message);
    v.set("exit_code", exit_code);
    v.set("command", name);
    std::cout << toJson(v, 2) << "\n";
    std::cout.flush();
  }
  return exit_code;
}
}  // namespace

int walkerAnalysisMain(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << toolHelp();
    return args.empty() ? 2 : 0;
  }
  const std::string name = args[0];
  args.erase(args.begin());
  // Also when the options do not parse: --json anywhere asks for the error as JSON.
  const bool json = std::find(args.begin(), args.end(), "--json") != args.end();
  try {
    const CommandOutput out = runCommand(name, args);
    if (out.help) {
      std::cout << out.help_text;
      return 0;
    }
    // Rendered whole before the first byte is written: a failure prints no partial table.
    const std::string text = render(out.report, out.format, out.csv_header);
    std::cout << text;
    std::cout.flush();
    return 0;
  } catch (const UsageError& e) {
    return failure(name, e.what(), 2, json);
  } catch (const std::invalid_argument& e) {
    return failure(name, e.what(), 2, json);
  } catch (const std::bad_alloc&) {
    return failure(name, "out of memory (ask for fewer points)", 1, json);
  } catch (const std::exception& e) {
    return failure(name, e.what(), 1, json);
  }
}

}  // namespace analysis
}  // namespace walker_sim

// swing-sim: Section 2's swing leg in time: Fig. 3 (no stopper), Fig. 4 (stopper) and the small
// limit cycle at k = 1.6.
#include <algorithm>
#include <cmath>

#include "command_parts.h"
#include "walker_analysis/swing_leg.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
struct SwingRun {
  std::string which;  // all, fig3, fig4 or small
  double k = 6.0, k_small = 1.6, sample = 0.005, tolerance = 1e-10;
};

void requireSwingRows(const OptionParser& p, const SwingRun& run) {
  const std::string& which = run.which;
  const double sample = run.sample;
  const double figures = which == "all" ? 2.0 : (which == "small" ? 0.0 : 1.0);
  const double per_figure = std::floor(p.number("duration", 10.0, 0.1, 1e5) / sample) + 1.0;
  const bool small = which == "all" || which == "small";
  const double small_samples =
      small
          ? std::floor(p.number("small-duration", 5000.0, 1.0, 1e6) / std::max(sample, 0.01)) + 1.0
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

void addHistory(const SwingLegModel& leg, const std::string& name, const SwingSimulation& sim,
                Table* hist) {
  const double l2 = leg.parameters().thigh.length_m, l3 = leg.parameters().shank.length_m;
  for (const SwingSample& x : sim.samples) {
    const double kx = l2 * std::sin(x.theta2_rad), ky = -l2 * std::cos(x.theta2_rad);
    hist->add({name, x.time_s, x.theta2_rad, x.theta3_rad, x.omega2_radps, x.omega3_radps,
               x.torque_nm, x.knee_locked, kx, ky, kx + l3 * std::sin(x.theta3_rad),
               ky - l3 * std::cos(x.theta3_rad)});
  }
}

Value oscillation(const SwingOscillation& o) {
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
}

SwingSimOptions figureOptions(const OptionParser& p, const SwingRun& run, bool stopper) {
  SwingSimOptions o;
  o.gain_nm_per_rad = run.k;
  o.stopper = stopper;
  if (stopper) {
    o.theta2_rad = 0.0;
    o.theta3_rad = 0.4;
  } else
    o.theta2_rad = o.theta3_rad = 0.01;
  o.duration_s = p.number("duration", 10.0, 0.1, 1e5);
  o.sample_period_s = run.sample;
  o.tolerance = run.tolerance;
  return o;
}

// Fig. 3 (no stopper) or Fig. 4 (the stopper). The paper's stick figures show 7.9-9.0 s and
// 7.7-8.5 s: the last whole cycle before 9 s and before 8.5 s.
void figure(const OptionParser& p, const SwingRun& run, const SwingLegModel& leg, bool stopper,
            Report* r) {
  const SwingSimOptions o = figureOptions(p, run, stopper);
  const SwingSimulation sim = leg.simulate(o);
  Value v = Value::object();
  v.set("k", run.k);
  v.set("stopper", stopper);
  if (stopper) {
    v.set("knee_strikes", sim.knee_strikes);
    v.set("knee_releases", sim.knee_releases);
    v.set("energy_lost_at_knee_j", sim.energy_lost_at_knee_j);
  }
  const double from = stopper ? 4.0 : 5.0, before = stopper ? 8.5 : 9.0;
  v.set(stopper ? "last_cycle_before_8_5_s" : "last_cycle_before_9_s",
        oscillation(measureOscillation(sim.samples, from, before, 1)));
  v.set("last_cycle_before_end",
        oscillation(measureOscillation(sim.samples, 0.0, o.duration_s, 1)));
  const std::string name = stopper ? "fig4" : "fig3";
  r->summary.set(name, v);
  addHistory(leg, name, sim, &r->table("history"));
}

// The small limit cycle near the critical gain.
void smallCycle(const OptionParser& p, const SwingRun& run, const SwingLegModel& leg, Report* r) {
  SwingSimOptions o;
  o.gain_nm_per_rad = run.k_small;
  o.stopper = p.flagSet("small-stopper");
  o.theta2_rad = o.theta3_rad = 0.01;
  if (o.stopper) o.theta3_rad = 0.02;
  o.duration_s = p.number("small-duration", 5000.0, 1.0, 1e6);
  o.sample_period_s = std::max(run.sample, 0.01);
  o.tolerance = run.tolerance;
  const SwingSimulation sim = leg.simulate(o);
  Value v = Value::object();
  v.set("k", run.k_small);
  v.set("stopper", o.stopper);
  v.set("duration_s", o.duration_s);
  const double t_end = o.duration_s;
  const SwingOscillation last = measureOscillation(sim.samples, t_end - 20.0, t_end);
  v.set("last_20_s", oscillation(last));
  v.set("first_20_s", oscillation(measureOscillation(sim.samples, 0.0, 20.0)));
  v.set("steady", last.valid && std::abs(last.growth_per_cycle - 1.0) < 1e-4);
  const SwingLinearAnalysis a = leg.analyseLinear();
  v.set("linear_growth_rate_per_s", leg.growthRate(run.k_small, leg.parameters().knee_damping_nms));
  v.set("linear_mode_ratio_magnitude", std::abs(a.mode_ratio_positive));
  v.set("linear_mode_ratio_phase_deg", std::arg(a.mode_ratio_positive) * kDegPerRad);
  r->summary.set("small", v);
  if (p.flagSet("small-history")) addHistory(leg, "small", sim, &r->table("history"));
}
}  // namespace

void swingSimOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("swing leg");
  p.add("case", "all|fig3|fig4|small", "which simulation", "all");
  p.add("duration", "S", "length of Figs. 3 and 4", "10");
  p.add("small-k", "K", "gain of the small limit cycle", "1.6");
  p.add("small-duration", "S", "length of the small-cycle run (it grows for ~4000 s)", "5000");
  p.flag("small-stopper", "run the small cycle with the knee stopper");
  p.flag("small-history", "include the small cycle's time history in the table");
  p.add("sample-period", "S", "time-history sampling", "0.005");
  p.add("tolerance", "TOL", "integrator tolerance", "1e-10");
  addOutputOptions(p);
}

Report swingSim(const OptionParser& p) {
  const ModelSpec spec = modelSpec(p);
  const GaitModel model = buildModel(spec);
  SwingLegModel leg(SwingLegParameters::fromLeg(model.parameters.leg(Leg::kInner),
                                                model.parameters.gravity_mps2));
  SwingRun run;
  run.which = p.choice("case", "all", {"all", "fig3", "fig4", "small"});
  run.k = p.has("k") ? model.control.gain_nm_per_rad : 6.0;
  run.k_small = p.number("small-k", 1.6);
  run.sample = p.number("sample-period", 0.005, 1e-4, 1.0);
  run.tolerance = p.number("tolerance", 1e-10, 1e-14, 1e-3);
  requireSwingRows(p, run);
  Report r;
  r.title = "Section 2: the self-excited swing leg (Figs. 3, 4) and the small limit cycle";
  Table hist("history", {"case", "t_s", "theta2_rad", "theta3_rad", "omega2_radps", "omega3_radps",
                         "torque_nm", "knee_locked", "knee_x_m", "knee_y_m", "tip_x_m", "tip_y_m"});
  hist.bulk = true;
  r.tables.push_back(hist);
  r.csv_table = "history";
  if (run.which == "all" || run.which == "fig3") figure(p, run, leg, false, &r);
  if (run.which == "all" || run.which == "fig4") figure(p, run, leg, true, &r);
  if (run.which == "all" || run.which == "small") smallCycle(p, run, leg, &r);
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

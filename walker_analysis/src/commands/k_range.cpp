// k-range: the stable range of k around --k, and how stability is lost at each end.
#include "command_parts.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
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

}  // namespace

void kRangeOptions(OptionParser& p) {
  addModelOptions(p);
  addRangeOptions(p);
  addCycleOptions(p);
  addIntegratorTolerance(p, "1e-10");
  addOutputOptions(p);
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

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

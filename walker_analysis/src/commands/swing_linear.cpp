// swing-linear: Section 2's linear analysis of the two-link swing leg.
#include <cmath>

#include "command_parts.h"
#include "walker_analysis/swing_leg.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
Value swingLegValue(const SwingLegParameters& sp) {
  Value legv = Value::object();
  legv.set("thigh_mass_kg", sp.thigh.mass_kg);
  legv.set("thigh_length_m", sp.thigh.length_m);
  legv.set("thigh_com_m", sp.thigh.com_m);
  legv.set("thigh_inertia_kgm2", sp.thigh.inertia_kgm2);
  legv.set("shank_mass_kg", sp.shank.mass_kg);
  legv.set("shank_length_m", sp.shank.length_m);
  legv.set("shank_com_m", sp.shank.com_m);
  legv.set("shank_inertia_kgm2", sp.shank.inertia_kgm2);
  legv.set("gamma3_nms", sp.knee_damping_nms);
  legv.set("gravity_mps2", sp.gravity_mps2);
  return legv;
}
}  // namespace

void swingLinearOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("swing leg");
  p.add("leg", "inner|outer", "which leg of the model hangs from the fixed hip", "inner");
  p.add("k-from", "K", "growth-rate table from", "-6");
  p.add("k-to", "K", "growth-rate table to", "10");
  p.add("k-step", "DK", "growth-rate table step", "0.05");
  addOutputOptions(p);
}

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
  s.set("mode_ratio_phase_deg", std::arg(a.mode_ratio_positive) * kDegPerRad);
  s.set("mode_ratio_negative_magnitude", std::abs(a.mode_ratio_negative));
  s.set("mode_ratio_negative_phase_deg", std::arg(a.mode_ratio_negative) * kDegPerRad);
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
  s.set("swing_leg", swingLegValue(sp));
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

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

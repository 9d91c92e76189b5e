// clearance: the swing tip's height over a step for several values of a parameter (Figs. 9, 14,
// 16).
#include "command_parts.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
std::vector<double> defaultValues(SweepParameter param) {
  switch (param) {
    case SweepParameter::kGain:
      return {5.0, 6.0, 7.0};
    case SweepParameter::kLegLength:
      return {0.6, 0.8, 1.0};
    case SweepParameter::kShankLengthRatio:
      return {0.44, 0.5, 0.62, 0.75};
    case SweepParameter::kShankMassRatio:
      return {0.1, 0.3, 0.5, 0.7};
  }
  return {};
}

// One step of the cycle, its swing tip sampled into t.
void sampleTip(GaitSystem& system, const LimitCycle& c, double value, double period, Table* t) {
  const WalkerModel& m = system.model();
  const double k = system.control().gain_nm_per_rad;
  sampleOneStep(system, c, period, [&](const HybridState& s, const SampleExtras&) {
    const Vector2 tip = m.swingTipPosition(s.stance, s.theta_rad);
    t->add({value, k, s.time_s, static_cast<int>(s.phase), tip.y(), s.stance_foot_m - tip.x()});
  });
}
}  // namespace

void clearanceOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("clearance");
  p.add("param", "NAME", "k, leg-length, shank-length-ratio or shank-mass-ratio", "k");
  p.add("values", "X[,X..]", "parameter values", "k: 5,6,7");
  p.add("k-mode", "optimum|fixed", "link parameters: at the optimum k or at --k", "optimum");
  p.add("mass-scaling", "constant|square", "for leg-length", "constant");
  p.add("sample-period", "S", "sampling", "0.002");
  addOutputOptions(p);
}

Report clearance(const OptionParser& p) {
  const ModelSpec spec = modelSpec(p);
  const GaitModel base = buildModel(spec);
  const SweepParameter param = parseSweepParameter(p.text("param", "k"));
  const std::vector<double> values = p.numbers("values", defaultValues(param));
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
    if (c.found) sampleTip(system, c, value, period, &t);
  }
  r.summary.set("model", modelSummary(base));
  r.summary.set("param", sweepParameterName(param));
  r.summary.set("per_value", per);
  r.tables.push_back(t);
  r.csv_table = "clearance";
  return r;
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

// Report values several subcommands share (the model, a limit cycle, its steps), and the
// sampling of one step of a cycle.
#include "command_parts.h"

#include <cmath>

namespace walker_sim {
namespace analysis {
namespace command {
Value modelSummary(const GaitModel& m) {
  Value v = Value::object();
  v.set("name", m.name);
  v.set("k", m.control.gain_nm_per_rad);
  v.set("theta3", m.control.theta3_source == walker_control::Theta3Source::kGroundTruth
                      ? "true"
                      : "estimate");
  v.set("gamma_nms", m.parameters.leg(Leg::kInner).knee_damping_nms);
  v.set("slope_deg", m.parameters.slope_rad * kDegPerRad);
  v.set("restitution", m.parameters.heel_strike_velocity_factor);
  v.set("knee_offset_deg", m.parameters.leg(Leg::kInner).knee_offset_rad * kDegPerRad);
  const LegParameters& leg = m.parameters.leg(Leg::kInner);
  v.set("leg_length_m", leg.length_m());
  v.set("shank_length_ratio", leg.shank.length_m / leg.length_m());
  v.set("shank_mass_ratio", leg.shank.mass_kg / leg.mass_kg());
  v.set("leg_mass_kg", leg.mass_kg());
  // Every joint parameter of both legs and the hip under its earlier names, and each leg's link
  // lengths (what walker_bag_report's stick figure draws from the URDF); "parameters" below has
  // them all under the registry's names.
  for (const Leg l : {Leg::kInner, Leg::kOuter}) {
    const std::string side = l == Leg::kInner ? "inner" : "outer";
    v.set(side + "_knee_damping_nms", m.parameters.leg(l).knee_damping_nms);
    v.set(side + "_knee_offset_deg", m.parameters.leg(l).knee_offset_rad * kDegPerRad);
    v.set(side + "_thigh_length_m", m.parameters.leg(l).thigh.length_m);
    v.set(side + "_shank_length_m", m.parameters.leg(l).shank.length_m);
  }
  v.set("hip_damping_nms", m.parameters.hip_damping_nms);
  v.set("hip_friction_nm", m.parameters.hip_friction_nm);
  v.set("hip_friction_rate_scale_radps", m.parameters.hip_friction_rate_scale_radps);
  v.set("rotor_inertia_kgm2", m.parameters.rotor_inertia_kgm2);
  v.set("gear_ratio", m.parameters.hip_gear_ratio);
  // The registry's every parameter of the walker, its legs and its controller (each leg's own
  // row; a both-legs row is its legs'), with its unit and where it came from.
  Value parameters = Value::object();
  const auto& rows = modelParameters();
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].group == ParameterGroup::kBothLegs) continue;
    Value row = Value::object();
    row.set("value", rows[i].get(m));
    row.set("unit", rows[i].unit);
    row.set("source", i < m.sources.size() ? sourceName(m.sources[i]) : "model");
    parameters.set(rows[i].name, row);
  }
  v.set("parameters", parameters);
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

double signedMultiplier(const std::complex<double>& m) {
  // Eigen's eigenvalues of a real matrix: a real one has an imaginary part of exactly 0.
  return m.imag() == 0.0 ? m.real() : kNotANumber;
}

Value signedMultipliers(const std::vector<std::complex<double>>& ms) {
  Value a = Value::array();
  for (const auto& m : ms) a.push(signedMultiplier(m));
  return a;
}

void setMultipliers(Value* summary, const std::string& key,
                    const std::vector<std::complex<double>>& ms) {
  summary->set(key, signedMultipliers(ms));
  summary->set(key + "_abs", magnitudes(ms));
  summary->set(key + "_complex", complexArray(ms));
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
  setMultipliers(s, "floquet_multipliers", c.multipliers);
  Value fp = Value::object();
  fp.set("theta", c.found ? vector3(c.start.theta_rad) : Value());
  fp.set("omega", c.found ? vector3(c.start.omega_radps) : Value());
  s->set("fixed_point", fp);
  if (c.found && !c.steps.empty()) {
    const StepRecord& first = c.steps.front();
    Value knee = Value::object();
    knee.set("time_from_step_start_s", first.knee_strike_time_s);
    knee.set("omega3_before_degps", first.knee_strike_omega_before_radps[2] * kDegPerRad);
    knee.set("omega3_after_degps", first.knee_strike_omega_after_radps[2] * kDegPerRad);
    knee.set("omega1_before_degps", first.knee_strike_omega_before_radps[0] * kDegPerRad);
    knee.set("omega1_after_degps", first.knee_strike_omega_after_radps[0] * kDegPerRad);
    s->set("knee_strike", knee);
    Value heel = Value::object();
    heel.set("omega3_before_degps", first.heel_strike_omega_before_radps[2] * kDegPerRad);
    heel.set("omega1_after_degps", first.end_state.omega_radps[0] * kDegPerRad);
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
           s.knee_strike_omega_before_radps[2] * kDegPerRad,
           s.knee_strike_omega_after_radps[2] * kDegPerRad,
           nanIfInfinite(s.stance_knee_torque_max_nm), nanIfInfinite(s.swing_knee_torque_max_nm)});
  return t;
}

std::string shardText(const Shard& shard) {
  return std::to_string(shard.index) + "/" + std::to_string(shard.count);
}

void sampleOneStep(GaitSystem& system, const LimitCycle& c, double period,
                   const std::function<void(const HybridState&, const SampleExtras&)>& sample) {
  Simulator& sim = system.simulator();
  sim.onStep(nullptr);
  sim.onEvent(nullptr);
  sim.reset(c.start);
  sim.onSample(period, sample);
  sim.advanceSteps(1);
  sim.onSample(0.0, nullptr);
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

// knee-torque: Fig. 7, the stance and swing knee torques over a step.
#include <algorithm>

#include "command_parts.h"

namespace walker_sim {
namespace analysis {
namespace command {
namespace {
struct Sample {
  HybridState state;
  double hip_torque_nm;
};

// One step of a cycle, sampled.
std::vector<Sample> sampleStep(GaitSystem& system, const LimitCycle& c, double period) {
  std::vector<Sample> samples;
  sampleOneStep(system, c, period, [&](const HybridState& s, const SampleExtras& e) {
    samples.push_back({s, e.hip_torque_nm});
  });
  return samples;
}

// The torques of model m along the samples, as rows of t; their extremes as the value.
Value addRows(double off, const std::string& motion, const WalkerModel& m,
              const std::vector<Sample>& samples, Table* t) {
  double max = -1e300, min = 1e300, unloaded = 0.0, swing_max = -1e300;
  const double offset = m.parameters().leg(Leg::kInner).knee_offset_rad;
  for (size_t i = 0; i < samples.size(); ++i) {
    const HybridState& s = samples[i].state;
    Vector3 theta = s.theta_rad;
    if (s.phase == Phase::kKneeLocked)
      theta[2] = theta[1] - offset;  // the locked swing knee sits on this model's stopper
    const KneeTorques k =
        m.kneeTorques(s.stance, s.phase, theta, s.omega_radps, samples[i].hip_torque_nm);
    t->add({off, motion, s.time_s, static_cast<int>(s.phase), theta[0] - kPi, theta[1], theta[2],
            k.stance_nm, s.phase == Phase::kKneeLocked ? Value(k.swing_nm) : Value()});
    max = std::max(max, k.stance_nm);
    min = std::min(min, k.stance_nm);
    if (k.stance_nm > 0.0 && i > 0) unloaded += s.time_s - samples[i - 1].state.time_s;
    if (s.phase == Phase::kKneeLocked) swing_max = std::max(swing_max, k.swing_nm);
  }
  Value v = Value::object();
  v.set("stance_knee_torque_max_nm", max);
  v.set("stance_knee_torque_min_nm", min);
  v.set("stance_knee_unloaded_s", unloaded);
  v.set("swing_knee_torque_max_phase2_nm", swing_max > -1e299 ? swing_max : kNotANumber);
  return v;
}
}  // namespace

void kneeTorqueOptions(OptionParser& p) {
  addModelOptions(p);
  p.section("knee torque");
  p.add("offsets-deg", "D[,D..]", "knee stopper offsets", "0,2");
  p.add("sample-period", "S", "sampling", "0.001");
  addOutputOptions(p);
}

Report kneeTorque(const OptionParser& p) {
  ModelSpec spec = modelSpec(p);
  const std::vector<double> offsets = p.numbers("offsets-deg", {0.0, 2.0});
  const double period = p.number("sample-period", 0.001, 1e-5, 1.0);
  Report r;
  r.title = "Fig. 7: knee torques over one step (negative: the stopper holds the knee straight)";
  Table t("samples", {"knee_offset_deg", "motion", "t_s", "phase", "theta1_minus_pi_rad",
                      "theta2_rad", "theta3_rad", "stance_knee_torque_nm", "swing_knee_torque_nm"});
  t.bulk = true;
  // The paper's reading: the motion of the offset-free gait, the torques of a stopper with the
  // offset.
  ModelSpec base_spec = spec;
  base_spec.set("knee_offset_deg", 0.0);
  const GaitModel base = buildModel(base_spec);
  GaitSystem base_system(base.parameters, base.control);
  const LimitCycle c0 = findLimitCycle(base_system, LimitCycleOptions());
  if (!c0.found) throw std::runtime_error("no limit cycle without knee offset: " + c0.failure);
  const std::vector<Sample> base_samples = sampleStep(base_system, c0, period);
  Value per = Value::array();
  for (double off : offsets) {
    spec.set("knee_offset_deg", off);
    const GaitModel model = buildModel(spec);
    WalkerModel m(model.parameters);
    Value v = Value::object();
    v.set("knee_offset_deg", off);
    v.set("on_offset_free_gait", addRows(off, "offset-free gait", m, base_samples, &t));
    // And the gait of the model with the offset itself, when it has one.
    GaitSystem system(model.parameters, model.control);
    const LimitCycle c = findLimitCycle(system, LimitCycleOptions());
    v.set("own_gait_found", c.found);
    if (c.found)
      v.set("own_gait",
            addRows(off, "own gait", system.model(), sampleStep(system, c, period), &t));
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

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

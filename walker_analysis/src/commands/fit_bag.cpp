// fit --bag: a recorded walk's /joint_states as the data; and --free's relative bounds.
#include <cmath>

#include "fit_parts.h"

namespace walker_sim {
namespace analysis {
namespace command {
double decimalOf(const std::string& text, const std::string& what) {
  double v = 0.0;
  if (parseDecimal(text, &v) != NumberParse::kOk)
    throw UsageError(what + ": '" + text + "' is not a number");
  return v;
}

namespace {

bool isPercent(const std::string& s) { return !s.empty() && s.back() == '%'; }

// "-10%" or "+20%" as -10 or 20.
double percent(const std::string& s, const std::string& what) {
  std::string number = s.substr(0, s.size() - 1);
  if (!number.empty() && number[0] == '+') number.erase(0, 1);
  return decimalOf(number, what);
}

}  // namespace

void addRecordedWalkOptions(OptionParser& p) {
  p.add("bag", "FILE",
        "a recorded walk instead of --target: its /joint_states (encoder angles: hip, inner_knee, "
        "outer_knee), the model's stride matched to the mean recorded step of each stance leg");
  p.add("joint-states-topic", "TOPIC", "the bag's joint states", "/joint_states");
  p.add("skip-steps", "N", "--bag: steps left out after the first heel strike (the transient)",
        "4");
  p.add("phase-points", "P", "--bag: normalized phases compared per step", "40");
  p.add("angle-sigma-deg", "DEG",
        "--bag: uncertainty of a mean recorded joint angle (residual unit, standard errors)",
        "0.5");
  p.add("time-sigma", "S", "--bag: uncertainty of a mean recorded step duration", "0.005");
}

std::unique_ptr<RecordedWalkData> recordedWalkData(const OptionParser& p, double tolerance) {
  RecordedWalkOptions o;
  o.skip_steps =
      static_cast<size_t>(p.integer("skip-steps", static_cast<long>(o.skip_steps), 0, 100000));
  o.phase_points =
      static_cast<size_t>(p.integer("phase-points", static_cast<long>(o.phase_points), 2, 1000));
  const double angle_sigma = p.number("angle-sigma-deg", 0.5, 1e-6, 90.0) / kDegPerRad;
  const double time_sigma = p.number("time-sigma", 0.005, 1e-9, 10.0);
  const std::string topic = p.text("joint-states-topic", "/joint_states");
  const std::vector<JointSample> samples = readJointStates(p.text("bag"), topic);
  try {
    return std::make_unique<RecordedWalkData>(analyseRecordedWalk(samples, o), angle_sigma,
                                              time_sigma, tolerance);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--bag " + p.text("bag") + ": " + topic + ": " + e.what());
  }
}

void recordedWalkSummary(const OptionParser& p, const RecordedWalkData& data, Value* s) {
  const RecordedWalk& w = data.walk();
  s->set("bag", p.text("bag"));
  s->set("joint_states_topic", p.text("joint-states-topic", "/joint_states"));
  s->set("recorded_s", w.duration_s);
  s->set("repeated_stamps", w.repeated_stamps);
  s->set("heel_strikes", w.heel_strikes);
  s->set("skip_steps", p.integer("skip-steps", 4, 0, 100000));
  double period = 0.0;
  for (const MeanStep& m : w.legs) {
    const std::string leg = legName(m.stance);
    s->set("steps_" + leg + "_stance", m.steps);
    s->set("step_duration_" + leg + "_stance_s", m.duration_s);
    s->set("step_duration_" + leg + "_stance_spread_s", m.duration_spread_s);
    period += m.duration_s;
  }
  s->set("recorded_period_s", period);
  s->set("angle_sigma_deg", p.number("angle-sigma-deg", 0.5));
  s->set("time_sigma_s", p.number("time-sigma", 0.005));
}

Table residualGroupTable(const RecordedWalkData& data, const FitResult& f) {
  Table t("residual_groups",
          {"group", "unit", "recorded", "simulated", "rms_error", "rms_residual"});
  size_t i = 0;
  const bool have =
      f.simulated.size() == f.targets.size() && f.residuals.size() == f.targets.size();
  for (const MeanStep& m : data.walk().legs) {
    const std::string leg = std::string(legName(m.stance)) + "-stance/";
    const std::string joints[2] = {"hip", std::string(legName(otherLeg(m.stance))) + "_knee"};
    for (const std::string& joint : joints) {
      double error = 0.0, residual = 0.0;
      const size_t n = m.hip_rad.size();
      for (size_t j = 0; j < n; ++j, ++i)
        if (have) {
          error += std::pow((f.simulated[i] - f.targets[i]) * kDegPerRad, 2);
          residual += f.residuals[i] * f.residuals[i];
        }
      t.add({leg + joint, "deg", Value(), Value(), have ? std::sqrt(error / n) : kNotANumber,
             have ? std::sqrt(residual / n) : kNotANumber});
    }
    t.add({leg + "duration", "s", m.duration_s, have ? f.simulated[i] : kNotANumber,
           have ? std::abs(f.simulated[i] - f.targets[i]) : kNotANumber,
           have ? std::abs(f.residuals[i]) : kNotANumber});
    ++i;
  }
  return t;
}

void parseBounds(const std::string& name, const std::string& range, double start, double* lower,
                 double* upper) {
  const std::string what = "--free " + name;
  const size_t colon = range.find(':');
  const std::string a = colon == std::string::npos ? range : range.substr(0, colon);
  const std::string b = colon == std::string::npos ? "" : range.substr(colon + 1);
  if (colon == std::string::npos && !isPercent(a))
    throw UsageError("--free: " + name + ": expected MIN:MAX, P% or -A%:+B%, got '" + range + "'");
  if (!isPercent(a) && !isPercent(b)) {
    *lower = decimalOf(a, what);
    *upper = decimalOf(b, what);
    return;
  }
  if (colon != std::string::npos && isPercent(a) != isPercent(b))
    throw UsageError("--free: " + name + ": both bounds absolute (MIN:MAX) or both relative " +
                     "(-A%:+B%), got '" + range + "'");
  if (start == 0.0)
    throw UsageError("--free: " + name + "=" + range + ": a relative bound needs a nonzero " +
                     "start value, and " + name + " is 0 in the start model (give MIN:MAX)");
  double lo = 0.0, hi = 0.0;
  if (colon == std::string::npos) {
    hi = percent(a, what);
    if (!(hi > 0.0))
      throw UsageError("--free: " + name + "=" + range + ": P% is the box v (1 -+ P/100), P " +
                       "must be > 0 (-A%:+B% for a box on one side)");
    lo = -hi;
  } else {
    lo = percent(a, what);
    hi = percent(b, what);
  }
  const double x = start * (1.0 + lo / 100.0), y = start * (1.0 + hi / 100.0);
  *lower = std::min(x, y);
  *upper = std::max(x, y);
}

}  // namespace command
}  // namespace analysis
}  // namespace walker_sim

// The fittable model parameters (named as the model options are) and the gait figures a fit
// compares.
#include <cmath>
#include <limits>

#include "walker_sim/analysis/fit.h"
#include "walker_sim/constants.h"

namespace walker_sim {
namespace analysis {
namespace {
using Getter = std::function<double(const GaitModel&)>;
using Setter = std::function<void(GaitModel*, double)>;

// A field of WalkerParameters in `scale` units of the option (deg for radians).
ModelParameter field(const std::string& name, const std::string& unit,
                     double WalkerParameters::*member, double scale = 1.0) {
  return {name, unit, [member, scale](const GaitModel& m) { return m.parameters.*member / scale; },
          [member, scale](GaitModel* m, double v) { m->parameters.*member = v * scale; }};
}

// Both legs at `v`, the inner leg's value: where the legs differ, the outer's moves by the same
// factor (by the same amount from an inner 0), so that the start value is the start model itself.
void setBothLegs(double* inner, double* outer, double v) {
  if (*inner == *outer)
    *outer = v;
  else if (*inner != 0.0)
    *outer *= v / *inner;
  else
    *outer += v;
  *inner = v;
}

// A field of one leg (or of both, leg < 0: see setBothLegs).
ModelParameter legField(const std::string& name, const std::string& unit, int leg,
                        double LegParameters::*member, double scale = 1.0) {
  const Getter get = [=](const GaitModel& m) {
    return m.parameters.legs[leg < 0 ? 0 : leg].*member / scale;
  };
  const Setter set = [=](GaitModel* m, double v) {
    auto& legs = m->parameters.legs;
    if (leg < 0)
      setBothLegs(&(legs[0].*member), &(legs[1].*member), v * scale);
    else
      legs[leg].*member = v * scale;
  };
  return {name, unit, get, set};
}

// A field of one link (thigh or shank) of one leg or both.
ModelParameter linkField(const std::string& name, const std::string& unit, int leg,
                         SegmentParameters LegParameters::*link,
                         double SegmentParameters::*member) {
  const Getter get = [=](const GaitModel& m) {
    return m.parameters.legs[leg < 0 ? 0 : leg].*link.*member;
  };
  const Setter set = [=](GaitModel* m, double v) {
    auto& legs = m->parameters.legs;
    if (leg < 0)
      setBothLegs(&(legs[0].*link.*member), &(legs[1].*link.*member), v);
    else
      legs[leg].*link.*member = v;
  };
  return {name, unit, get, set};
}

std::vector<ModelParameter> buildTable() {
  using W = WalkerParameters;
  using L = LegParameters;
  std::vector<ModelParameter> t = {
      {"k", "N m/rad", [](const GaitModel& m) { return m.control.gain_nm_per_rad; },
       [](GaitModel* m, double v) { m->control.gain_nm_per_rad = v; }},
      field("slope-deg", "deg", &W::slope_rad, kRadPerDeg),
      field("restitution", "", &W::heel_strike_velocity_factor),
      field("hip-damping", "N m s/rad", &W::hip_damping_nms),
      field("hip-friction", "N m", &W::hip_friction_nm),
      field("hip-friction-rate-scale", "rad/s", &W::hip_friction_rate_scale_radps),
      field("rotor-inertia", "kg m^2", &W::rotor_inertia_kgm2),
      field("gear-ratio", "", &W::hip_gear_ratio),
  };
  const char* prefixes[] = {"", "inner-", "outer-"};
  for (int leg = -1; leg < 2; ++leg) {
    const std::string p = prefixes[leg + 1];
    t.push_back(
        legField(p + (leg < 0 ? "gamma" : "knee-damping"), "N m s/rad", leg, &L::knee_damping_nms));
    t.push_back(legField(p + "knee-offset-deg", "deg", leg, &L::knee_offset_rad, kRadPerDeg));
    for (auto link : {std::make_pair("thigh", &L::thigh), std::make_pair("shank", &L::shank)}) {
      const std::string n = p + link.first;
      t.push_back(linkField(n + "-mass", "kg", leg, link.second, &SegmentParameters::mass_kg));
      t.push_back(linkField(n + "-com", "m", leg, link.second, &SegmentParameters::com_m));
      t.push_back(
          linkField(n + "-inertia", "kg m^2", leg, link.second, &SegmentParameters::inertia_kgm2));
      t.push_back(linkField(n + "-length", "m", leg, link.second, &SegmentParameters::length_m));
    }
  }
  return t;
}
}  // namespace

const std::vector<ModelParameter>& modelParameters() {
  static const std::vector<ModelParameter> table = buildTable();
  return table;
}

const ModelParameter* findModelParameter(const std::string& name) {
  for (const ModelParameter& p : modelParameters())
    if (p.name == name) return &p;
  return nullptr;
}

const std::vector<std::string>& gaitFigureNames() {
  static const std::vector<std::string> names = {
      "period", "step-length", "step-length-inner", "step-length-outer", "velocity", "clearance"};
  return names;
}

namespace {
// The mean length of the cycle's steps with `stance` standing (the mean of all without one).
double legStepLength(const LimitCycle& c, Leg stance) {
  double sum = 0.0;
  int n = 0;
  for (const StepRecord& s : c.steps)
    if (s.stance == stance) {
      sum += s.length_m;
      ++n;
    }
  return n > 0 ? sum / n : c.step_length_m;
}
}  // namespace

double gaitFigure(const LimitCycle& c, const std::string& name) {
  if (!c.found) return std::numeric_limits<double>::quiet_NaN();
  if (name == "period") return c.period_s;
  if (name == "step-length") return c.step_length_m;
  if (name == "step-length-inner") return legStepLength(c, Leg::kInner);
  if (name == "step-length-outer") return legStepLength(c, Leg::kOuter);
  if (name == "velocity") return c.velocity_mps;
  if (name == "clearance") return c.min_clearance_m;
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<std::string> GaitFigureData::names() const {
  std::vector<std::string> n;
  for (const GaitFigureTarget& t : targets_) n.push_back(t.name);
  return n;
}

std::vector<double> GaitFigureData::targets() const {
  std::vector<double> v;
  for (const GaitFigureTarget& t : targets_) v.push_back(t.value);
  return v;
}

std::vector<double> GaitFigureData::simulated(const GaitModel&, const LimitCycle& cycle) const {
  std::vector<double> v;
  for (const GaitFigureTarget& t : targets_) v.push_back(gaitFigure(cycle, t.name));
  return v;
}

bool GaitFigureData::residuals(const GaitModel&, const LimitCycle& cycle, double* out) const {
  for (size_t i = 0; i < targets_.size(); ++i) {
    out[i] = (gaitFigure(cycle, targets_[i].name) - targets_[i].value) / targets_[i].value;
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

}  // namespace analysis
}  // namespace walker_sim

#include "walker_sim/model_registry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "walker_sim/constants.h"

namespace walker_sim {
namespace {
constexpr double kNotInModel = std::numeric_limits<double>::quiet_NaN();

ModelParameter row(const std::string& name, std::vector<std::string> aliases,
                   const std::string& unit, ParameterGroup group, double min, double max,
                   double default_value, const std::string& default_text,
                   const std::string& meaning, const std::string& urdf) {
  ModelParameter r;
  r.name = name;
  r.aliases = std::move(aliases);
  r.unit = unit;
  r.group = group;
  r.min = min;
  r.max = max;
  r.default_value = default_value;
  r.default_text = default_text;
  r.meaning = meaning;
  r.urdf = urdf;
  return r;
}

// A field of WalkerParameters, `scale` SI units per unit of the row (kRadPerDeg for degrees).
ModelParameter walkerField(ModelParameter r, double WalkerParameters::*member, double scale = 1.0) {
  r.get = [member, scale](const ModelValues& v) { return v.parameters.*member / scale; };
  r.set = [member, scale](ModelValues* v, double x) { v->parameters.*member = x * scale; };
  return r;
}

using LegMember = std::function<double&(LegParameters&)>;

// One leg's value, or both legs' (leg < 0: set equal, read from the inner leg).
ModelParameter legField(ModelParameter r, int leg, LegMember member, double scale = 1.0) {
  r.get = [leg, member, scale](const ModelValues& v) {
    LegParameters l = v.parameters.legs[leg < 0 ? 0 : leg];
    return member(l) / scale;
  };
  r.set = [leg, member, scale](ModelValues* v, double x) {
    for (int i = 0; i < 2; ++i)
      if (leg < 0 || leg == i) member(v->parameters.legs[i]) = x * scale;
  };
  return r;
}

// The URDF elements of one leg ("inner" or "outer": the outer pair's two links summed).
std::string linkOf(const std::string& side, const std::string& link) {
  return side == "inner" ? "link inner_" + link
                         : "links outer_left_" + link + " + outer_right_" + link + " (summed)";
}
std::string footMountOf(const std::string& side) {
  return side == "inner" ? "joint inner_foot_mount" : "joints outer_left/right_foot_mount";
}

struct LegRowText {
  std::string suffix, unit, meaning;
  std::function<std::string(const std::string& side)> urdf;
  double min, max, scale;
  std::vector<std::string> both_aliases;
  LegMember member;
};

std::vector<LegRowText> legRows() {
  std::vector<LegRowText> rows = {
      {"knee_damping",
       "N m s/rad",
       "viscous damping gamma3 on the relative knee rate (the paper's 0.15 in Table 1)",
       [](const std::string& side) { return "joint " + side + "_knee: <dynamics damping>"; },
       0.0,
       100.0,
       1.0,
       {"gamma"},
       [](LegParameters& l) -> double& { return l.knee_damping_nms; }},
      {"knee_offset_deg",
       "deg",
       "knee stopper offset phi_off: the locked knee is this far past "
       "straight (Section 5.2's 2 deg on the robot)",
       [](const std::string& side) { return "joint " + side + "_knee: -<limit lower>"; },
       -20.0,
       20.0,
       kRadPerDeg,
       {},
       [](LegParameters& l) -> double& { return l.knee_offset_rad; }},
  };
  const std::pair<const char*, SegmentParameters LegParameters::*> links[] = {
      {"thigh", &LegParameters::thigh}, {"shank", &LegParameters::shank}};
  for (const auto& link : links) {
    const std::string n = link.first;
    const auto segment = link.second;
    const auto place = [n](const std::string& element) {
      return [n, element](const std::string& side) { return linkOf(side, n) + ": " + element; };
    };
    rows.push_back({n + "_mass",
                    "kg",
                    "mass of the " + n,
                    place("<inertial><mass>"),
                    kLinkMassRange_kg.min,
                    kLinkMassRange_kg.max,
                    1.0,
                    {},
                    [segment](LegParameters& l) -> double& { return (l.*segment).mass_kg; }});
    rows.push_back({n + "_com",
                    "m",
                    "centre of mass of the " + n + ", from its proximal joint",
                    place("<inertial><origin>"),
                    0.0,
                    kLinkLengthRange_m.max,
                    1.0,
                    {},
                    [segment](LegParameters& l) -> double& { return (l.*segment).com_m; }});
    rows.push_back({n + "_inertia",
                    "kg m^2",
                    "pitch inertia of the " + n + " about its centre",
                    place("<inertial><inertia iyy>"),
                    kLinkInertiaRange_kgm2.min,
                    kLinkInertiaRange_kgm2.max,
                    1.0,
                    {},
                    [segment](LegParameters& l) -> double& { return (l.*segment).inertia_kgm2; }});
    rows.push_back({n + "_length",
                    "m",
                    "length of the " + n + " (joint to joint or foot)",
                    [n](const std::string& side) {
                      return (n == "thigh" ? "joint " + side + "_knee" : footMountOf(side)) +
                             ": <origin>";
                    },
                    kLinkLengthRange_m.min,
                    kLinkLengthRange_m.max,
                    1.0,
                    {},
                    [segment](LegParameters& l) -> double& { return (l.*segment).length_m; }});
  }
  return rows;
}

std::vector<ModelParameter> buildRegistry() {
  using G = ParameterGroup;
  using W = WalkerParameters;
  const std::string kNoUrdf = "not in the URDF";
  std::vector<ModelParameter> t;
  ModelParameter k = row("k", {}, "N m/rad", G::kController, -200.0, 200.0, kNotInModel,
                         "6 uniform, 3 robot", "feedback gain of T2 = -k theta3", kNoUrdf);
  k.get = [](const ModelValues& v) { return v.control.gain_nm_per_rad; };
  k.set = [](ModelValues* v, double x) {
    v->control.gain_nm_per_rad = walker_control::SelfExcitationLaw::unsignedZero(x);
  };
  t.push_back(k);
  ModelParameter max_torque = row("max_torque", {}, "N m", G::kController, 1e-6, 1e6, 20.0, "20",
                                  "saturation of |T2|", kNoUrdf);
  max_torque.get = [](const ModelValues& v) { return v.control.max_torque_nm; };
  max_torque.set = [](ModelValues* v, double x) { v->control.max_torque_nm = x; };
  t.push_back(max_torque);

  t.push_back(walkerField(row("slope_deg", {}, "deg", G::kWalker, -15.0, 15.0, 0.0, "0",
                              "floor inclination, > 0 descends in the walking direction", kNoUrdf),
                          &W::slope_rad, kRadPerDeg));
  t.push_back(walkerField(
      row("heel_strike_velocity_factor", {"restitution", "heel_factor"}, "", G::kWalker, 1e-6, 1.0,
          1.0, "1", "the velocities after heel strike times this (Section 5.3's 0.94)", kNoUrdf),
      &W::heel_strike_velocity_factor));
  t.push_back(walkerField(
      row("hip_damping", {}, "N m s/rad", G::kWalker, 0.0, 100.0, kNotInModel, "0 (the URDF's)",
          "viscous damping on the relative hip rate", "joint hip: <dynamics damping>"),
      &W::hip_damping_nms));
  t.push_back(
      walkerField(row("hip_friction", {}, "N m", G::kWalker, 0.0, 100.0, kNotInModel,
                      "0 (the URDF's)", "Coulomb friction of the hip's gear train (tanh-smoothed)",
                      "joint hip: <dynamics friction>"),
                  &W::hip_friction_nm));
  t.push_back(walkerField(row("hip_friction_rate_scale", {}, "rad/s", G::kWalker, 1e-6, 100.0, 0.01,
                              "0.01", "relative hip rate of the friction's tanh", kNoUrdf),
                          &W::hip_friction_rate_scale_radps));
  t.push_back(walkerField(row("rotor_inertia", {}, "kg m^2", G::kWalker, 0.0, 0.1, 0.0, "0",
                              "hip motor rotor inertia J_r at the motor (the hip sees "
                              "gear_ratio^2 J_r)",
                              kNoUrdf),
                          &W::rotor_inertia_kgm2));
  t.push_back(walkerField(row("gear_ratio", {}, "", G::kWalker, 1e-3, 1000.0, 10.0, "10",
                              "hip gear ratio n: rotor turns per hip turn", kNoUrdf),
                          &W::hip_gear_ratio));
  t.push_back(walkerField(row("support_leg_inertia", {}, "kg m^2", G::kWalker, 0.0, 100.0, 0.0,
                              "0 (from its links: 0.2133 uniform)",
                              "the stance leg's inertia about its centre (Table 1's I1: 0.21); 0: "
                              "from its links; the swing leg's unchanged",
                              kNoUrdf),
                          &W::support_leg_inertia_kgm2));

  const std::vector<LegRowText> legs = legRows();
  for (const LegRowText& l : legs) {
    ModelParameter both =
        legField(row(l.suffix, l.both_aliases, l.unit, G::kBothLegs, l.min, l.max, kNotInModel,
                     "the URDF's", l.meaning + "; both legs", "each leg's (the rows below)"),
                 -1, l.member, l.scale);
    both.inner_row = "inner_" + l.suffix;
    both.outer_row = "outer_" + l.suffix;
    t.push_back(both);
  }
  for (int leg = 0; leg < 2; ++leg) {
    const std::string side = leg == 0 ? "inner" : "outer";
    const std::string which = leg == 0 ? "the inner leg" : "the outer pair";
    for (const LegRowText& l : legs) {
      const std::string urdf = l.urdf(side);
      t.push_back(
          legField(row(side + "_" + l.suffix, {}, l.unit, leg == 0 ? G::kInnerLeg : G::kOuterLeg,
                       l.min, l.max, kNotInModel, "the URDF's", l.meaning + "; " + which, urdf),
                   leg, l.member, l.scale));
    }
  }
  return t;
}

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string normal(std::string name) {
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

const char* groupName(ParameterGroup g) {
  switch (g) {
    case ParameterGroup::kController:
      return "controller";
    case ParameterGroup::kWalker:
      return "walker";
    case ParameterGroup::kBothLegs:
      return "both legs";
    case ParameterGroup::kInnerLeg:
      return "inner leg";
    case ParameterGroup::kOuterLeg:
      return "outer pair";
  }
  return "";
}
}  // namespace

std::string ModelParameter::optionName(const std::string& name) {
  std::string o = name;
  std::replace(o.begin(), o.end(), '_', '-');
  return o;
}

std::string ModelParameter::rangeText() const {
  return "[" + number(min) + ", " + number(max) + "]" + (unit.empty() ? "" : " " + unit);
}

std::string ModelParameter::outOfRangeText(const std::string& given_name, double value) const {
  return given_name + ": " + number(value) + " is out of range " + rangeText();
}

const std::vector<ModelParameter>& modelParameters() {
  static const std::vector<ModelParameter> registry = buildRegistry();
  return registry;
}

const ModelParameter* findModelParameter(const std::string& name) {
  const std::string n = normal(name);
  for (const ModelParameter& p : modelParameters()) {
    if (p.name == n) return &p;
    for (const std::string& a : p.aliases)
      if (a == n) return &p;
  }
  return nullptr;
}

std::vector<const ModelParameter*> plantParameters() {
  std::vector<const ModelParameter*> rows;
  for (const ModelParameter& p : modelParameters())
    if (p.group != ParameterGroup::kController && !p.inUrdf()) rows.push_back(&p);
  return rows;
}

const char* sourceName(ParameterSource source) {
  switch (source) {
    case ParameterSource::kDefault:
      return "default";
    case ParameterSource::kUrdf:
      return "urdf";
    case ParameterSource::kOption:
      return "option";
  }
  return "";
}

void applySettings(const std::vector<ParameterSetting>& settings, ModelValues* values) {
  for (size_t i = 0; i < settings.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (settings[i].parameter == settings[j].parameter)
        throw std::invalid_argument(settings[i].given_as + ": " + settings[j].given_as +
                                    " sets the same parameter (" + settings[i].parameter->name +
                                    "): give one");
  for (const ModelParameter& p : modelParameters())
    for (const ParameterSetting& s : settings) {
      if (s.parameter != &p) continue;
      if (!p.inRange(s.value)) throw std::invalid_argument(p.outOfRangeText(s.given_as, s.value));
      p.set(values, s.value);
    }
}

void applySettings(const std::vector<ParameterSetting>& settings, WalkerParameters* parameters) {
  ModelValues values;
  values.parameters = *parameters;
  applySettings(settings, &values);
  *parameters = values.parameters;
}

void setParameter(std::vector<ParameterSetting>* settings, const std::string& name, double value) {
  const ModelParameter* parameter = findModelParameter(name);
  if (!parameter) throw std::logic_error("'" + name + "' is not in the model registry");
  for (ParameterSetting& s : *settings)
    if (s.parameter == parameter) {
      s.value = value;
      return;
    }
  settings->push_back({parameter, value, ModelParameter::optionName(name)});
}

double settingValue(const std::vector<ParameterSetting>& settings, const std::string& name) {
  const ModelParameter* parameter = findModelParameter(name);
  for (const ParameterSetting& s : settings)
    if (s.parameter == parameter) return s.value;
  return std::numeric_limits<double>::quiet_NaN();
}

std::string registryMarkdownTable() {
  std::string t = "| name | unit | applies to | allowed | default | in the URDF | meaning |\n";
  t += "|---|---|---|---|---|---|---|\n";
  for (const ModelParameter& p : modelParameters()) {
    std::string name = "`" + p.name + "`";
    for (const std::string& a : p.aliases) name += " (`" + a + "`)";
    t += "| " + name + " | " + p.unit + " | " + groupName(p.group) + " | [" + number(p.min) + ", " +
         number(p.max) + "] | " + p.default_text + " | " + p.urdf + " | " + p.meaning + " |\n";
  }
  return t;
}

}  // namespace walker_sim

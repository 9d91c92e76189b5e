// The fittable model parameters (every row of the registry, model_registry.h, under its option
// name) and the gait figures a fit compares.
#include <cmath>
#include <limits>

#include "walker_analysis/fit.h"
#include "walker_sim/constants.h"

namespace walker_sim {
namespace analysis {
namespace {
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

FitParameter fitParameter(const ModelParameter& r) {
  FitParameter f{ModelParameter::optionName(r.name), r.unit, r.get, r.set};
  if (r.group == ParameterGroup::kBothLegs) {
    const ModelParameter* inner = findModelParameter(r.inner_row);
    const ModelParameter* outer = findModelParameter(r.outer_row);
    f.set = [inner, outer](ModelValues* m, double v) {
      double a = inner->get(*m), b = outer->get(*m);
      setBothLegs(&a, &b, v);
      inner->set(m, a);
      outer->set(m, b);
    };
  }
  return f;
}

std::vector<FitParameter> buildTable() {
  std::vector<FitParameter> t;
  for (const ModelParameter& r : modelParameters()) t.push_back(fitParameter(r));
  return t;
}
}  // namespace

const std::vector<FitParameter>& fitParameters() {
  static const std::vector<FitParameter> table = buildTable();
  return table;
}

const FitParameter* findFitParameter(const std::string& name) {
  const ModelParameter* r = findModelParameter(name);
  if (!r) return nullptr;
  const std::string option = ModelParameter::optionName(r->name);
  for (const FitParameter& p : fitParameters())
    if (p.name == option) return &p;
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

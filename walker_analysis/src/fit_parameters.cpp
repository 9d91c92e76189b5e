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
      "period",   "step-length",         "step-length-inner",   "step-length-outer",
      "velocity", "step-duration-inner", "step-duration-outer", "clearance"};
  return names;
}

namespace {
// The mean of a step figure over the cycle's steps with `stance` standing (`otherwise` without
// one).
template <typename Figure>
double legMean(const LimitCycle& c, Leg stance, Figure figure, double otherwise) {
  double sum = 0.0;
  int n = 0;
  for (const StepRecord& s : c.steps)
    if (s.stance == stance) {
      sum += figure(s);
      ++n;
    }
  return n > 0 ? sum / n : otherwise;
}

// The mean length and duration of the cycle's steps with `stance` standing (the mean step, half
// the period, without one).
double legStepLength(const LimitCycle& c, Leg stance) {
  return legMean(
      c, stance, [](const StepRecord& s) { return s.length_m; }, c.step_length_m);
}
double legStepDuration(const LimitCycle& c, Leg stance) {
  return legMean(
      c, stance, [](const StepRecord& s) { return s.duration_s; }, 0.5 * c.period_s);
}
}  // namespace

double gaitFigure(const LimitCycle& c, const std::string& name) {
  if (!c.found) return std::numeric_limits<double>::quiet_NaN();
  if (name == "period") return c.period_s;
  if (name == "step-length") return c.step_length_m;
  if (name == "step-length-inner") return legStepLength(c, Leg::kInner);
  if (name == "step-length-outer") return legStepLength(c, Leg::kOuter);
  if (name == "velocity") return c.velocity_mps;
  if (name == "step-duration-inner") return legStepDuration(c, Leg::kInner);
  if (name == "step-duration-outer") return legStepDuration(c, Leg::kOuter);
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

namespace {
// Which targets are functions of others: the period of both legs' step durations, the mean step
// length of both legs' step lengths (when both legs' are targets), and the velocity of the period
// and the mean step length (when both are available, as targets or from the legs').
struct FigureDependence {
  int period = -1, mean = -1, inner = -1, outer = -1, velocity = -1;
  int duration_inner = -1, duration_outer = -1;
  bool period_dependent = false, mean_dependent = false, velocity_dependent = false;
};

FigureDependence figureDependence(const std::vector<GaitFigureTarget>& targets) {
  FigureDependence d;
  for (size_t i = 0; i < targets.size(); ++i) {
    const std::string& n = targets[i].name;
    int* slot = n == "period"                ? &d.period
                : n == "step-length"         ? &d.mean
                : n == "step-length-inner"   ? &d.inner
                : n == "step-length-outer"   ? &d.outer
                : n == "velocity"            ? &d.velocity
                : n == "step-duration-inner" ? &d.duration_inner
                : n == "step-duration-outer" ? &d.duration_outer
                                             : nullptr;
    if (slot && *slot < 0) *slot = static_cast<int>(i);
  }
  const bool both_lengths = d.inner >= 0 && d.outer >= 0;
  const bool both_durations = d.duration_inner >= 0 && d.duration_outer >= 0;
  d.period_dependent = d.period >= 0 && both_durations;
  d.mean_dependent = d.mean >= 0 && both_lengths;
  d.velocity_dependent =
      d.velocity >= 0 && (d.period >= 0 || both_durations) && (d.mean >= 0 || both_lengths);
  return d;
}
}  // namespace

Eigen::MatrixXd GaitFigureData::errorMap() const {
  const FigureDependence d = figureDependence(targets_);
  const Eigen::Index m = static_cast<Eigen::Index>(targets_.size());
  std::vector<Eigen::Index> column(targets_.size(), -1);
  Eigen::Index n = 0;
  for (size_t i = 0; i < targets_.size(); ++i) {
    const int row = static_cast<int>(i);
    if ((d.period_dependent && row == d.period) || (d.mean_dependent && row == d.mean) ||
        (d.velocity_dependent && row == d.velocity))
      continue;
    column[i] = n++;
  }
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(m, n);
  for (size_t i = 0; i < targets_.size(); ++i)
    if (column[i] >= 0) e(static_cast<Eigen::Index>(i), column[i]) = 1.0;
  // Relative errors: a sum's (the period of two steps, twice the mean step) is its parts'
  // weighted by their values; the velocity's (2 mean / period) is the mean's less the period's.
  auto sumError = [&](int a, int b) {
    const double va = targets_[a].value, vb = targets_[b].value;
    return Eigen::RowVectorXd((va * e.row(a) + vb * e.row(b)) / (va + vb));
  };
  Eigen::RowVectorXd period_error = Eigen::RowVectorXd::Zero(n);
  if (d.duration_inner >= 0 && d.duration_outer >= 0) {
    period_error = sumError(d.duration_inner, d.duration_outer);
    if (d.period_dependent) e.row(d.period) = period_error;
  } else if (d.period >= 0) {
    period_error = e.row(d.period);
  }
  Eigen::RowVectorXd mean_error = Eigen::RowVectorXd::Zero(n);
  if (d.inner >= 0 && d.outer >= 0) {
    mean_error = sumError(d.inner, d.outer);
    if (d.mean_dependent) e.row(d.mean) = mean_error;
  } else if (d.mean >= 0) {
    mean_error = e.row(d.mean);
  }
  if (d.velocity_dependent) e.row(d.velocity) = mean_error - period_error;
  return e;
}

std::vector<std::pair<std::string, std::string>> GaitFigureData::dependentResiduals() const {
  const FigureDependence d = figureDependence(targets_);
  std::vector<std::pair<std::string, std::string>> out;
  const std::string durations = "step-duration-inner + step-duration-outer";
  const std::string lengths = "step-length-inner + step-length-outer";
  if (d.period_dependent) out.emplace_back("period", durations);
  if (d.mean_dependent) out.emplace_back("step-length", "(" + lengths + ") / 2");
  if (d.velocity_dependent) {
    const std::string distance = d.mean >= 0 ? "2 step-length" : "(" + lengths + ")";
    const std::string time = d.period >= 0 ? "period" : "(" + durations + ")";
    out.emplace_back("velocity", distance + " / " + time);
  }
  return out;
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

// walker_gait_reference: the limit cycle of a URDF's walker (Newton's fixed point of the step map,
// gait/gait.h) as one JSON object: found, stable, period_s, step_length_m, velocity_mps. The
// rostests' reference gait, computed as `walker_analysis limit-cycle --urdf FILE --k K --theta3
// SOURCE --json` computes it (the same model, integrator tolerance 1e-10 and Newton options), so
// that walker_sim's tests need not the analysis package above it.
//
//   walker_gait_reference --urdf FILE [--k 6] [--theta3 true|estimate]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "walker_control/self_excitation_law.h"
#include "walker_control/xml_limits.h"
#include "walker_sim/gait/gait.h"
#include "walker_sim/model_registry.h"
#include "walker_sim/parameters.h"
#include "walker_sim/urdf_loader.h"

namespace {

int usage(const std::string& why) {
  std::fprintf(stderr,
               "walker_gait_reference: %s\n"
               "usage: walker_gait_reference --urdf FILE [--k 6] [--theta3 true|estimate]\n",
               why.c_str());
  return 2;
}

bool decimal(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*value);
}

// %.17g: the double itself (a JSON reader gets the value walker_analysis's JSON gives).
std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf, theta3 = "true";
  double k = 6.0;
  for (int i = 1; i < argc; ++i) {
    const std::string option = argv[i];
    if (option != "--urdf" && option != "--k" && option != "--theta3")
      return usage("unknown option '" + option + "'");
    if (i + 1 >= argc) return usage(option + ": a value is missing");
    const std::string value = argv[++i];
    if (option == "--urdf")
      urdf = value;
    else if (option == "--k") {
      if (!decimal(value, &k)) return usage("--k: expected a decimal number, got '" + value + "'");
    } else if (value == "true" || value == "estimate")
      theta3 = value;
    else
      return usage("--theta3: expected 'true' or 'estimate', got '" + value + "'");
  }
  if (urdf.empty()) return usage("--urdf FILE is required");
  try {
    std::string text;
    const std::string unread =
        walker_control::readTextFile(urdf, walker_control::kXmlMaxBytes, &text);
    if (!unread.empty()) throw std::invalid_argument("--urdf " + urdf + ": " + unread);
    walker_sim::ModelValues model;
    model.parameters = walker_sim::loadWalkerFromUrdfString(text);
    model.control.theta3_source = theta3 == "true" ? walker_control::Theta3Source::kGroundTruth
                                                   : walker_control::Theta3Source::kEstimate;
    std::vector<walker_sim::ParameterSetting> settings;
    walker_sim::setParameter(&settings, "k", k);
    walker_sim::applySettings(settings, &model);
    const std::string error = walker_sim::validate(model.parameters);
    if (!error.empty()) throw std::invalid_argument("model parameters: " + error);
    walker_sim::analysis::GaitSystem system(model.parameters, model.control,
                                            walker_sim::analysis::analysisSimulatorOptions(1e-10));
    const walker_sim::analysis::LimitCycle c =
        walker_sim::analysis::findLimitCycle(system, walker_sim::analysis::LimitCycleOptions());
    const double nan = std::nan("");
    std::printf(
        "{\"found\": %s, \"stable\": %s, \"period_s\": %s, \"step_length_m\": %s, "
        "\"velocity_mps\": %s}\n",
        c.found ? "true" : "false", c.found && c.has_multipliers && c.stable ? "true" : "false",
        number(c.found ? c.period_s : nan).c_str(), number(c.found ? c.step_length_m : nan).c_str(),
        number(c.found ? c.velocity_mps : nan).c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walker_gait_reference: %s\n", e.what());
    return 1;
  }
}

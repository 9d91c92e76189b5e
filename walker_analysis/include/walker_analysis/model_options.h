// The model a subcommand analyses: which walker (Table 1's uniform model, the robot of Table 2
// from walker.urdf, or any URDF of the same tree), the controller, and the
// registry's parameters every subcommand accepts (model_registry.h: --k, --knee-damping, ...).
// Also the link-parameter changes of the parameter studies (Section 4.3).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <walker_control/self_excitation_law.h>

#include "walker_sim/model_registry.h"
#include "walker_sim/parameters.h"

namespace walker_sim {
namespace analysis {
struct ModelSpec {
  // "uniform" (Table 1), "robot" (walker.urdf) or "identified" (walker_identified.urdf)
  std::string model = "uniform";
  std::string urdf_path;  // when set, the model comes from this URDF instead
  // The registry's parameters given (model_registry.h), applied in registry order after the link
  // changes below; k unset: the model's (uniform: 6, true theta3; robot: 3, the eq.-10 estimate).
  std::vector<ParameterSetting> settings;
  std::string theta3;  // "", "true" or "estimate"
  // Section 4.3's link changes (NaN: unchanged); the legs become uniform bars when one is set.
  double leg_length_m = std::numeric_limits<double>::quiet_NaN();
  double shank_length_ratio = std::numeric_limits<double>::quiet_NaN();
  double shank_mass_ratio = std::numeric_limits<double>::quiet_NaN();
  std::string mass_scaling = "constant";  // for leg_length_m: "constant" or "square"

  // Sets a registry parameter (by its name or an alias), replacing an earlier setting of it;
  // std::logic_error for a name the registry lacks.
  void set(const std::string& name, double value);
  // The value set for a parameter (by any of its names); NaN when not set.
  double value(const std::string& name) const;
};

enum class MassScaling {
  kConstant,  // Fig. 10: m2 = m3 = 2 kg whatever the leg length
  kSquare,    // Fig. 11: the leg's mass grows with the square of its length (2 kg at 0.4 m)
};

struct GaitModel : ModelValues {
  std::string name;  // what was loaded, for the reports
  // Where each registry row's value came from (modelParameters() order).
  std::vector<ParameterSource> sources;
};

// Throws std::invalid_argument with a message that names the option and its allowed values.
GaitModel buildModel(const ModelSpec& spec);

// Where walker_description's URDFs are: $WALKER_DESCRIPTION_DIR/urdf, then walker_description's
// urdf/ in a source, devel or install space (walker_sim/package_files.h). Empty when none has
// the file; `searched` (optional) gets every directory looked in.
std::string findDescriptionUrdf(const std::string& file_name,
                                std::vector<std::string>* searched = nullptr);

// Section 4.3's parameter changes, applied to both legs; the links become uniform bars (the
// paper computes "the center of mass and the moment of inertia ... assuming a uniform mass
// distribution"), keeping each leg's damping and knee offset.
void setLegLength(WalkerParameters* p, double leg_length_m, MassScaling scaling);
void setShankLengthRatio(WalkerParameters* p, double ratio);  // l3 / (l2 + l3), leg length kept
void setShankMassRatio(WalkerParameters* p, double ratio);    // m3 / (m2 + m3), leg mass kept

}  // namespace analysis
}  // namespace walker_sim

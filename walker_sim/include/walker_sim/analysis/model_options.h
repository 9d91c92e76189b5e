// The model a subcommand analyses: which walker (Table 1's uniform model, the robot of Table 2
// from walker.urdf, or any URDF of the same tree), the controller, and the overrides every
// subcommand accepts (--k, --gamma, --slope-deg, --restitution, --knee-offset-deg, --theta3).
// Also the link-parameter changes of the parameter studies (Section 4.3).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <walker_control/self_excitation_law.h>

#include "walker_sim/parameters.h"

namespace walker_sim {
namespace analysis {
struct ModelSpec {
  std::string model = "uniform";  // "uniform" (Table 1) or "robot" (walker.urdf, Table 2)
  std::string urdf_path;          // when set, the model comes from this URDF instead
  // NaN: the model's default (uniform: k = 6, true theta3; robot: k = 3, the eq.-10 estimate).
  double k = std::numeric_limits<double>::quiet_NaN();
  double gamma_nms = std::numeric_limits<double>::quiet_NaN();  // both knee dampers
  double slope_deg = std::numeric_limits<double>::quiet_NaN();
  double restitution = std::numeric_limits<double>::quiet_NaN();      // heel-strike factor (0.94)
  double knee_offset_deg = std::numeric_limits<double>::quiet_NaN();  // both knee stoppers
  // One leg's knee (after gamma_nms and knee_offset_deg), the hip (docs/model.md); NaN: unchanged.
  double inner_knee_offset_deg = std::numeric_limits<double>::quiet_NaN();
  double outer_knee_offset_deg = std::numeric_limits<double>::quiet_NaN();
  double inner_knee_damping_nms = std::numeric_limits<double>::quiet_NaN();
  double outer_knee_damping_nms = std::numeric_limits<double>::quiet_NaN();
  double hip_damping_nms = std::numeric_limits<double>::quiet_NaN();
  double hip_friction_nm = std::numeric_limits<double>::quiet_NaN();
  double hip_friction_rate_scale_radps = std::numeric_limits<double>::quiet_NaN();
  double rotor_inertia_kgm2 = std::numeric_limits<double>::quiet_NaN();  // J_r, the rotor's own
  double gear_ratio = std::numeric_limits<double>::quiet_NaN();
  // Table 1's I1 for the stance leg only (0.21; NaN: from its links, 0.2133 for the bars).
  double support_leg_inertia_kgm2 = std::numeric_limits<double>::quiet_NaN();
  std::string theta3;  // "", "true" or "estimate"
  double max_torque_nm = 20.0;
  // Section 4.3's link changes (NaN: unchanged); the legs become uniform bars when one is set.
  double leg_length_m = std::numeric_limits<double>::quiet_NaN();
  double shank_length_ratio = std::numeric_limits<double>::quiet_NaN();
  double shank_mass_ratio = std::numeric_limits<double>::quiet_NaN();
  std::string mass_scaling = "constant";  // for leg_length_m: "constant" or "square"
};

enum class MassScaling {
  kConstant,  // Fig. 10: m2 = m3 = 2 kg whatever the leg length
  kSquare,    // Fig. 11: the leg's mass grows with the square of its length (2 kg at 0.4 m)
};

struct GaitModel {
  std::string name;  // what was loaded, for the reports
  WalkerParameters parameters;
  walker_control::SelfExcitationConfig control;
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

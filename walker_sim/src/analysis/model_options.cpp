#include "walker_sim/analysis/model_options.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "walker_control/xml_limits.h"
#include "walker_sim/constants.h"
#include "walker_sim/package_files.h"
#include "walker_sim/urdf_loader.h"

namespace walker_sim {
namespace analysis {
namespace {

// A regular file (stat only: opening a FIFO found there would block).
bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

std::string joinSearched(const std::vector<std::string>& dirs) {
  std::string text;
  for (const std::string& dir : dirs) text += (text.empty() ? "" : ", ") + dir;
  return text.empty() ? "nothing" : text;
}
}  // namespace

std::string findDescriptionUrdf(const std::string& file_name, std::vector<std::string>* searched) {
  const char* env = std::getenv("WALKER_DESCRIPTION_DIR");
  if (env && *env) {
    if (searched) searched->push_back(env);
    const std::string path = std::string(env) + "/urdf/" + file_name;
    if (exists(path)) return path;
  }
  return findPackageFile("walker_description", "urdf/" + file_name, searched);
}

namespace {
// The walker of --urdf or --model; robot_like: the robot's defaults apply (k = 3, eq. (10)).
GaitModel loadModel(const ModelSpec& spec, bool* robot_like) {
  GaitModel m;
  *robot_like = false;
  if (!spec.urdf_path.empty()) {
    // Read through the limits (a regular file of at most 1 MiB: /dev/zero, a FIFO or a directory
    // is refused unread), then checked and parsed; every message names the file.
    std::string text;
    const std::string unread =
        walker_control::readTextFile(spec.urdf_path, walker_control::kXmlMaxBytes, &text);
    require(unread.empty(), "--urdf " + spec.urdf_path + ": " + unread);
    try {
      m.parameters = loadWalkerFromUrdfString(text);
    } catch (const std::exception& e) {
      throw std::invalid_argument("--urdf " + spec.urdf_path + ": " + e.what());
    }
    m.name = spec.urdf_path;
    *robot_like = true;
  } else if (spec.model == "uniform") {
    m.parameters = WalkerParameters::paperUniform();
    m.name = "uniform (Table 1)";
  } else if (spec.model == "robot") {
    std::vector<std::string> searched;
    const std::string path = findDescriptionUrdf("walker.urdf", &searched);
    require(!path.empty(),
            "--model robot: walker_description/urdf/walker.urdf not found; set "
            "WALKER_DESCRIPTION_DIR to the walker_description folder or pass --urdf PATH "
            "(searched: " +
                joinSearched(searched) + ")");
    m.parameters = loadWalkerFromUrdfFile(path);
    m.name = "robot (Table 2 after improvement, " + path + ")";
    *robot_like = true;
  } else
    throw std::invalid_argument("--model: expected 'uniform' or 'robot', got '" + spec.model + "'");

  return m;
}

// --gamma, --slope-deg, --restitution, --knee-offset-deg and the link changes.
void applyOverrides(const ModelSpec& spec, WalkerParameters* model) {
  WalkerParameters& p = *model;
  if (!std::isnan(spec.gamma_nms)) {
    require(std::isfinite(spec.gamma_nms) && spec.gamma_nms >= 0.0,
            "--gamma: the knee damping must be >= 0 N m s/rad");
    for (auto& leg : p.legs) leg.knee_damping_nms = spec.gamma_nms;
  }
  if (!std::isnan(spec.slope_deg)) {
    require(std::isfinite(spec.slope_deg) && std::abs(spec.slope_deg) <= 15.0,
            "--slope-deg: the slope must be in [-15, 15] deg");
    p.slope_rad = spec.slope_deg * kRadPerDeg;
  }
  if (!std::isnan(spec.restitution)) {
    require(std::isfinite(spec.restitution) && spec.restitution > 0.0 && spec.restitution <= 1.0,
            "--restitution: the heel-strike velocity factor must be in (0, 1] (the paper's robot: "
            "0.94)");
    p.heel_strike_velocity_factor = spec.restitution;
  }
  if (!std::isnan(spec.knee_offset_deg)) {
    require(std::isfinite(spec.knee_offset_deg) && std::abs(spec.knee_offset_deg) <= 20.0,
            "--knee-offset-deg: the knee stopper offset must be in [-20, 20] deg");
    for (auto& leg : p.legs) leg.knee_offset_rad = spec.knee_offset_deg * kRadPerDeg;
  }
  if (!std::isnan(spec.leg_length_m)) {
    if (spec.mass_scaling != "constant" && spec.mass_scaling != "square")
      throw std::invalid_argument("--mass-scaling: expected 'constant' or 'square', got '" +
                                  spec.mass_scaling + "'");
    require(std::isfinite(spec.leg_length_m) && spec.leg_length_m > 0.05 && spec.leg_length_m < 5.0,
            "--leg-length: must be in (0.05, 5) m");
    setLegLength(&p, spec.leg_length_m,
                 spec.mass_scaling == "square" ? MassScaling::kSquare : MassScaling::kConstant);
  }
  if (!std::isnan(spec.shank_length_ratio)) {
    require(spec.shank_length_ratio > 0.0 && spec.shank_length_ratio < 1.0,
            "--shank-length-ratio: must be in (0, 1)");
    setShankLengthRatio(&p, spec.shank_length_ratio);
  }
  if (!std::isnan(spec.shank_mass_ratio)) {
    require(spec.shank_mass_ratio > 0.0 && spec.shank_mass_ratio < 1.0,
            "--shank-mass-ratio: must be in (0, 1)");
    setShankMassRatio(&p, spec.shank_mass_ratio);
  }
}

// The per-leg knee options, the hip's and the support leg's inertia; the model's validate()
// checks the ranges.
void applyJointOverrides(const ModelSpec& spec, WalkerParameters* p) {
  const auto set = [](double value, double scale, double* field) {
    if (!std::isnan(value)) *field = value * scale;
  };
  set(spec.inner_knee_offset_deg, kRadPerDeg, &p->leg(Leg::kInner).knee_offset_rad);
  set(spec.outer_knee_offset_deg, kRadPerDeg, &p->leg(Leg::kOuter).knee_offset_rad);
  set(spec.inner_knee_damping_nms, 1.0, &p->leg(Leg::kInner).knee_damping_nms);
  set(spec.outer_knee_damping_nms, 1.0, &p->leg(Leg::kOuter).knee_damping_nms);
  set(spec.hip_damping_nms, 1.0, &p->hip_damping_nms);
  set(spec.hip_friction_nm, 1.0, &p->hip_friction_nm);
  set(spec.hip_friction_rate_scale_radps, 1.0, &p->hip_friction_rate_scale_radps);
  set(spec.rotor_inertia_kgm2, 1.0, &p->rotor_inertia_kgm2);
  set(spec.gear_ratio, 1.0, &p->hip_gear_ratio);
  set(spec.support_leg_inertia_kgm2, 1.0, &p->support_leg_inertia_kgm2);
}

void setControl(const ModelSpec& spec, bool robot_like,
                walker_control::SelfExcitationConfig* control) {
  const double k = std::isnan(spec.k) ? (robot_like ? 3.0 : 6.0) : spec.k;
  require(std::isfinite(k) && std::abs(k) <= 200.0,
          "--k: the gain must be a number in [-200, 200] N m/rad");
  control->gain_nm_per_rad = k;
  require(spec.max_torque_nm > 0.0 && std::isfinite(spec.max_torque_nm),
          "--max-torque must be > 0 N m");
  control->max_torque_nm = spec.max_torque_nm;
  if (spec.theta3.empty())
    control->theta3_source = robot_like ? walker_control::Theta3Source::kEstimate
                                        : walker_control::Theta3Source::kGroundTruth;
  else if (spec.theta3 == "true")
    control->theta3_source = walker_control::Theta3Source::kGroundTruth;
  else if (spec.theta3 == "estimate")
    control->theta3_source = walker_control::Theta3Source::kEstimate;
  else
    throw std::invalid_argument("--theta3: expected 'true' or 'estimate', got '" + spec.theta3 +
                                "'");
}
}  // namespace

GaitModel buildModel(const ModelSpec& spec) {
  bool robot_like = false;
  GaitModel m = loadModel(spec, &robot_like);
  applyOverrides(spec, &m.parameters);
  applyJointOverrides(spec, &m.parameters);
  setControl(spec, robot_like, &m.control);
  const std::string error = validate(m.parameters);
  if (!error.empty()) throw std::invalid_argument("model parameters: " + error);
  return m;
}

namespace {
void rebuild(LegParameters* leg, double thigh_length, double shank_length, double thigh_mass,
             double shank_mass) {
  leg->thigh = uniformBar(thigh_mass, thigh_length);
  leg->shank = uniformBar(shank_mass, shank_length);
}
}  // namespace

void setLegLength(WalkerParameters* p, double leg_length_m, MassScaling scaling) {
  require(std::isfinite(leg_length_m) && leg_length_m > 0.05 && leg_length_m < 5.0,
          "leg length must be in (0.05, 5) m");
  for (auto& leg : p->legs) {
    double m2 = 2.0, m3 = 2.0;
    if (scaling == MassScaling::kSquare) {
      const double r = leg_length_m / 0.8;
      m2 = m3 = 2.0 * r * r;
    }
    rebuild(&leg, 0.5 * leg_length_m, 0.5 * leg_length_m, m2, m3);
  }
}

void setShankLengthRatio(WalkerParameters* p, double ratio) {
  require(std::isfinite(ratio) && ratio > 0.0 && ratio < 1.0,
          "shank length ratio must be in (0, 1)");
  for (auto& leg : p->legs) {
    const double l = leg.length_m();
    rebuild(&leg, (1.0 - ratio) * l, ratio * l, leg.thigh.mass_kg, leg.shank.mass_kg);
  }
}

void setShankMassRatio(WalkerParameters* p, double ratio) {
  require(std::isfinite(ratio) && ratio > 0.0 && ratio < 1.0, "shank mass ratio must be in (0, 1)");
  for (auto& leg : p->legs) {
    const double m = leg.mass_kg();
    rebuild(&leg, leg.thigh.length_m, leg.shank.length_m, (1.0 - ratio) * m, ratio * m);
  }
}

}  // namespace analysis
}  // namespace walker_sim

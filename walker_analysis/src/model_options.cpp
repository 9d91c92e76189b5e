#include "walker_analysis/model_options.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "walker_analysis/provenance.h"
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

void ModelSpec::set(const std::string& name, double value) { setParameter(&settings, name, value); }

double ModelSpec::value(const std::string& name) const { return settingValue(settings, name); }

namespace {
// A walker_description URDF by name, or one line saying where it was looked for.
std::string descriptionUrdf(const std::string& model, const std::string& file) {
  std::vector<std::string> searched;
  const std::string path = findDescriptionUrdf(file, &searched);
  require(!path.empty(), "--model " + model + ": walker_description/urdf/" + file +
                             " not found; set WALKER_DESCRIPTION_DIR to the walker_description "
                             "folder or pass --urdf PATH (searched: " +
                             joinSearched(searched) + ")");
  return path;
}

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
    recordUrdfRead(spec.urdf_path, text);
    try {
      m.parameters = loadWalkerFromUrdfString(text);
    } catch (const std::exception& e) {
      throw std::invalid_argument("--urdf " + spec.urdf_path + ": " + e.what());
    }
    m.name = spec.urdf_path;
    *robot_like = true;
  } else if (spec.model == "uniform") {
    // Table 1 as stated (walker_uniform.urdf holds the same to its printed 10 digits; reading
    // that file instead moves the bars' inertias by 1.25e-9 relative, enough to move a Newton
    // search onto another gait where two lie close: ModelRegistry.TheUniformUrdfIsTable1).
    m.parameters = WalkerParameters::paperUniform();
    m.name = "uniform (Table 1)";
  } else if (spec.model == "robot" || spec.model == "identified") {
    const bool robot = spec.model == "robot";
    const std::string path =
        descriptionUrdf(spec.model, robot ? "walker.urdf" : "walker_identified.urdf");
    // Read as loadWalkerFromUrdfFile reads it (through the limits), and hashed for the provenance.
    std::string text;
    const std::string unread =
        walker_control::readTextFile(path, walker_control::kXmlMaxBytes, &text);
    if (!unread.empty()) throw UrdfError("URDF file '" + path + "': " + unread);
    try {
      m.parameters = loadWalkerFromUrdfString(text);
    } catch (const UrdfError& e) {
      throw UrdfError("URDF file '" + path + "': " + e.what());
    }
    recordUrdfRead(path, text);
    m.name =
        (robot ? "robot (Table 2 after improvement, " : "identified (fitted to Section 5.3, ") +
        path + ")";
    *robot_like = true;
  } else
    throw std::invalid_argument("--model: expected 'uniform', 'robot' or 'identified', got '" +
                                spec.model + "'");
  return m;
}

// Section 4.3's link changes (before the registry's settings, which may change a link again).
void applyLinkChanges(const ModelSpec& spec, WalkerParameters* model) {
  WalkerParameters& p = *model;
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

void setControl(const ModelSpec& spec, bool robot_like,
                walker_control::SelfExcitationConfig* control) {
  if (std::isnan(spec.value("k"))) control->gain_nm_per_rad = robot_like ? 3.0 : 6.0;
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

// A row's source: set (directly, or through its both-legs row or one of its legs' rows), else
// from the URDF where a URDF holds it and one was read, else the default.
std::vector<ParameterSource> sourcesOf(const ModelSpec& spec, bool from_urdf) {
  const auto given = [&](const ModelParameter& p) {
    for (const ParameterSetting& s : spec.settings) {
      const ModelParameter& q = *s.parameter;
      if (&q == &p || q.inner_row == p.name || q.outer_row == p.name || p.inner_row == q.name ||
          p.outer_row == q.name)
        return true;
    }
    return false;
  };
  std::vector<ParameterSource> sources;
  for (const ModelParameter& p : modelParameters())
    sources.push_back(
        given(p) ? ParameterSource::kOption
                 : (p.inUrdf() && from_urdf ? ParameterSource::kUrdf : ParameterSource::kDefault));
  return sources;
}
}  // namespace

GaitModel buildModel(const ModelSpec& spec) {
  bool robot_like = false;
  GaitModel m = loadModel(spec, &robot_like);
  applyLinkChanges(spec, &m.parameters);
  setControl(spec, robot_like, &m.control);
  applySettings(spec.settings, &m);
  m.sources = sourcesOf(spec, !spec.urdf_path.empty() || spec.model != "uniform");
  const std::string error = validate(m.parameters);
  if (!error.empty()) throw std::invalid_argument("model parameters: " + error);
  const std::string control_error = walker_control::SelfExcitationLaw::validate(m.control);
  if (!control_error.empty()) throw std::invalid_argument("controller: " + control_error);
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

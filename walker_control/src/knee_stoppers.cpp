#include "walker_control/knee_stoppers.h"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <sstream>

#include "walker_control/xml_limits.h"

namespace walker_control {
namespace {
// The text's limits and numbers first (urdfdom's XML parser overflows the stack on deep nesting,
// and urdfdom reads "nan" in a <limit lower> as 0), then urdfdom.
std::string parse(const std::string& urdf_xml, urdf::ModelInterfaceSharedPtr* model) {
  const std::string refused = checkUrdfText(urdf_xml);
  if (!refused.empty()) return refused;
  *model = urdf::parseURDF(urdf_xml);
  return *model ? "" : "the URDF does not parse";
}

// The <limit> of joint `name` (the joint names of docs/conventions.md, walkerJointName()).
std::string limitOf(const urdf::ModelInterfaceSharedPtr& model, const char* name,
                    urdf::JointLimitsConstSharedPtr* limits) {
  urdf::JointConstSharedPtr joint = model->getJoint(name);
  if (!joint) return std::string("the URDF has no joint '") + name + "'";
  if (!joint->limits)
    return std::string("joint '") + name +
           "' has no <limit> (its range, velocity limit and, on a knee, stopper)";
  *limits = joint->limits;
  return "";
}
}  // namespace

std::string kneeStoppersFromUrdf(const std::string& urdf_xml, double* inner_rad,
                                 double* outer_rad) {
  urdf::ModelInterfaceSharedPtr model;
  const std::string unparsed = parse(urdf_xml, &model);
  if (!unparsed.empty()) return unparsed;
  double* out[2] = {inner_rad, outer_rad};
  for (int i = 0; i < 2; ++i) {
    const char* name = walkerJointName(1 + i);
    urdf::JointLimitsConstSharedPtr limits;
    const std::string missing = limitOf(model, name, &limits);
    if (!missing.empty()) return missing;
    if (!(limits->lower <= 0.0 && limits->lower >= -kMaxKneeStopperOffset_rad)) {
      std::ostringstream s;
      s << "joint '" << name << "' has lower limit " << limits->lower
        << " rad; the knee stopper must be in [" << -kMaxKneeStopperOffset_rad
        << ", 0] rad (at most 20 deg bent)";
      return s.str();
    }
    *out[i] = limits->lower;
  }
  return "";
}

std::string jointLimitsFromUrdf(const std::string& urdf_xml, WalkerJointLimits* limits) {
  urdf::ModelInterfaceSharedPtr model;
  const std::string unparsed = parse(urdf_xml, &model);
  if (!unparsed.empty()) return unparsed;
  WalkerJointLimits read{};
  for (int j = 0; j < kWalkerJointCount; ++j) {
    const char* name = walkerJointName(j);
    urdf::JointLimitsConstSharedPtr l;
    const std::string missing = limitOf(model, name, &l);
    if (!missing.empty()) return missing;
    std::ostringstream s;
    if (!(std::isfinite(l->lower) && std::isfinite(l->upper) && l->lower < l->upper))
      s << "joint '" << name << "' has the range [" << l->lower << ", " << l->upper
        << "] rad: lower and upper must be finite, lower < upper";
    else if (!(std::isfinite(l->velocity) && l->velocity > 0.0))
      s << "joint '" << name << "' has <limit velocity=\"" << l->velocity
        << "\">: it must be a finite rate > 0 rad/s";
    if (s.tellp() > 0) return s.str();
    read[j] = JointLimit{l->lower, l->upper, l->velocity};
  }
  *limits = read;
  return "";
}

}  // namespace walker_control

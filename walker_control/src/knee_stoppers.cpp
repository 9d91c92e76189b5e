#include "walker_control/knee_stoppers.h"

#include <urdf_parser/urdf_parser.h>

#include <sstream>

#include "walker_control/xml_limits.h"

namespace walker_control {
std::string kneeStoppersFromUrdf(const std::string& urdf_xml, double* inner_rad,
                                 double* outer_rad) {
  // Size, depth, text and numbers first: urdfdom's XML parser overflows the stack on deep
  // nesting, and urdfdom reads "nan" in a <limit lower> as 0.
  const std::string refused = checkUrdfText(urdf_xml);
  if (!refused.empty()) return refused;
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) return "the URDF does not parse";
  // The joint names of docs/conventions.md (kInnerKneeJoint, kOuterKneeJoint of
  // walker_control/ros/joint_state_reader.h).
  const char* names[2] = {"inner_knee", "outer_knee"};
  double* out[2] = {inner_rad, outer_rad};
  for (int i = 0; i < 2; ++i) {
    urdf::JointConstSharedPtr joint = model->getJoint(names[i]);
    if (!joint) return std::string("the URDF has no joint '") + names[i] + "'";
    if (!joint->limits)
      return std::string("joint '") + names[i] +
             "' has no <limit> (its lower limit is the knee stopper)";
    if (!(joint->limits->lower <= 0.0 && joint->limits->lower >= -kMaxKneeStopperOffset_rad)) {
      std::ostringstream s;
      s << "joint '" << names[i] << "' has lower limit " << joint->limits->lower
        << " rad; the knee stopper must be in [" << -kMaxKneeStopperOffset_rad
        << ", 0] rad (at most 20 deg bent)";
      return s.str();
    }
    *out[i] = joint->limits->lower;
  }
  return "";
}

}  // namespace walker_control

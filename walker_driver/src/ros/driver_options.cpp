// walker_driver_node's parameters: every entry of the table (driver_params.h) read in the
// table's order into its field of NodeOptions (walker_ros_utils::readTable), each followed by its
// cross-parameter check; the entries that are not bound (driverSpecialParams) read by their own
// code in their place.
#include <walker_control/knee_stoppers.h>
#include <walker_ros_utils/param_checks.h>

#include <functional>
#include <sstream>

#include "driver_node.h"
#include "driver_params.h"
#include "walker_driver/serial_port.h"

namespace walker_driver {
namespace {

using walker_ros_utils::ParamChecker;
using walker_ros_utils::ParamSpec;

// command_source: a node name, a list of node names (resolved in the driver's namespace, as
// caller ids are full names), or '' for every publisher. Default: walker_control.
std::vector<std::string> commandSourceNames(const ros::NodeHandle& pnh, ParamChecker* p) {
  const std::string kName = "command_source";
  std::vector<std::string> names;
  XmlRpc::XmlRpcValue v;
  if (!pnh.hasParam(kName)) {
    names.push_back("walker_control");
  } else if (pnh.getParam(kName, v)) {
    const char* kUse = "must be a node name, a list of node names, or '' (every publisher)";
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      const std::string x = static_cast<std::string>(v);
      if (!x.empty()) {
        names.push_back(x);
      }
    } else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      if (v.size() == 0) {
        p->fail(kName,
                "is an empty list, which would obey no publisher: name the controller, or "
                "'' for every publisher");
      }
      for (int i = 0; i < v.size(); ++i) {
        if (v[i].getType() != XmlRpc::XmlRpcValue::TypeString ||
            static_cast<std::string>(v[i]).empty()) {
          p->fail(kName, std::string("[") + std::to_string(i) + "] " + kUse);
        } else {
          names.push_back(static_cast<std::string>(v[i]));
        }
      }
    } else {
      p->fail(kName, kUse);
    }
  }
  return names;
}

std::vector<std::string> loadCommandSources(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                                            ParamChecker* p) {
  std::vector<std::string> resolved;
  for (const auto& n : commandSourceNames(pnh, p)) {
    try {
      resolved.push_back(nh.resolveName(n));
    } catch (const ros::InvalidNameException& e) {
      p->fail("command_source", "names '" + n + "', which is not a valid node name: " + e.what());
    }
  }
  return resolved;
}

// The URDF: the calibration pose (hip 0 and the knees on their stoppers, whose angles (-phi_off)
// are the URDF's lower limits of inner_knee and outer_knee: walker_control::kneeStoppersFromUrdf,
// the controller's reading of them) and the joints' ranges and velocity limits that bound the
// readings (walker_control::jointLimitsFromUrdf, the controller's too). Without a URDF the knee
// stoppers are 0 rad and only the currents are judged.
void readUrdf(const ros::NodeHandle& nh, const std::string& description_param, ParamChecker* p,
              double* pose_defaults, walker_control::WalkerJointLimits* limits, bool* have_limits) {
  double inner_stopper = 0.0;
  double outer_stopper = 0.0;
  std::string urdf;
  *have_limits = false;
  if (nh.getParam(description_param, urdf)) {
    std::string why = walker_control::kneeStoppersFromUrdf(urdf, &inner_stopper, &outer_stopper);
    if (why.empty()) {
      why = walker_control::jointLimitsFromUrdf(urdf, limits);
    }
    if (!why.empty()) {
      inner_stopper = outer_stopper = 0.0;
      p->fail(nh.resolveName(description_param), "is not a usable walker URDF: " + why);
    }
    *have_limits = why.empty();
  } else {
    ROS_WARN(
        "walker_driver: %s is not set: the calibration pose takes the knee stoppers at 0 rad, "
        "and the joints' angles, rates and count jumps go unchecked (only the motor current is)",
        nh.resolveName(description_param).c_str());
  }
  pose_defaults[kHip] = 0.0;
  pose_defaults[kInnerKnee] = inner_stopper;
  pose_defaults[kOuterKnee] = outer_stopper;
}

void requireSign(ParamChecker* p, const char* name, int* sign) {
  if (*sign == 0) {
    p->fail(name, "= 0 is not allowed: use 1 or -1");
    *sign = 1;
  }
}

// What is checked right after an entry is read (so the errors come in the table's order), and the
// reading of the entries without a field (driverSpecialParams()).
struct UrdfLimits {
  walker_control::WalkerJointLimits limits{};
  bool valid = false;
};

walker_ros_utils::ParamHooks checks(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                                    ParamChecker* p, NodeOptions* o, double* pose_defaults,
                                    UrdfLimits* urdf) {
  DriverConfig& c = o->core;
  JointCalibration& cal = c.calibration;
  return {
      {"port",
       [=] {
         if (o->port.empty())
           p->fail("port", "is empty: name the serial device, e.g. /dev/ttyUSB0");
       }},
      {"baud",
       [=] {
         if (!isSupportedBaud(o->baud)) {
           p->fail("baud", "= " + std::to_string(o->baud) +
                               " is not a supported rate: use one of " + supportedBaudList());
         }
       }},
      // A string or a list: not a row's type.
      {"command_source",
       [&nh, &pnh, p, o] { o->command_sources = loadCommandSources(nh, pnh, p); }},
      {"max_torque",
       [=, &c] {
         if (p->ok() && !(c.max_torque_nm <= c.reject_torque_nm)) {
           p->fail("max_torque", "= " + std::to_string(c.max_torque_nm) + " N m must not exceed " +
                                     p->resolved("reject_torque") + " = " +
                                     std::to_string(c.reject_torque_nm) + " N m");
         }
       }},
      {"hip_sign", [=, &c] { requireSign(p, "hip_sign", &c.signs[kHip]); }},
      {"inner_knee_sign", [=, &c] { requireSign(p, "inner_knee_sign", &c.signs[kInnerKnee]); }},
      {"outer_knee_sign", [=, &c] { requireSign(p, "outer_knee_sign", &c.signs[kOuterKnee]); }},
      {"current_sign", [=, &c] { requireSign(p, "current_sign", &c.current_sign); }},
      {"max_motor_current",
       [=, &c] {
         const double max_command_ma =
             c.max_torque_nm / (c.units.torque_constant_nm_per_a * c.units.gear_ratio) * 1e3;
         if (p->ok() && !(max_command_ma <= c.max_motor_current_ma)) {
           std::ostringstream why;
           why << "= " << c.max_motor_current_ma << " mA is below the " << max_command_ma
               << " mA that " << p->resolved("max_torque") << " = " << c.max_torque_nm
               << " N m needs (a current beyond it is a fault): raise it or lower max_torque";
           p->fail("max_motor_current", why.str());
         }
       }},
      {"robot_description_param",
       [&nh, p, o, pose_defaults, urdf] {
         readUrdf(nh, o->robot_description_param, p, pose_defaults, &urdf->limits, &urdf->valid);
       }},
      // The calibration pose's angles default to the URDF's (read with robot_description_param).
      {"calibration/hip_rad",
       [=, &cal](const ParamSpec& s) { cal.pose_rad[kHip] = p->number(s, pose_defaults[kHip]); }},
      {"calibration/inner_knee_rad",
       [=, &cal](const ParamSpec& s) {
         cal.pose_rad[kInnerKnee] = p->number(s, pose_defaults[kInnerKnee]);
       }},
      {"calibration/outer_knee_rad",
       [=, &cal](const ParamSpec& s) {
         cal.pose_rad[kOuterKnee] = p->number(s, pose_defaults[kOuterKnee]);
       }},
  };
}

}  // namespace

bool loadOptions(ros::NodeHandle& nh, ros::NodeHandle& pnh, NodeOptions* o, std::string* error) {
  ParamChecker p(pnh);
  double pose_defaults[kJointCount] = {0.0, 0.0, 0.0};  // set with robot_description_param
  UrdfLimits urdf;                                      // set with robot_description_param
  walker_ros_utils::readTable(p, driverParams(), o, checks(nh, pnh, &p, o, pose_defaults, &urdf));
  if (urdf.valid) {
    o->core.plausibility = walker_control::JointPlausibility(urdf.limits, o->joint_margins);
  }
  if (p.ok()) {
    const std::string why = o->core.validate();
    if (!why.empty()) {
      p.fail("(driver)", why);
    }
  }
  for (const auto& name : p.unknownParameters()) {
    if (name == pnh.resolveName("command_source")) {
      continue;  // read by loadCommandSources (a string or a list)
    }
    ROS_WARN("walker_driver: unknown parameter %s (ignored; a typo?)", name.c_str());
  }
  if (p.ok()) {
    ROS_INFO("walker_driver: joint limits %s; motor current at most %d mA",
             o->core.plausibility.describeLimits().c_str(), o->core.max_motor_current_ma);
  }
  *error = p.errorText();
  return p.ok();
}

}  // namespace walker_driver

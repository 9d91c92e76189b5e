// walker_emulator's parameters, read and checked from its table (emulator_params.h) in the
// table's order, each into its field (readTable), and the robot it emulates.
#include "emulator_options.h"

#include <walker_ros_utils/param_checks.h>

#include <algorithm>
#include <cmath>

#include "emulator_params.h"
#include "walker_sim/constants.h"
#include "walker_sim/urdf_loader.h"

namespace walker_emulator {
namespace {

using walker_ros_utils::ParamChecker;

// What the table's rows cannot say alone, each right after its row (readTable's hooks): the
// ground-truth rate (its default is state_rate) and the integration step against the state period.
walker_ros_utils::ParamHooks hooks(ParamChecker& p, EmulatorOptions* o) {
  return {
      {"port", [&p](const walker_ros_utils::ParamSpec& s) { (void)p.text(s); }},
      {"ground_truth_rate",
       [&p, o](const walker_ros_utils::ParamSpec& s) {
         const double gt_rate = p.number(s, o->state_rate_hz);
         o->ground_truth_decimation =
             std::max(1, static_cast<int>(std::lround(o->state_rate_hz / gt_rate)));
       }},
      {"integration_step",
       [&p, o] {
         const double step = o->robot.integration_step_s;
         const double tick = 1.0 / o->state_rate_hz;
         if (p.ok() && std::fabs(std::round(tick / step) * step - tick) > 1e-9) {
           p.fail("integration_step",
                  "must divide the state period 1/~state_rate = " + std::to_string(tick) + " s");
         }
       }},
  };
}

// The robot of ~urdf_file, or of the URDF in ~robot_description_param, on the floor asked for.
void loadWalker(ParamChecker& p, const EmulatorOptions& o, walker_sim::WalkerParameters* w) {
  ros::NodeHandle nh;
  try {
    if (!o.urdf_file.empty()) {
      *w = walker_sim::loadWalkerFromUrdfFile(o.urdf_file);
    } else {
      std::string urdf;
      if (!nh.getParam(o.robot_description_param, urdf)) {
        p.fail(nh.resolveName(o.robot_description_param),
               "(the URDF of the robot to emulate) is not set and ~urdf_file is empty; "
               "walker_control common.launch loads it");
      } else {
        *w = walker_sim::loadWalkerFromUrdfString(urdf);
      }
    }
  } catch (const std::exception& e) {
    p.fail(o.urdf_file.empty() ? nh.resolveName(o.robot_description_param) : "urdf_file",
           std::string("is not a usable walker URDF: ") + e.what());
  }
  walker_sim::applySettings(o.model, w);
  const std::string why = walker_sim::validate(*w);
  if (p.ok() && !why.empty()) {
    p.fail("slope_deg", "gives a walker the core rejects: " + why);
  }
}

}  // namespace

bool loadEmulatorOptions(ros::NodeHandle& pnh, EmulatorOptions* o, walker_sim::WalkerParameters* w,
                         std::string* error) {
  ParamChecker p(pnh);
  walker_ros_utils::readTable(p, emulatorParams(), o, hooks(p, o));
  if (p.ok()) {
    loadWalker(p, *o, w);
  }
  for (const auto& name : p.unknownParameters()) {
    ROS_WARN("walker_emulator: unknown parameter %s (ignored; a typo?)", name.c_str());
  }
  *error = p.errorText();
  return p.ok();
}

}  // namespace walker_emulator

// walker_emulator's parameters, read and checked from its table (emulator_params.h) in the
// table's order, and the robot it emulates.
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

const walker_ros_utils::ParamSpec& spec(const char* name) {
  return walker_ros_utils::findParam(emulatorParams(), name);
}

void readLinkAndWorld(ParamChecker& p, EmulatorOptions* o) {
  o->link = p.text(spec("link"));
  (void)p.text(spec("port"));  // an output (the slave's path, set at each opening): not read
  o->state_rate_hz = p.number(spec("state_rate"));
  const double gt_rate = p.number(spec("ground_truth_rate"), o->state_rate_hz);
  o->ground_truth_decimation =
      std::max(1, static_cast<int>(std::lround(o->state_rate_hz / gt_rate)));
  o->tf_rate_hz = p.number(spec("tf_rate"));
  o->urdf_file = p.text(spec("urdf_file"));
  o->robot_description_param = p.text(spec("robot_description_param"));
  o->model = walker_sim::readRegistryParams(p, emulatorParams());
  o->auto_reset = p.boolean(spec("auto_reset"));
  o->auto_reset_delay_s = p.number(spec("auto_reset_delay"));
  o->reset_duration_s = p.number(spec("reset_duration"));
  o->hold_until_enabled = p.boolean(spec("hold_until_enabled"));
}

void readRobot(ParamChecker& p, double state_rate_hz,
               const std::vector<walker_sim::ParameterSetting>& model, EmulatedRobotOptions* r) {
  r->integration_step_s = p.number(spec("integration_step"));
  const double tick = 1.0 / state_rate_hz;
  if (p.ok() &&
      std::fabs(std::round(tick / r->integration_step_s) * r->integration_step_s - tick) > 1e-9) {
    p.fail("integration_step",
           "must divide the state period 1/~state_rate = " + std::to_string(tick) + " s");
  }
  r->initial_step_length_m = p.number(spec("initial_step_length"));
  const std::string stance = p.choice(spec("initial_stance"));
  r->initial_stance = stance == "outer" ? walker_sim::Leg::kOuter : walker_sim::Leg::kInner;
  r->initial_omega_ratio = p.number(spec("initial_omega_ratio"));
  r->motor_counts_per_rev = p.number(spec("motor_counts_per_rev"));
  // The drive train is the device's too (the encoders' and the torque's gear).
  r->gear_ratio = walker_sim::settingValue(model, "gear_ratio");
  r->knee_counts_per_rev = p.number(spec("knee_counts_per_rev"));
  const char* pose_names[3] = {"hip_counts_at_pose", "inner_knee_counts_at_pose",
                               "outer_knee_counts_at_pose"};
  for (int j = 0; j < 3; ++j) {
    r->counts_at_pose[j] = p.integer(spec(pose_names[j]));
  }
  r->torque_constant_nm_per_a = p.number(spec("torque_constant"));
  r->motor_peak_torque_nm = p.number(spec("motor_peak_torque"));
  r->rotor_inertia_kgm2 = walker_sim::settingValue(model, "rotor_inertia");
  r->hip_friction_rate_scale_radps = walker_sim::settingValue(model, "hip_friction_rate_scale");
  r->encoder_noise_counts = p.number(spec("encoder_noise"));
  r->current_noise_ma = p.number(spec("current_noise"));
  r->seed = static_cast<unsigned>(p.integer(spec("seed")));
}

void readDeviceAndFaults(ParamChecker& p, EmulatorOptions* o) {
  o->device.current_limit_ma = static_cast<std::int16_t>(p.integer(spec("current_limit")));
  o->device.watchdog_timeout_us =
      static_cast<std::uint32_t>(std::lround(1e6 * p.number(spec("watchdog_timeout"))));
  o->state_latency_s = p.number(spec("state_latency"));
  o->command_latency_s = p.number(spec("command_latency"));
  o->corrupt_byte_rate = p.number(spec("corrupt_byte_rate"));
  o->drop_byte_rate = p.number(spec("drop_byte_rate"));
  const std::string dir = p.choice(spec("fault_direction"));
  o->fault_direction = dir == "to_host"     ? FaultDirection::kToHost
                       : dir == "to_device" ? FaultDirection::kToDevice
                                            : FaultDirection::kBoth;
  o->disconnect_duration_s = p.number(spec("disconnect_duration"));
  o->stall_duration_s = p.number(spec("stall_duration"));
  o->world_frame = p.text(spec("world_frame"));
  o->base_frame = p.text(spec("base_frame"));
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
  readLinkAndWorld(p, o);
  readRobot(p, o->state_rate_hz, o->model, &o->robot);
  readDeviceAndFaults(p, o);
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

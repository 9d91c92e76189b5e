#include "walker_sim/ros/sim_options.h"

#include <ros/console.h>
#include <walker_ros_utils/param_checks.h>

#include "walker_sim/ros/registry_params.h"

#include "walker_sim/constants.h"

#include <cmath>
#include <string>
#include <vector>

namespace walker_sim {
using walker_ros_utils::ParamChecker;

long long SimNodeOptions::periodNs() const {
  const double period = mode == SimMode::kLockstep ? control_period_s : 1.0 / publish_rate_hz;
  return std::llround(period * 1e9);
}

const walker_ros_utils::ParamTable& simParams() {
  using walker_ros_utils::booleanParam;
  using walker_ros_utils::choiceParam;
  using walker_ros_utils::integerParam;
  using walker_ros_utils::numberParam;
  using walker_ros_utils::textParam;
  constexpr ParamChecker::Bound kOpen = ParamChecker::kOpen;
  static const SimNodeOptions d;  // the defaults (its strings outlive the table)
  // The registry's rows that are not in the URDF (slope_deg, heel_strike_velocity_factor, the hip
  // motor's rotor and gear, ...) come before auto_reset.
  static const walker_ros_utils::ParamTable table = withRegistryParams(
      {
          choiceParam("mode", "realtime", "realtime|lockstep",
                      "realtime: paced to the wall clock; lockstep: /clock, a state per command"),
          numberParam("publish_rate", d.publish_rate_hz, 1.0, 10000.0, "Hz",
                      "realtime: the state rate = the physics tick"),
          numberParam("control_period", d.control_period_s, 1e-5, 0.05, "s",
                      "lockstep: simulated time per state/command cycle"),
          numberParam("integration_step", d.integration_step_s, 1e-6, 0.005, "s",
                      "RK4 step (events located exactly inside it); divides the tick"),
          numberParam("command_timeout", d.command_timeout_s, 0.0, 10.0, "s",
                      "realtime: a command is held at most this long, then zero torque", kOpen),
          numberParam("max_hip_torque", d.max_hip_torque_nm, 0.0, 1000.0, "N m",
                      "commands beyond it are rejected (and counted)", kOpen),
          numberParam("hip_torque_limit", d.hip_torque_limit_nm, 0.0, 1000.0, "N m",
                      "the simulated motor saturates here (at most max_hip_torque)", kOpen),
          textParam(
              "command_source", "walker_control",
              "node names (space/comma-separated, resolved in the node's namespace) obeyed, no "
              "other publisher is connected; '': any"),
          numberParam("max_stamp_ahead", d.max_stamp_ahead_s, 0.0, 3600.0, "s",
                      "realtime: a command stamped further ahead is rejected (counted)", kOpen),
          numberParam("max_stamp_age", d.max_stamp_age_s, 0.0, 1e6, "s",
                      "realtime: a command stamped longer ago is rejected (counted)", kOpen),
          numberParam("lockstep_command_wait", d.lockstep_command_wait_s, 0.0, 600.0, "s",
                      "lockstep (wall time): no answer within this -> error and stop", kOpen),
          numberParam("startup_timeout", d.startup_timeout_s, 0.0, 3600.0, "s",
                      "lockstep (wall time): wait this long for the controller to connect", kOpen),
          integerParam("start_subscribers", d.start_subscribers, 0, 100,
                       "lockstep: /joint_states subscribers needed before the first state"),
          numberParam(
              "lockstep_resend", d.lockstep_resend_s, 0.0, 60.0, "s",
              "lockstep (wall time): send the state again after this long without an answer",
              kOpen),
          numberParam("busy_poll", d.busy_poll_s, 0.0, 0.01, "s",
                      "lockstep (wall time): poll for the answer this long before sleeping"),
          numberParam("max_speed", d.max_speed, 0.0, 1e6, "x real time (0: no limit)",
                      "lockstep: at most this many simulated seconds per wall second"),
          numberParam("initial_step_length", d.initial_step_length_m, 0.0, 1.0, "m",
                      "the start (paperInitialState), in the k = 6 gait's basin", kOpen),
          choiceParam("initial_stance", "inner", "inner|outer", "the leg that stands first"),
          booleanParam("auto_reset", d.auto_reset,
                       "after a fall, restart from the initial state by itself"),
          numberParam("auto_reset_delay", d.auto_reset_delay_s, 0.0, 60.0, "s",
                      "of simulated time after the fall"),
          numberParam("duration", d.duration_s, 0.0, 1e7, "s",
                      "of simulated time, then stop (0: run until shut down)"),
          booleanParam("shutdown_after_duration", d.shutdown_after_duration,
                       "end the node when duration is over"),
          booleanParam("shutdown_on_error", d.shutdown_on_error,
                       "lockstep: a command that never comes also ends the node"),
          booleanParam("start_paused", d.start_paused, "start paused (the ~pause service)"),
          booleanParam("wait_for_command", d.wait_for_command,
                       "realtime: hold the start pose until the first command arrives"),
          numberParam("tf_rate", d.tf_rate_hz, 0.0, 10000.0, "Hz (0: no /tf)",
                      "(sim time) of world -> base_link on /tf"),
          numberParam("marker_rate", d.marker_rate_hz, 0.0, 1000.0, "Hz (0: no markers)",
                      "(sim time) of walker/markers"),
          numberParam("clock_period", d.clock_period_s, 0.0, 1.0, "s (0: every control period)",
                      "lockstep: the /clock period"),
          numberParam("path_sample_period", d.path_sample_period_s, 1e-4, 1.0, "s",
                      "between points of the hip and swing-tip paths"),
          integerParam("path_points", d.path_points, 2, 100000, "points kept per path"),
          integerParam("footprints", d.footprints, 0, 10000, "footprints kept"),
          numberParam("reference_k", d.reference_gain_nm_per_rad, 0.0, 15.0, "N m/rad",
                      "the gain of the limit cycle that MODE_LIMIT_CYCLE resets to"),
          textParam("world_frame", d.world_frame.c_str(), "the fixed frame"),
          textParam("base_frame", d.base_frame.c_str(), "the walker's frame on /tf"),
          textParam("robot_description_param", d.robot_description_param.c_str(),
                    "the parameter holding the walker's URDF"),
      },
      "auto_reset");
  return table;
}

namespace {
const walker_ros_utils::ParamSpec& spec(const char* name) {
  return walker_ros_utils::findParam(simParams(), name);
}

// A space- or comma-separated list of node names; "" obeys any publisher.
std::vector<std::string> nodeNames(const std::string& list) {
  std::vector<std::string> names;
  std::string name;
  for (char c : list + " ") {
    if (c == ' ' || c == ',') {
      if (!name.empty()) names.push_back(name);
      name.clear();
    } else {
      name += c;
    }
  }
  return names;
}

void readPacingAndCommands(ParamChecker& p, SimNodeOptions* o) {
  const std::string mode = p.choice(spec("mode"));
  o->mode = mode == "lockstep" ? SimMode::kLockstep : SimMode::kRealtime;
  o->publish_rate_hz = p.number(spec("publish_rate"));
  o->control_period_s = p.number(spec("control_period"));
  o->integration_step_s = p.number(spec("integration_step"));
  o->command_timeout_s = p.number(spec("command_timeout"));
  o->max_hip_torque_nm = p.number(spec("max_hip_torque"));
  o->hip_torque_limit_nm = p.number(spec("hip_torque_limit"));
  o->command_sources = nodeNames(p.text(spec("command_source")));
  o->max_stamp_ahead_s = p.number(spec("max_stamp_ahead"));
  o->max_stamp_age_s = p.number(spec("max_stamp_age"));
  o->lockstep_command_wait_s = p.number(spec("lockstep_command_wait"));
  o->startup_timeout_s = p.number(spec("startup_timeout"));
  o->start_subscribers = p.integer(spec("start_subscribers"));
  o->lockstep_resend_s = p.number(spec("lockstep_resend"));
  o->busy_poll_s = p.number(spec("busy_poll"));
  o->max_speed = p.number(spec("max_speed"));
}

void readStartAndEnd(ParamChecker& p, SimNodeOptions* o) {
  o->initial_step_length_m = p.number(spec("initial_step_length"));
  const std::string stance = p.choice(spec("initial_stance"));
  o->initial_stance = stance == "outer" ? Leg::kOuter : Leg::kInner;
  o->model = readRegistryParams(p, simParams());
  o->auto_reset = p.boolean(spec("auto_reset"));
  o->auto_reset_delay_s = p.number(spec("auto_reset_delay"));
  o->duration_s = p.number(spec("duration"));
  o->shutdown_after_duration = p.boolean(spec("shutdown_after_duration"));
  o->shutdown_on_error = p.boolean(spec("shutdown_on_error"));
  o->start_paused = p.boolean(spec("start_paused"));
  o->wait_for_command = p.boolean(spec("wait_for_command"));
}

void readOutputs(ParamChecker& p, SimNodeOptions* o) {
  o->tf_rate_hz = p.number(spec("tf_rate"));
  o->marker_rate_hz = p.number(spec("marker_rate"));
  o->clock_period_s = p.number(spec("clock_period"));
  o->path_sample_period_s = p.number(spec("path_sample_period"));
  o->path_points = p.integer(spec("path_points"));
  o->footprints = p.integer(spec("footprints"));
  o->reference_gain_nm_per_rad = p.number(spec("reference_k"));
  o->world_frame = p.text(spec("world_frame"));
  o->base_frame = p.text(spec("base_frame"));
  o->robot_description_param = p.text(spec("robot_description_param"));
}

// What no single entry's range can say: the parameters against each other.
void checkTogether(ParamChecker& p, const SimNodeOptions& o) {
  if (!p.ok()) return;
  // The integration step must tile the tick, so every published state lies on the RK4 grid.
  const double tick = o.periodNs() * 1e-9;
  const double ratio = tick / o.integration_step_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1.0)
    p.fail("integration_step",
           "= " + std::to_string(o.integration_step_s) + " s must divide the " +
               (o.mode == SimMode::kLockstep ? "control_period" : "publish period") + " (" +
               std::to_string(tick) + " s) a whole number of times");
  if (o.mode == SimMode::kRealtime && o.command_timeout_s < tick)
    p.fail("command_timeout", "= " + std::to_string(o.command_timeout_s) +
                                  " s is shorter than one publish period (" + std::to_string(tick) +
                                  " s)");
  if (o.hip_torque_limit_nm > o.max_hip_torque_nm)
    p.fail("hip_torque_limit", "= " + std::to_string(o.hip_torque_limit_nm) +
                                   " N m must not exceed ~max_hip_torque (" +
                                   std::to_string(o.max_hip_torque_nm) + " N m)");
  if (o.world_frame.empty() || o.base_frame.empty() || o.world_frame == o.base_frame)
    p.fail("world_frame", "and ~base_frame must be two different, non-empty frame names");
}
}  // namespace

bool loadSimNodeOptions(const ros::NodeHandle& private_nh, SimNodeOptions* o, std::string* error) {
  ParamChecker p(private_nh);
  readPacingAndCommands(p, o);
  readStartAndEnd(p, o);
  readOutputs(p, o);
  checkTogether(p, *o);
  for (const auto& name : p.unknownParameters())
    ROS_WARN("walker_sim: unknown parameter %s (ignored; typo?)", name.c_str());
  *error = p.errorText();
  return p.ok();
}

void applyModelOptions(const SimNodeOptions& options, WalkerParameters* parameters) {
  applySettings(options.model, parameters);
}

}  // namespace walker_sim

#include "walker_sim/ros/sim_options.h"

#include <ros/console.h>
#include <walker_ros_utils/param_checks.h>

#include "walker_sim/ros/registry_params.h"

#include "walker_sim/constants.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

namespace walker_sim {
using walker_ros_utils::ParamChecker;

long long SimNodeOptions::periodNs() const {
  const double period = mode == SimMode::kLockstep ? control_period_s : 1.0 / publish_rate_hz;
  return std::llround(period * 1e9);
}

namespace {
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
}  // namespace

const walker_ros_utils::ParamTable& simParams() {
  using walker_ros_utils::booleanParam;
  using walker_ros_utils::choiceParam;
  using walker_ros_utils::integerParam;
  using walker_ros_utils::numberParam;
  using walker_ros_utils::textParam;
  constexpr ParamChecker::Bound kOpen = ParamChecker::kOpen;
  static const SimNodeOptions d;  // the defaults (its strings outlive the table)
  // Each row bound to its field of SimNodeOptions (loadSimNodeOptions reads them all by
  // readTable). The registry's rows that are not in the URDF (slope_deg,
  // heel_strike_velocity_factor, the hip motor's rotor and gear, ...) come before auto_reset, bound
  // to `model`.
  static const walker_ros_utils::ParamTable table = withRegistryParams(
      {
          choiceParam("mode", "realtime", "realtime|lockstep",
                      "realtime: paced to the wall clock; lockstep: /clock, a state per command")
              .to(&SimNodeOptions::mode,
                  {{"realtime", SimMode::kRealtime}, {"lockstep", SimMode::kLockstep}}),
          numberParam("publish_rate", d.publish_rate_hz, 1.0, 10000.0, "Hz",
                      "realtime: the state rate = the physics tick")
              .to(&SimNodeOptions::publish_rate_hz),
          numberParam("control_period", d.control_period_s, 1e-5, 0.05, "s",
                      "lockstep: simulated time per state/command cycle")
              .to(&SimNodeOptions::control_period_s),
          numberParam("integration_step", d.integration_step_s, 1e-6, 0.005, "s",
                      "RK4 step (events located exactly inside it); divides the tick")
              .to(&SimNodeOptions::integration_step_s),
          numberParam("command_timeout", d.command_timeout_s, 0.0, 10.0, "s",
                      "realtime: a command is held at most this long, then zero torque", kOpen)
              .to(&SimNodeOptions::command_timeout_s),
          numberParam("max_hip_torque", d.max_hip_torque_nm, 0.0, 1000.0, "N m",
                      "commands beyond it are rejected (and counted)", kOpen)
              .to(&SimNodeOptions::max_hip_torque_nm),
          numberParam("hip_torque_limit", d.hip_torque_limit_nm, 0.0, 1000.0, "N m",
                      "the simulated motor saturates here (at most max_hip_torque)", kOpen)
              .to(&SimNodeOptions::hip_torque_limit_nm),
          textParam(
              "command_source", "walker_control",
              "node names (space/comma-separated, resolved in the node's namespace) obeyed, no "
              "other publisher is connected; '': any")
              .set<SimNodeOptions>([](const std::string& list, SimNodeOptions* o) {
                o->command_sources = nodeNames(list);
              }),
          numberParam("max_stamp_ahead", d.max_stamp_ahead_s, 0.0, 3600.0, "s",
                      "realtime: a command stamped further ahead is rejected (counted)", kOpen)
              .to(&SimNodeOptions::max_stamp_ahead_s),
          numberParam("max_stamp_age", d.max_stamp_age_s, 0.0, 1e6, "s",
                      "realtime: a command stamped longer ago is rejected (counted)", kOpen)
              .to(&SimNodeOptions::max_stamp_age_s),
          numberParam("lockstep_command_wait", d.lockstep_command_wait_s, 0.0, 600.0, "s",
                      "lockstep (wall time): no answer within this -> error and stop", kOpen)
              .to(&SimNodeOptions::lockstep_command_wait_s),
          numberParam("startup_timeout", d.startup_timeout_s, 0.0, 3600.0, "s",
                      "lockstep (wall time): wait this long for the controller to connect", kOpen)
              .to(&SimNodeOptions::startup_timeout_s),
          integerParam("start_subscribers", d.start_subscribers, 0, 100,
                       "lockstep: /joint_states subscribers needed before the first state")
              .to(&SimNodeOptions::start_subscribers),
          numberParam(
              "lockstep_resend", d.lockstep_resend_s, 0.0, 60.0, "s",
              "lockstep (wall time): send the state again after this long without an answer", kOpen)
              .to(&SimNodeOptions::lockstep_resend_s),
          numberParam("busy_poll", d.busy_poll_s, 0.0, 0.01, "s",
                      "lockstep (wall time): poll for the answer this long before sleeping")
              .to(&SimNodeOptions::busy_poll_s),
          numberParam("max_speed", d.max_speed, 0.0, 1e6, "x real time (0: no limit)",
                      "lockstep: at most this many simulated seconds per wall second")
              .to(&SimNodeOptions::max_speed),
          numberParam("initial_step_length", d.initial_step_length_m, 0.0, 1.0, "m",
                      "the start (paperInitialState), in the k = 6 gait's basin", kOpen)
              .to(&SimNodeOptions::initial_step_length_m),
          choiceParam("initial_stance", "inner", "inner|outer", "the leg that stands first")
              .to(&SimNodeOptions::initial_stance,
                  {{"inner", Leg::kInner}, {"outer", Leg::kOuter}}),
          booleanParam("auto_reset", d.auto_reset,
                       "after a fall, restart from the initial state by itself")
              .to(&SimNodeOptions::auto_reset),
          numberParam("auto_reset_delay", d.auto_reset_delay_s, 0.0, 60.0, "s",
                      "of simulated time after the fall")
              .to(&SimNodeOptions::auto_reset_delay_s),
          numberParam("duration", d.duration_s, 0.0, 1e7, "s",
                      "of simulated time, then stop (0: run until shut down)")
              .to(&SimNodeOptions::duration_s),
          booleanParam("shutdown_after_duration", d.shutdown_after_duration,
                       "end the node when duration is over")
              .to(&SimNodeOptions::shutdown_after_duration),
          booleanParam("shutdown_on_error", d.shutdown_on_error,
                       "lockstep: a command that never comes also ends the node")
              .to(&SimNodeOptions::shutdown_on_error),
          booleanParam("start_paused", d.start_paused, "start paused (the ~pause service)")
              .to(&SimNodeOptions::start_paused),
          booleanParam("wait_for_command", d.wait_for_command,
                       "realtime: hold the start pose until the first command arrives")
              .to(&SimNodeOptions::wait_for_command),
          numberParam("tf_rate", d.tf_rate_hz, 0.0, 10000.0, "Hz (0: no /tf)",
                      "(sim time) of odom_frame -> base_frame on /tf")
              .to(&SimNodeOptions::tf_rate_hz),
          numberParam("marker_rate", d.marker_rate_hz, 0.0, 1000.0, "Hz (0: no markers)",
                      "(sim time) of walker/markers")
              .to(&SimNodeOptions::marker_rate_hz),
          numberParam("clock_period", d.clock_period_s, 0.0, 1.0, "s (0: every control period)",
                      "lockstep: the /clock period")
              .to(&SimNodeOptions::clock_period_s),
          numberParam("path_sample_period", d.path_sample_period_s, 1e-4, 1.0, "s",
                      "between points of the hip and swing-tip paths")
              .to(&SimNodeOptions::path_sample_period_s),
          integerParam("path_points", d.path_points, 2, 100000, "points kept per path")
              .to(&SimNodeOptions::path_points),
          integerParam("footprints", d.footprints, 0, 10000, "footprints kept")
              .to(&SimNodeOptions::footprints),
          numberParam("reference_k", d.reference_gain_nm_per_rad, 0.0, 15.0, "N m/rad",
                      "the gain of the limit cycle that MODE_LIMIT_CYCLE resets to")
              .to(&SimNodeOptions::reference_gain_nm_per_rad),
          textParam("world_frame", d.world_frame.c_str(),
                    "the fixed frame (of walker/state, walker/gait_event; world_frame -> "
                    "odom_frame on /tf, static identity)")
              .to(&SimNodeOptions::world_frame),
          textParam("odom_frame", d.odom_frame.c_str(),
                    "REP 105's odom, as on the robot: the parent of base_frame on /tf (the ground "
                    "truth) and the frame of walker/markers")
              .to(&SimNodeOptions::odom_frame),
          textParam("base_frame", d.base_frame.c_str(), "the walker's frame on /tf")
              .to(&SimNodeOptions::base_frame),
          textParam("robot_description_param", d.robot_description_param.c_str(),
                    "the parameter holding the walker's URDF")
              .to(&SimNodeOptions::robot_description_param),
      },
      "auto_reset", &SimNodeOptions::model);
  return table;
}

// None: every row is bound (command_source, a list of node names, by a setter that splits it).
const std::set<std::string>& simSpecialParams() {
  static const std::set<std::string> none;
  return none;
}

namespace {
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
  if (o.world_frame.empty() || o.odom_frame.empty() || o.base_frame.empty() ||
      o.world_frame == o.base_frame || o.world_frame == o.odom_frame ||
      o.odom_frame == o.base_frame)
    p.fail("world_frame",
           ", ~odom_frame and ~base_frame must be three different, non-empty frame "
           "names");
}
}  // namespace

bool loadSimNodeOptions(const ros::NodeHandle& private_nh, SimNodeOptions* o, std::string* error) {
  ParamChecker p(private_nh);
  walker_ros_utils::readTable(p, simParams(), o);
  // After the table: its checks need the whole of it, and run only when every row was good.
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

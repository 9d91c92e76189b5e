#include "walker_sim/ros/sim_options.h"

#include <ros/console.h>
#include <walker_control/ros/param_checks.h>

#include <cmath>

namespace walker_sim {
using walker_control::ParamChecker;

long long SimNodeOptions::periodNs() const {
  const double period = mode == SimMode::kLockstep ? control_period_s : 1.0 / publish_rate_hz;
  return std::llround(period * 1e9);
}

bool loadSimNodeOptions(const ros::NodeHandle& private_nh, SimNodeOptions* o, std::string* error) {
  ParamChecker p(private_nh);
  const std::string mode = p.choice("mode", "realtime", {"realtime", "lockstep"});
  o->mode = mode == "lockstep" ? SimMode::kLockstep : SimMode::kRealtime;
  o->publish_rate_hz = p.number("publish_rate", 1000.0, 1.0, 10000.0, "Hz");
  o->control_period_s = p.number("control_period", 0.001, 1e-5, 0.05, "s");
  o->integration_step_s = p.number("integration_step", 0.00025, 1e-6, 0.005, "s");
  o->command_timeout_s = p.number("command_timeout", 0.02, 0.0, 10.0, "s", ParamChecker::kOpen);
  o->max_hip_torque_nm = p.number("max_hip_torque", 50.0, 0.0, 1000.0, "N m", ParamChecker::kOpen);
  o->hip_torque_limit_nm =
      p.number("hip_torque_limit", 20.0, 0.0, 1000.0, "N m", ParamChecker::kOpen);
  {
    // A space- or comma-separated list of node names; "" obeys any publisher.
    const std::string sources = p.text("command_source", "walker_control");
    o->command_sources.clear();
    std::string name;
    for (char c : sources + " ") {
      if (c == ' ' || c == ',') {
        if (!name.empty()) o->command_sources.push_back(name);
        name.clear();
      } else {
        name += c;
      }
    }
  }
  o->max_stamp_ahead_s = p.number("max_stamp_ahead", 1.0, 0.0, 3600.0, "s", ParamChecker::kOpen);
  o->max_stamp_age_s = p.number("max_stamp_age", 10.0, 0.0, 1e6, "s", ParamChecker::kOpen);
  o->lockstep_command_wait_s =
      p.number("lockstep_command_wait", 5.0, 0.0, 600.0, "s", ParamChecker::kOpen);
  o->startup_timeout_s = p.number("startup_timeout", 30.0, 0.0, 3600.0, "s", ParamChecker::kOpen);
  o->start_subscribers = p.integer("start_subscribers", 1, 0, 100);
  o->lockstep_resend_s = p.number("lockstep_resend", 0.25, 0.0, 60.0, "s", ParamChecker::kOpen);
  o->busy_poll_s = p.number("busy_poll", 0.0, 0.0, 0.01, "s");
  o->max_speed = p.number("max_speed", 0.0, 0.0, 1e6, "x real time (0: no limit)");
  o->initial_step_length_m =
      p.number("initial_step_length", 0.22, 0.0, 1.0, "m", ParamChecker::kOpen);
  const std::string stance = p.choice("initial_stance", "inner", {"inner", "outer"});
  o->initial_stance = stance == "outer" ? Leg::kOuter : Leg::kInner;
  o->slope_deg = p.number("slope_deg", 0.0, -10.0, 10.0, "deg");
  o->heel_strike_velocity_factor =
      p.number("heel_strike_velocity_factor", 1.0, 0.0, 1.0, "", ParamChecker::kOpen);
  o->auto_reset = p.boolean("auto_reset", false);
  o->auto_reset_delay_s = p.number("auto_reset_delay", 1.0, 0.0, 60.0, "s");
  o->duration_s = p.number("duration", 0.0, 0.0, 1e7, "s");
  o->shutdown_after_duration = p.boolean("shutdown_after_duration", true);
  o->shutdown_on_error = p.boolean("shutdown_on_error", true);
  o->start_paused = p.boolean("start_paused", false);
  o->wait_for_command = p.boolean("wait_for_command", true);
  o->tf_rate_hz = p.number("tf_rate", 100.0, 0.0, 10000.0, "Hz (0: no /tf)");
  o->marker_rate_hz = p.number("marker_rate", 10.0, 0.0, 1000.0, "Hz (0: no markers)");
  o->clock_period_s = p.number("clock_period", 0.0, 0.0, 1.0, "s (0: every control period)");
  o->path_sample_period_s = p.number("path_sample_period", 0.02, 1e-4, 1.0, "s");
  o->path_points = p.integer("path_points", 1000, 2, 100000);
  o->footprints = p.integer("footprints", 100, 0, 10000);
  o->reference_gain_nm_per_rad = p.number("reference_k", 6.0, 0.0, 15.0, "N m/rad");
  o->world_frame = p.text("world_frame", "world");
  o->base_frame = p.text("base_frame", "base_link");
  o->robot_description_param = p.text("robot_description_param", "robot_description");

  if (p.ok()) {
    // The integration step must tile the tick, so every published state lies on the RK4 grid.
    const double tick = o->periodNs() * 1e-9;
    const double ratio = tick / o->integration_step_s;
    if (std::abs(ratio - std::round(ratio)) > 1e-6 || std::round(ratio) < 1.0)
      p.fail("integration_step",
             "= " + std::to_string(o->integration_step_s) + " s must divide the " +
                 (o->mode == SimMode::kLockstep ? "control_period" : "publish period") + " (" +
                 std::to_string(tick) + " s) a whole number of times");
    if (o->mode == SimMode::kRealtime && o->command_timeout_s < tick)
      p.fail("command_timeout", "= " + std::to_string(o->command_timeout_s) +
                                    " s is shorter than one publish period (" +
                                    std::to_string(tick) + " s)");
    if (o->hip_torque_limit_nm > o->max_hip_torque_nm)
      p.fail("hip_torque_limit", "= " + std::to_string(o->hip_torque_limit_nm) +
                                     " N m must not exceed ~max_hip_torque (" +
                                     std::to_string(o->max_hip_torque_nm) + " N m)");
    if (o->world_frame.empty() || o->base_frame.empty() || o->world_frame == o->base_frame)
      p.fail("world_frame", "and ~base_frame must be two different, non-empty frame names");
  }
  for (const auto& name : p.unknownParameters())
    ROS_WARN("walker_sim: unknown parameter %s (ignored; typo?)", name.c_str());
  *error = p.errorText();
  return p.ok();
}

}  // namespace walker_sim

// walker_emulator's parameters (private namespace): the one table the node reads and checks them
// from (walker_ros_utils::readTable, each row into its field of EmulatorOptions), its README's
// table (walker_ros_utils::markdownTable) and what test_param_tables checks config/emulator.yaml
// against. The robot's and the device's defaults are those of EmulatedRobotOptions and
// DeviceConfig.
#pragma once

#include <walker_ros_utils/param_table.h>

#include <limits>
#include <set>
#include <string>

#include "emulator_options.h"
#include "walker_emulator/device_logic.h"
#include "walker_emulator/emulated_robot.h"
#include "walker_sim/ros/registry_params.h"

namespace walker_emulator {
inline const walker_ros_utils::ParamTable& emulatorParams() {
  using namespace walker_ros_utils;  // NOLINT: the table's helpers
  constexpr ParamBound kOpen = ParamBound::kOpen;
  constexpr int kIntMin = std::numeric_limits<int>::min();
  constexpr int kIntMax = std::numeric_limits<int>::max();
  using O = EmulatorOptions;
  const EmulatedRobotOptions r;
  const DeviceConfig d;
  // The registry's rows that are not in the URDF (walker_sim/model_registry.h: slope_deg,
  // heel_strike_velocity_factor, gear_ratio, rotor_inertia, ...) come before auto_reset.
  static const ParamTable table = walker_sim::withRegistryParams(
      {
          textParam("link", "",
                    "a symlink to the pseudo-terminal's slave (the driver's port); '': none")
              .to(&O::link),
          textParam("port", "", "an output: the slave's path, set at each opening (not read)"),
          numberParam("state_rate", 1000.0, 100.0, 5000.0, "Hz",
                      "State frames and the physics' real-time tick")
              .to(&O::state_rate_hz),
          numberParam("ground_truth_rate", 1000.0, 1.0, 5000.0, "Hz",
                      "~ground_truth (walker_msgs/WalkerState); its default is state_rate"),
          numberParam("tf_rate", 50.0, 0.0, 1000.0, "Hz",
                      "world -> base_link (ground truth, for rviz); 0: none")
              .to(&O::tf_rate_hz),
          textParam("urdf_file", "", "the robot to emulate as a file; '': robot_description_param")
              .to(&O::urdf_file),
          textParam("robot_description_param", "robot_description",
                    "the parameter holding the URDF of the robot to emulate")
              .to(&O::robot_description_param),
          booleanParam("auto_reset", false, "after a fall, start again by itself")
              .to(&O::auto_reset),
          numberParam("auto_reset_delay", 2.0, 0.0, 60.0, "s", "auto_reset: after this long")
              .to(&O::auto_reset_delay_s),
          numberParam("reset_duration", 0.5, 0.0, 10.0, "s",
                      "~reset and auto_reset carry the walker back to its start this long (the "
                      "encoders move, as when a person puts it back); 0: they jump (a count jump)")
              .to(&O::reset_duration_s),
          booleanParam("hold_until_enabled", true,
                       "hold the start pose until enabled and commanded, then let go")
              .to(&O::hold_until_enabled),
          numberParam("integration_step", r.integration_step_s, 1e-5, 0.005, "s",
                      "RK4 step (events located exactly inside it); divides 1/state_rate")
              .to<O>([](auto& o) -> auto& { return o.robot.integration_step_s; }),
          numberParam("initial_step_length", r.initial_step_length_m, 0.02, 0.6, "m",
                      "paperInitialState (in the gait's basin)")
              .to<O>([](auto& o) -> auto& { return o.robot.initial_step_length_m; }),
          choiceParam("initial_stance", "inner", "inner|outer", "the leg that stands first")
              .to<O>([](auto& o) -> auto& { return o.robot.initial_stance; },
                     {{"inner", walker_sim::Leg::kInner}, {"outer", walker_sim::Leg::kOuter}}),
          numberParam("initial_omega_ratio", r.initial_omega_ratio, 0.0, 30.0, "1/s",
                      "theta1' / theta0 of the start")
              .to<O>([](auto& o) -> auto& { return o.robot.initial_omega_ratio; }),
          numberParam("motor_counts_per_rev", r.motor_counts_per_rev, 1.0, 1e9, "counts/rev",
                      "motor encoder, x4 quadrature")
              .to<O>([](auto& o) -> auto& { return o.robot.motor_counts_per_rev; }),
          numberParam("knee_counts_per_rev", r.knee_counts_per_rev, 1.0, 1e9, "counts/rev",
                      "knee encoders, x4 quadrature")
              .to<O>([](auto& o) -> auto& { return o.robot.knee_counts_per_rev; }),
          integerParam("hip_counts_at_pose", r.counts_at_pose[0], kIntMin, kIntMax,
                       "the count read in the calibration pose (0: powered up in it)")
              .to<O>([](auto& o) -> auto& { return o.robot.counts_at_pose[0]; }),
          integerParam("inner_knee_counts_at_pose", r.counts_at_pose[1], kIntMin, kIntMax,
                       "the same, inner knee")
              .to<O>([](auto& o) -> auto& { return o.robot.counts_at_pose[1]; }),
          integerParam("outer_knee_counts_at_pose", r.counts_at_pose[2], kIntMin, kIntMax,
                       "the same, outer knee")
              .to<O>([](auto& o) -> auto& { return o.robot.counts_at_pose[2]; }),
          numberParam("torque_constant", r.torque_constant_nm_per_a, 0.0, 100.0, "N m/A",
                      "at the motor", kOpen)
              .to<O>([](auto& o) -> auto& { return o.robot.torque_constant_nm_per_a; }),
          numberParam("motor_peak_torque", r.motor_peak_torque_nm, 0.0, 1000.0, "N m at the motor",
                      "the motor's peak (a 100 W AC servo)", kOpen)
              .to<O>([](auto& o) -> auto& { return o.robot.motor_peak_torque_nm; }),
          numberParam("encoder_noise", r.encoder_noise_counts, 0.0, 100.0, "counts (std dev)",
                      "added before quantisation")
              .to<O>([](auto& o) -> auto& { return o.robot.encoder_noise_counts; }),
          numberParam("current_noise", r.current_noise_ma, 0.0, 1000.0, "mA (std dev)",
                      "of the measured current")
              .to<O>([](auto& o) -> auto& { return o.robot.current_noise_ma; }),
          integerParam("seed", static_cast<int>(r.seed), 0, kIntMax, "of the noise and the faults")
              .to<O>([](auto& o) -> auto& { return o.robot.seed; }),
          integerParam("current_limit", d.current_limit_ma, 1, 32767,
                       "mA: the amplifier's peak current (the device clamps to it)")
              .to<O>([](auto& o) -> auto& { return o.device.current_limit_ma; }),
          numberParam("watchdog_timeout", d.watchdog_timeout_us * 1e-6, 0.001, 1.0, "s",
                      "no host frame while enabled -> zero current, command_timeout fault")
              .to<O>(
                  [](auto& o) -> auto& { return o.device.watchdog_timeout_us; }, 1e6),
          numberParam("state_latency", 0.0, 0.0, 0.5, "s", "device -> host delay of every byte")
              .to(&O::state_latency_s),
          numberParam("command_latency", 0.0, 0.0, 0.5, "s", "host -> device delay of every byte")
              .to(&O::command_latency_s),
          numberParam("corrupt_byte_rate", 0.0, 0.0, 0.5, "per byte", "a byte replaced by another")
              .to(&O::corrupt_byte_rate),
          numberParam("drop_byte_rate", 0.0, 0.0, 0.5, "per byte", "a byte lost")
              .to(&O::drop_byte_rate),
          choiceParam("fault_direction", "both", "both|to_host|to_device",
                      "where the two rates apply")
              .to(&O::fault_direction, {{"both", FaultDirection::kBoth},
                                        {"to_host", FaultDirection::kToHost},
                                        {"to_device", FaultDirection::kToDevice}}),
          numberParam("disconnect_duration", 1.0, 0.0, 600.0, "s",
                      "~disconnect closes the pseudo-terminal this long")
              .to(&O::disconnect_duration_s),
          numberParam("stall_duration", 0.5, 0.0, 600.0, "s", "~stall silences the link this long")
              .to(&O::stall_duration_s),
          textParam("world_frame", "world", "the frame of the ground truth and of /tf")
              .to(&O::world_frame),
          textParam("base_frame", "base_link", "the child frame of /tf").to(&O::base_frame),
      },
      "auto_reset", &O::model);
  return table;
}

// The rows of emulatorParams() that loadEmulatorOptions reads itself, not bound to a field:
// `port` (an output, not read) and `ground_truth_rate` (its default is state_rate's value).
inline const std::set<std::string>& emulatorSpecialParams() {
  static const std::set<std::string> special{"port", "ground_truth_rate"};
  return special;
}

}  // namespace walker_emulator

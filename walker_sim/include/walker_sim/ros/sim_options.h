// The simulation node's options: every private parameter of walker_sim, read once at start and
// checked (walker_ros_utils::ParamChecker); a bad one stops the node with its resolved name and
// the allowed range. Names, defaults and ranges: simParams(); config/sim.yaml holds the same
// values.
#pragma once

#include <ros/node_handle.h>
#include <walker_ros_utils/param_table.h>

#include <set>
#include <string>
#include <vector>

#include "walker_sim/model_registry.h"
#include "walker_sim/parameters.h"

namespace walker_sim {
enum class SimMode {
  kRealtime,  // physics paced to the wall clock, state at publish_rate, commands held
  kLockstep,  // /clock; state after each control period, then wait for its command
};

struct SimNodeOptions {
  SimMode mode = SimMode::kRealtime;
  double publish_rate_hz = 1000.0;      // realtime: state rate and physics tick
  double control_period_s = 0.001;      // lockstep: simulated time per state/command cycle
  double integration_step_s = 0.00025;  // RK4 step (events located exactly inside it)
  double command_timeout_s = 0.02;      // realtime: a command is held at most this long
  double max_hip_torque_nm = 50.0;      // commands beyond this are rejected
  double hip_torque_limit_nm = 20.0;    // the simulated motor's saturation (the plant's own)
  // The caller ids whose commands are obeyed (names resolved in the node's namespace; a
  // nodelet in a manager also obeys the manager's intra-process messages); empty: any.
  std::vector<std::string> command_sources{"walker_control"};
  double max_stamp_ahead_s = 1.0;        // realtime: a command stamped further ahead is rejected
  double max_stamp_age_s = 10.0;         // realtime: a command stamped longer ago is rejected
  double lockstep_command_wait_s = 5.0;  // lockstep: wall time to wait for one command
  double startup_timeout_s = 30.0;       // lockstep: wall time to wait for the controller
  int start_subscribers = 1;             // lockstep: /joint_states subscribers needed to start
  double lockstep_resend_s = 0.25;       // lockstep: resend the state after this long (wall)
  double busy_poll_s = 0.0;              // lockstep: poll for the answer this long before sleeping
  double max_speed = 0.0;  // lockstep: at most this many sim seconds per wall second (0: no limit)
  double initial_step_length_m = 0.22;
  Leg initial_stance = Leg::kInner;
  // The registry's rows that are not in the URDF (model_registry.h: the slope, the heel-strike
  // factor, the hip motor's rotor and gear, ...), as read; empty: the URDF's walker unchanged.
  std::vector<ParameterSetting> model;
  bool auto_reset = false;
  double auto_reset_delay_s = 1.0;  // sim time after a fall
  double duration_s = 0.0;          // sim time; 0 = run until shut down
  bool shutdown_after_duration = true;
  bool shutdown_on_error = true;  // lockstep: a command that never comes ends the node
  bool start_paused = false;
  bool wait_for_command = true;  // realtime: hold the start pose until a first command
  double tf_rate_hz = 100.0;
  double marker_rate_hz = 10.0;
  double clock_period_s = 0.0;         // lockstep /clock period; 0 = every control period
  double path_sample_period_s = 0.02;  // sim time between path points
  int path_points = 1000;
  int footprints = 100;
  double reference_gain_nm_per_rad = 6.0;  // MODE_LIMIT_CYCLE resets: the law's k
  std::string world_frame = "world";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string robot_description_param = "robot_description";

  // The tick of the loop in nanoseconds: 1/publish_rate (realtime) or control_period (lockstep).
  long long periodNs() const;
};

// The node's parameters (name, default: SimNodeOptions' own, range, unit, what it does, the field
// of SimNodeOptions it goes to): the table loadSimNodeOptions reads and checks them from
// (walker_ros_utils::readTable); config/sim.yaml holds the same values.
const walker_ros_utils::ParamTable& simParams();
// The rows of simParams() that loadSimNodeOptions reads itself, not bound to a field (the table
// test holds every other row bound): none.
const std::set<std::string>& simSpecialParams();

// Reads and checks the private parameters of nh; false and one line per bad parameter in
// *error.
bool loadSimNodeOptions(const ros::NodeHandle& private_nh, SimNodeOptions* options,
                        std::string* error);

// What the options set in the walker of the URDF: the registry's rows of `model` (the floor, the
// heel-strike factor, the hip rotor at the motor and its gear, ...).
void applyModelOptions(const SimNodeOptions& options, WalkerParameters* parameters);

}  // namespace walker_sim

# walker_sim defaults (walker_sim.launch loads this file into the node's private namespace, then
# applies its arguments). Every parameter is checked at start: a value out of its range stops the
# node with the parameter's full name and the allowed range.
mode: realtime               # realtime | lockstep
publish_rate: 1000.0         # Hz, [1, 10000]: realtime state rate = physics tick
control_period: 0.001        # s, [1e-5, 0.05]: lockstep simulated time per state/command cycle
integration_step: 0.00025    # s, RK4 step; must divide the tick (events are located exactly inside it)
command_timeout: 0.02        # s, (0, 10]: realtime: a command is held at most this long, then zero torque
max_hip_torque: 50.0         # N m: commands beyond it are rejected (and counted)
hip_torque_limit: 20.0       # N m, (0, max_hip_torque]: the simulated motor saturates here (the plant's own limit)
command_source: walker_control  # node names (space/comma-separated, resolved in the node's namespace) obeyed, no other connected; "": any
max_stamp_ahead: 1.0         # s: realtime: a command stamped further ahead of the clock is rejected (counted)
max_stamp_age: 10.0          # s: realtime: a command stamped longer ago is rejected (counted)
wait_for_command: true       # realtime: hold the start pose until the first command arrives
lockstep_command_wait: 5.0   # s (wall): lockstep: no answer within this -> error and stop
lockstep_resend: 0.25        # s (wall): lockstep: send the state again after this long without an answer
busy_poll: 0.0               # s (wall), [0, 0.01]: lockstep: poll for the answer this long before sleeping
max_speed: 0.0               # lockstep: at most this many simulated seconds per wall second (0: no limit)
startup_timeout: 30.0        # s (wall): lockstep: wait this long for the controller to connect
start_subscribers: 1         # lockstep: /joint_states subscribers needed before the first state
initial_step_length: 0.22    # m: the start (paperInitialState), in the k = 6 gait's basin
initial_stance: inner        # inner | outer: the leg that stands first
slope_deg: 0.0               # deg, [-15, 15]: > 0 descends in the walking direction
heel_strike_velocity_factor: 1.0  # [1e-6, 1]: Section 5.3's 0.94 on the robot
rotor_inertia: 0.0           # kg m^2 at the motor, [0, 0.1]: the hip sees 10^2 times it
hip_friction_rate_scale: 0.01  # rad/s, [1e-6, 100]: the hip friction's tanh scale
auto_reset: false            # after a fall, restart from the initial state by itself
auto_reset_delay: 1.0        # s of simulated time after the fall
duration: 0.0                # s of simulated time, then stop (0: run until shut down)
shutdown_after_duration: true
shutdown_on_error: true      # lockstep: a command that never comes also ends the node
start_paused: false
tf_rate: 100.0               # Hz (sim time) of world -> base_link on /tf; 0: none
marker_rate: 10.0            # Hz (sim time) of walker/markers; 0: none
clock_period: 0.0            # s: lockstep /clock period; 0: every control period
path_sample_period: 0.02     # s between points of the hip and swing-tip paths
path_points: 1000            # points kept per path
footprints: 100              # footprints kept
reference_k: 6.0             # N m/rad: the gain of the limit cycle that MODE_LIMIT_CYCLE resets to
world_frame: world           # walker/state, walker/gait_event; world -> odom on /tf (static, identity)
odom_frame: odom             # REP 105: odom -> base_link on /tf (the ground truth), walker/markers
base_frame: base_link
robot_description_param: robot_description

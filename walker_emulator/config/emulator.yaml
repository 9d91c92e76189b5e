# walker_emulator defaults (walker_emulator/launch/emulator.launch loads this file into the node's
# private namespace, then applies its arguments). Every parameter is checked at start.
state_rate: 1000.0          # Hz, [100, 5000]: State frames and the physics' real-time tick
integration_step: 0.00025   # s: RK4 step (events located exactly inside it); divides 1/state_rate
ground_truth_rate: 200.0    # Hz: ~ground_truth (walker_msgs/WalkerState); up to state_rate
tf_rate: 50.0               # Hz: world -> base_link (ground truth, for rviz); 0: none
robot_description_param: robot_description  # the robot to emulate (or urdf_file: a path)
urdf_file: ""
slope_deg: 0.0              # deg, [-15, 15]: > 0 descends in the walking direction
heel_strike_velocity_factor: 1.0  # [1e-6, 1]: Section 5.3's 0.94 for the robot on its floor
initial_step_length: 0.22   # m: paperInitialState (in the gait's basin)
initial_stance: inner       # inner | outer
initial_omega_ratio: 7.53   # 1/s: theta1' / theta0 of the start
hold_until_enabled: true    # hold the start pose until enabled and commanded, then let go
auto_reset: false           # after a fall, start again by itself (after auto_reset_delay)
auto_reset_delay: 2.0       # s
reset_duration: 0.5         # s: ~reset and auto_reset carry the walker back this long (0: the encoders jump)

# The device (firmware) and the drive train
current_limit: 3000         # mA: the amplifier's peak current (the device clamps to it)
watchdog_timeout: 0.020     # s: no host frame while enabled -> zero current, command_timeout fault
torque_constant: 0.30       # N m/A at the motor
motor_peak_torque: 0.95     # N m at the motor (a 100 W AC servo)
gear_ratio: 10.0            # motor turns per hip turn: the encoders', the torque's and the model's
rotor_inertia: 0.0          # kg m^2 at the motor, [0, 0.1]: the model's hip sees gear_ratio^2 times it
hip_friction_rate_scale: 0.01  # rad/s, [1e-6, 100]: the tanh scale of the URDF's hip friction
motor_counts_per_rev: 10000
knee_counts_per_rev: 4000
# The counts the encoders read in the calibration pose (hip 0, knees on their stoppers): 0 = the
# robot was powered up in that pose, which the driver's default calibration assumes.
hip_counts_at_pose: 0
inner_knee_counts_at_pose: 0
outer_knee_counts_at_pose: 0

# Noise, latency and fault injection
encoder_noise: 0.0          # counts (std dev) added before quantisation
current_noise: 5.0          # mA (std dev) of the measured current
state_latency: 0.0          # s: device -> host delay of every byte
command_latency: 0.0        # s: host -> device delay of every byte
corrupt_byte_rate: 0.0      # per byte, [0, 0.5]: a byte replaced by another
drop_byte_rate: 0.0         # per byte, [0, 0.5]: a byte lost
fault_direction: both       # both | to_host | to_device: where the two rates apply
disconnect_duration: 1.0    # s: ~disconnect closes the pseudo-terminal this long
stall_duration: 0.5         # s: ~stall silences the link this long
seed: 1

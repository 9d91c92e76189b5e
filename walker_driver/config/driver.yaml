# walker_driver defaults (walker_driver/launch/driver.launch loads this file into the node's
# private namespace, then applies its arguments). Every parameter is checked at start: a value
# out of its range stops the node with the parameter's full name and the allowed range.
port: /dev/ttyUSB0       # the serial device (or a symlink to it, e.g. the emulator's ~link)
baud: 921600             # 8N1; one of the termios rates, 9600 .. 4000000 (protocol.md 1)
reconnect_period: 0.5    # s, [0.01, 60]: how often a closed or lost port is tried again

# Safety (DriverCore; the named constants of driver_core.h)
command_timeout: 0.020   # s, (0.002, 1]: a command is applied at most this long; then zero torque
device_timeout: 0.020    # s, [0.002, 1]: no State frame for this long -> disconnected, zero torque
heartbeat_period: 0.005  # s, (0, 0.010]: the longest the driver stays silent (device watchdog: 20 ms)
ack_timeout: 0.050       # s, [0.005, 1]: Enable/Disable re-sent without an Ack (protocol.md 7)
request_attempts: 10     # [1, 100]: Enable frames before the enable service gives up
max_torque: 9.0          # N m at the hip, (0, reject_torque]: commands are saturated here
max_torque_rate: 500.0   # N m/s, (0, 1e6]: the torque sent changes at most this fast
reject_torque: 50.0      # N m, (0, 1000]: a command beyond it is treated as garbage: zero, counted
auto_enable: false       # enable by itself when a controller publishes (never after a fault
                         # other than the watchdog's, an e-stop or ~disable: then only ~enable)

# Plausibility: every State frame, before the torque path. A count jump, an angle or a rate the
# joint cannot have (the URDF's limits, robot_description_param) or a motor current beyond the
# amplifier's is a fault: torque zero in that sample, Disable sent, until ~enable with plausible readings.
joint_angle_margin: 0.1     # rad, [0, 0.5]: beyond the URDF's joint ranges (and a change between two
                            # frames beyond the velocity limit's travel by more than this): a fault
joint_velocity_factor: 1.5  # [1, 10] x the URDF's velocity limits: a faster joint rate is a fault
max_motor_current: 3300     # mA, [1, 32767]: a measured or applied current beyond it is a fault

# Commands (walker/hip_torque)
command_source: walker_control  # the only publisher obeyed (its node name, resolved in the
                         # driver's namespace; or a list of names); others are rejected and
                         # counted. '' obeys every publisher: unsafe (any rostopic pub drives the hip)
max_command_stamp_age: 1.0    # s, (0, 3600]: a command stamped longer ago is rejected (counted, not applied)
max_command_stamp_ahead: 0.1  # s, [0, 3600]: a command stamped further ahead is rejected (the same)

# Units (protocol.md 8)
gear_ratio: 10.0             # motor turns per hip turn
motor_counts_per_rev: 10000  # x4 quadrature counts per motor turn (2500-line encoder)
knee_counts_per_rev: 4000    # x4 quadrature counts per knee turn (1000-pulse encoder)
torque_constant: 0.30        # N m/A at the motor shaft (the motor's datasheet)
hip_sign: 1                  # 1 or -1: counting direction of each encoder, and of the current
inner_knee_sign: 1
outer_knee_sign: 1
current_sign: 1
velocity_cutoff: 50.0        # Hz: first-order filter on the velocity difference quotient

# Calibration: the counts read in the calibration pose (hip 0, knees on their stoppers); the
# calibrate service measures them and stores them here. The pose's knee angles default to the
# URDF's knee lower limits (calibration/inner_knee_rad, calibration/outer_knee_rad override).
calibration:
  hip_counts: 0
  inner_knee_counts: 0
  outer_knee_counts: 0

robot_description_param: robot_description

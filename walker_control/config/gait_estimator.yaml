# walker_gait_estimator defaults (loaded by walker_driver's hardware.launch into the estimator's
# private namespace).
knee_flexed_above: 0.02      # rad above the stopper: a knee flexing (the onset the fit locates)
hip_resolution: 6.283185307179586e-05   # rad: the hip encoder's count (weights the fit)
knee_resolution: 0.0015707963267948966  # rad: the knee encoders' count
fit_window_before: 0.04      # s: the fit's samples before a knee's first sample off the stopper
hip_fit_window_after: 0.04   # s: the hip's samples after it
knee_fit_window_after: 0.08  # s: the knee's (a heel strike is published this much later)
history: 2.0                 # s: how long the samples of a knee off its stopper are kept
max_stamp_ahead: 10.0        # s: a joint state stamped further ahead is rejected (counted)
joint_angle_margin: 0.1      # rad beyond the URDF's joint ranges: rejected (counted)
joint_velocity_factor: 1.5   # x the URDF's velocity limits: rejected (counted)
state_source: walker_driver  # the only publishers of joint_states connected; "": every one
command_source: walker_control  # the only publishers of walker/hip_torque connected; "": every one
odom_frame: odom            # the leg odometry's frame: parent of base_link on /tf
publish_tf: true            # odom -> base_link on /tf
imu_topic: ""                # sensor_msgs/Imu whose orientation gives the odometry's pitch; "": none (eq. 10's -hip/2)
imu_source: ""               # the only publishers of imu_topic connected; "": every one
imu_timeout: 0.1             # s: the IMU's pitch is used while its last sample is this recent
imu_max_pitch_rate: 10.0     # rad/s: an IMU sample turning faster since the last one is rejected (counted)
marker_rate: 10.0            # Hz (the joint states' time) of walker/markers, the gait view's; 0: none
path_sample_period: 0.02     # s between points of the hip and swing-foot paths
path_points: 1000            # points kept per path
footprints: 100              # footprints kept
robot_description_param: robot_description  # the URDF

# walker_control defaults (loaded by walker_launch common.launch into the controller's private
# namespace; launch arguments k:= and theta3_source:= override k and theta3_source).
k: 6.0                   # N m/rad, the paper's standard gain (Section 4.1); live via dynamic_reconfigure
max_torque: 20.0         # N m, saturation of the hip command
theta3_source: estimate  # estimate: eq. (10) from the joint angles, as the robot must; ground_truth: walker/state
state_timeout: 0.05      # s (wall): no joint state for this long -> zero command and a warning
max_stamp_ahead: 10.0    # s: a joint state stamped further ahead of the clock (or the source's last state) is rejected
state_source: walker_sim walker_driver  # the only publishers of joint_states/walker/state connected; "": every one
knee_free_above: 0.02    # rad above the stopper: the swing knee counts as free (hysteresis)
knee_locked_below: 0.005 # rad above the stopper: the swing knee counts as locked again
joint_angle_margin: 0.1    # rad beyond the URDF's joint ranges: a joint state there is rejected (counted)
joint_velocity_factor: 1.5 # x the URDF's velocity limits: a joint state with a faster rate is rejected

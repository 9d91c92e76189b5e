# Ground truth of the hybrid walking model (simulator -> anyone), once per integration output.
# Angles follow the paper (docs/conventions.md): absolute, measured from the downward normal of
# the floor, positive counter-clockwise in the paper's figure (= positive about ROS +y).
#
# header.stamp: simulation time of this state. header.frame_id: "world".
Header header

uint8 PHASE_KNEE_FREE=1    # phase 1: swing knee free, q = (theta1, theta2, theta3)
uint8 PHASE_KNEE_LOCKED=2  # phase 2: swing knee locked at the stopper, theta3 = theta2 - phi_off

uint8 LEG_INNER=0          # the inner leg (URDF inner_thigh / inner_shank)
uint8 LEG_OUTER=1          # the outer pair (URDF outer_*_thigh / outer_*_shank)

uint8 phase                # PHASE_KNEE_FREE or PHASE_KNEE_LOCKED
uint8 stance_leg           # LEG_INNER or LEG_OUTER: the leg on the ground
uint32 step_index          # heel strikes since the last reset (0 during the first step)

# The paper's absolute angles, rad: [theta1, theta2, theta3] =
#   [stance thigh angle + pi (pi = upright), swing thigh, swing shank].
float64[3] theta_rad
# Their time derivatives, rad/s: [theta1_dot, theta2_dot, theta3_dot].
float64[3] omega_radps

# Hip position (the hip axis, base_link's origin) in the world frame, m (REP 103: x forward in
# the walking direction, y left, z up).
geometry_msgs/Point hip_position_m

float64 kinetic_energy_j     # total kinetic energy, J
float64 potential_energy_j   # gravitational potential energy, J (zero at world z = 0)

# Hip motor torque applied now, N m, in HipTorque.torque_nm's sense (on the inner leg about
# the hip axis); 0 in phase 2.
float64 hip_torque_nm
# Input power as the paper's eq. (9) integrates it: |theta2_dot * T2|, W.
float64 input_power_paper_w
# Mechanical power of the hip motor: T2 * (theta2_dot - theta1_dot), W (negative = braking).
float64 input_power_mechanical_w

# The floor's inclination, rad (> 0: descends along +x). An angle of theta_rad measured from the
# true downward vertical is theta + slope_rad (what theta3_source: ground_truth uses).
float64 slope_rad

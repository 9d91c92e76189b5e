# Hip motor torque command (controller -> simulator or driver).
#
# header.stamp: the stamp of the sensor_msgs/JointState this command answers (echoed, not the
#   time the command was computed), so a simulator can run in lockstep with its controller and
#   the loop latency can be measured. header.frame_id: unused (empty).
Header header

# Torque of the hip motor in N m, in the URDF `hip` joint's sense (docs/conventions.md): the
# torque on the inner leg about the hip axis (+y of base_link), the reaction -torque_nm acting
# on the outer legs. The paper's T2 (on the swing thigh) is +torque_nm when the inner leg
# swings and -torque_nm when the outer pair swings.
float64 torque_nm

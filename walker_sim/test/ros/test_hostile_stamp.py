#!/usr/bin/python3
"""rostest node: far-future stamps are rejected and counted, and the suite survives them."""
import sys
import unittest

import rospy
import rostest
from sensor_msgs.msg import JointState
from walker_msgs.msg import HipTorque

from suite_probe import SuiteProbe

N = 5
HOSTILE_SEC = 4000000000  # a uint32 ROS stamp; now - it leaves ros::Duration's int32 seconds


class HostileStamp(unittest.TestCase):
    def test_far_future_stamps_rejected_and_walking_on(self):
        probe = SuiteProbe(self)
        cmd_pub = rospy.Publisher('/walker/hip_torque', HipTorque, queue_size=100)
        js_pub = rospy.Publisher('/joint_states', JointState, queue_size=100)
        probe.wait('two heel strikes', lambda: probe.heel_strikes >= 2, 60.0)
        probe.wait_connected(cmd_pub)
        probe.wait_connected(js_pub)
        for _ in range(N):
            c = HipTorque(torque_nm=1.0)
            c.header.stamp.secs = HOSTILE_SEC
            cmd_pub.publish(c)
            j = JointState(name=['hip', 'inner_knee', 'outer_knee'], position=[0.1, 0.0, 0.0],
                           velocity=[0.0, 0.0, 0.0])
            j.header.stamp.secs = HOSTILE_SEC
            js_pub.publish(j)
        probe.wait('the simulator to count the stamps',
                   lambda: probe.counter('walker_sim', 'commands rejected: stamp out of range') >= N, 15.0)
        probe.wait('the controller to count the stamps',
                   lambda: probe.counter('walker_control', 'rejected: stamp out of range') >= N, 15.0)
        self.assertEqual(probe.counter('walker_sim', 'commands rejected: stamp out of range'), N)
        self.assertEqual(probe.counter('walker_control', 'rejected: stamp out of range'), N)
        probe.walking_on()
        print('[ MEASURED ] stamps of %d s rejected: simulator %d, controller %d; walking on, %d heel strikes' % (
            HOSTILE_SEC, probe.counter('walker_sim', 'commands rejected: stamp out of range'),
            probe.counter('walker_control', 'rejected: stamp out of range'), probe.heel_strikes))


if __name__ == '__main__':
    rospy.init_node('test_hostile_stamp')
    rostest.rosrun('walker_sim', 'hostile_stamp', HostileStamp, sys.argv)

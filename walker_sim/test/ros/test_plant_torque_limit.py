#!/usr/bin/python3
"""rostest node: commands beyond the plant's torque limit act at the limit."""
import sys
import unittest

import rospy
import rostest
from walker_msgs.msg import HipTorque

from suite_probe import SuiteProbe
from test_second_publisher import publish_at_1khz

LIMIT_NM = 20.0  # sim.yaml hip_torque_limit


class PlantTorqueLimit(unittest.TestCase):
    def test_saturates_at_the_limit(self):
        probe = SuiteProbe(self)
        pub = rospy.Publisher('/walker/hip_torque', HipTorque, queue_size=1000, tcp_nodelay=True)
        probe.wait_connected(pub)
        probe.wait('joint states', lambda: probe.joint_states > 10, 30.0)
        publish_at_1khz(pub, -40.0, 0.5)
        probe.wait('saturated ticks counted',
                   lambda: probe.counter('walker_sim', 'ticks with the hip torque saturated') > 100, 10.0)
        with probe.lock:
            self.assertEqual(probe.max_abs_effort, LIMIT_NM)
            self.assertEqual(probe.non_finite, [])
        print('[ MEASURED ] -40 N m commands: hip effort at most %.3f N m, %d saturated ticks' % (
            probe.max_abs_effort, probe.counter('walker_sim', 'ticks with the hip torque saturated')))


if __name__ == '__main__':
    rospy.init_node('test_plant_torque_limit')
    rostest.rosrun('walker_sim', 'plant_torque_limit', PlantTorqueLimit, sys.argv)

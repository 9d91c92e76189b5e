#!/usr/bin/python3
"""rostest node: resets to states the model cannot integrate are refused."""
import math
import sys
import unittest

import rospy
import rostest
from walker_msgs.srv import Reset, ResetRequest

from suite_probe import SuiteProbe


class AbsurdReset(unittest.TestCase):
    def test_refused_with_the_reason(self):
        probe = SuiteProbe(self)
        rospy.wait_for_service('/walker/reset', 60.0)
        reset = rospy.ServiceProxy('/walker/reset', Reset)
        probe.wait('two heel strikes', lambda: probe.heel_strikes >= 2, 60.0)
        theta = [math.pi + 0.1, -0.1, -0.1]
        cases = [
            ([0.0, 1e150, 0.0], 'omega_radps[1]'),
            ([-1e150, 1e150, -1e150], 'omega_radps[0]'),
            ([40.0, -40.0, 40.0], 'kinetic energy'),
            ([0.0, float('nan'), 0.0], 'non-finite'),
        ]
        for omega, reason in cases:
            r = reset(ResetRequest(mode=ResetRequest.MODE_STATE, theta_rad=theta, omega_radps=omega))
            self.assertFalse(r.success, omega)
            self.assertIn(reason, r.message)
        r = reset(ResetRequest(mode=ResetRequest.MODE_STATE, theta_rad=[1e300, 0.0, 0.0], omega_radps=[0, 0, 0]))
        self.assertFalse(r.success)
        self.assertIn('theta_rad[0]', r.message)
        probe.walking_on()
        print('[ MEASURED ] 5 absurd resets refused (%s); walking on, %d joint states, none non-finite' % (
            r.message, probe.joint_states))


if __name__ == '__main__':
    rospy.init_node('test_absurd_reset')
    rostest.rosrun('walker_sim', 'absurd_reset', AbsurdReset, sys.argv)

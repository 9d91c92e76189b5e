#!/usr/bin/python3
"""rostest node: non-finite reconfigure values are refused and the old ones stay; k = -0.0 reads 0."""
import math
import sys
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus

from suite_probe import SuiteProbe


class ReconfigureRefused(unittest.TestCase):
    def test_nan_refused_old_values_kept(self):
        probe = SuiteProbe(self)
        client = dynamic_reconfigure.client.Client('/walker_control', timeout=60)
        probe.wait('two heel strikes', lambda: probe.heel_strikes >= 2, 60.0)
        changes = ({'k': float('nan')}, {'max_torque': float('nan')}, {'k': float('inf')}, {'k': 99.0},
                   {'max_torque': -1.0})
        for change in changes:
            config = client.update_configuration(change)
            self.assertEqual(config['k'], 6.0, change)
            self.assertEqual(config['max_torque'], 20.0, change)
        probe.wait('the refusals in the diagnostics',
                   lambda: probe.counter('walker_control', 'reconfigure refusals') == len(changes), 10.0)
        self.assertEqual(float(probe.value('walker_control', 'k (N m/rad)')), 6.0)
        self.assertEqual(float(probe.value('walker_control', 'max torque (N m)')), 20.0)
        self.assertIn('max_torque = -1', probe.value('walker_control', 'last reconfigure refusal'))
        probe.wait('the summary to warn of the refusal',
                   lambda: probe.saw_summary('walker_control', DiagnosticStatus.WARN, 'reconfigure refused'), 10.0)
        probe.walking_on()
        # A good request still applies.
        config = client.update_configuration({'k': 5.9})
        self.assertEqual(config['k'], 5.9)
        probe.wait('k = 5.9 in the diagnostics',
                   lambda: math.isclose(float(probe.value('walker_control', 'k (N m/rad)')), 5.9), 10.0)
        # k = -0.0 is in [0, 15]: applied, and read (and reported back) as 0, not -0.
        config = client.update_configuration({'k': -0.0})
        self.assertEqual(math.copysign(1.0, config['k']), 1.0, config['k'])
        probe.wait('k = 0 in the diagnostics', lambda: probe.value('walker_control', 'k (N m/rad)') == '0', 10.0)
        print('[ MEASURED ] %d reconfigure requests refused (%s); k stayed 6, max_torque 20; k = 5.9 applied; '
              'walking on; k = -0.0 read as 0' % (len(changes), changes))


if __name__ == '__main__':
    rospy.init_node('test_reconfigure_refused')
    rostest.rosrun('walker_sim', 'reconfigure_refused', ReconfigureRefused, sys.argv)

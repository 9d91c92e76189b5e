#!/usr/bin/python3
"""rostest node: a foreign publisher flooding /walker/hip_torque as fast as it can does not starve
the controller's commands.

Real time, 1 kHz. The simulator's accepted commands and command timeouts are counted over a quiet
window, then over a window of the same length with walker_test_flood (C++, as fast as one process
publishes) beside the suite:
  - by default (command_flood.test) the flooder is never connected: it publishes 40 N m, which never
    act, it is named in the diagnostics, and the accepted commands stay within 5 % of the quiet
    window with no command timeout;
  - with every publisher accepted (command_flood_open.test, ~open: true, command_source "") it
    floods NaN torques, which are rejected: after the 50th in a row its connection is dropped and
    reported, and the accepted commands stay within 5 % with no command timeout.
(Before: 250,000 rejected commands a second through the shared poll thread let 2,105 of 21,000
controller commands through, with 455 command timeouts.)"""
import re
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus

from suite_probe import SuiteProbe

WINDOW_S = 4.0
CONTROLLER_MAX_NM = 20.0


class CommandFlood(unittest.TestCase):
    def window(self, probe, seconds, during=None):
        """Accepted commands and command timeouts over `seconds` of wall time (diagnostics deltas)."""
        def fresh():
            seen = probe.diagnostics_received('walker_sim')
            probe.wait('a diagnostics message', lambda: probe.diagnostics_received('walker_sim') > seen, 10.0)
            return (probe.counter('walker_sim', 'commands accepted'), probe.counter('walker_sim', 'command timeouts'),
                    time.monotonic())
        a0, t0, w0 = fresh()
        result = during() if during else time.sleep(seconds)  # the window itself is measured
        a1, t1, w1 = fresh()
        return (a1 - a0) / (w1 - w0), t1 - t0, result

    def test_the_controllers_commands_keep_arriving(self):
        open_gate = rospy.get_param('~open', False)
        probe = SuiteProbe(self)
        probe.wait('two heel strikes', lambda: probe.heel_strikes >= 2, 60.0)
        quiet_rate, quiet_timeouts, _ = self.window(probe, WINDOW_S)
        with probe.lock:
            probe.max_abs_effort = 0.0

        def flood():
            args = ['rosrun', 'walker_sim', 'walker_test_flood', str(WINDOW_S), '40'] + (['nan'] if open_gate else [])
            p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            named = None
            if not open_gate:  # while it floods: the simulator names it and never connects to it
                probe.wait('the diagnostics to name the flooder',
                           lambda: 'walker_test_flood' in probe.value(
                               'walker_sim', 'ignored command publishers (not connected)', ''), WINDOW_S + 10.0)
                named = probe.value('walker_sim', 'ignored command publishers (not connected)', '')
            out = p.communicate(timeout=60)[0]
            m = re.search(r'flood: (\d+) messages in ([\d.]+) s \((\d+) messages/s\), (\d+) to connected', out)
            self.assertIsNotNone(m, out)
            return int(m.group(1)), int(m.group(3)), int(m.group(4)), named
        flood_rate, flood_timeouts, (sent, per_s, to_subscribers, named) = self.window(probe, WINDOW_S, flood)

        self.assertEqual(flood_timeouts, 0, 'commands timed out during the flood')
        self.assertGreater(flood_rate, 0.95 * quiet_rate,
                           'accepted commands %.0f/s during the flood, %.0f/s before' % (flood_rate, quiet_rate))
        with probe.lock:
            self.assertLessEqual(probe.max_abs_effort, CONTROLLER_MAX_NM)
        if open_gate:
            self.assertGreaterEqual(probe.counter('walker_sim', 'command connections dropped'), 1)
            rejected = probe.counter('walker_sim', 'commands rejected: non-finite')
            self.assertGreaterEqual(rejected, 50)
            self.assertLess(rejected, 1000, 'the flooder was not dropped after 50 rejected commands in a row')
        else:
            self.assertEqual(to_subscribers, 0, 'the simulator connected to the flooder')
            self.assertEqual(probe.counter('walker_sim', 'commands rejected: not from the command source'), 0)
            self.assertIn('/walker_test_flood', named)
        probe.walking_on()
        print('[ MEASURED ] %s: %d foreign commands (%d/s, %d while connected); accepted commands %.0f/s quiet, '
              '%.0f/s flooded; command timeouts %d quiet, %d flooded%s' % (
                  'open gate, NaN flood' if open_gate else 'default gate', sent, per_s, to_subscribers, quiet_rate,
                  flood_rate, quiet_timeouts, flood_timeouts,
                  ('; %d rejected before the drop' % probe.counter('walker_sim', 'commands rejected: non-finite'))
                  if open_gate else ''))


if __name__ == '__main__':
    rospy.init_node('test_command_flood')
    rostest.rosrun('walker_sim', 'command_flood', CommandFlood, sys.argv)

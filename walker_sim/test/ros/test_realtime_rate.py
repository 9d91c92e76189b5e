#!/usr/bin/python3
"""rostest node: in real-time mode /joint_states comes at 1 kHz (within 2 %) over a 10 s window
of wall time while the walker walks (at least 10 heel strikes in the window, no fall), and its
stamps follow the wall clock."""
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState
from walker_msgs.conventions import FAILURES
from walker_msgs.msg import GaitEvent


class RealtimeRate(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.counting = False
        self.count = 0
        self.stamps = []
        self.heel_strikes = 0
        self.falls = []
        self.efforts = 0
        rospy.Subscriber('/joint_states', JointState, self.on_state, queue_size=20000, tcp_nodelay=True)
        rospy.Subscriber('/walker/gait_event', GaitEvent, self.on_event, queue_size=100)
        self.sim_diag = {}
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=50)

    def on_diag(self, msg):
        with self.lock:
            for status in msg.status:
                if status.hardware_id == 'walker_sim':
                    self.sim_diag = {kv.key: kv.value for kv in status.values}

    def load_context(self):
        """What the machine did during the window: the simulator's own late and skipped ticks and the
        load average. The assertions stay as they are; a failure says whether the machine stalled."""
        with self.lock:
            late = self.sim_diag.get('realtime late ticks', '?')
            skips = self.sim_diag.get('realtime skips', '?')
        return 'simulator late ticks %s, skips %s; load average %.2f %.2f %.2f on %d cores' % (
            (late, skips) + os.getloadavg() + (os.cpu_count(),))

    def on_state(self, msg):
        with self.lock:
            if self.counting:
                self.count += 1
                self.stamps.append(msg.header.stamp.to_sec())
                if msg.effort and msg.effort[0] != 0.0:
                    self.efforts += 1

    def on_event(self, msg):
        with self.lock:
            if msg.type == GaitEvent.HEEL_STRIKE and self.counting:
                self.heel_strikes += 1
            if msg.type in FAILURES:
                self.falls.append(msg.description)

    def test_rate_while_walking(self):
        rate = rospy.get_param('~rate', 1000.0)
        window = rospy.get_param('~window', 10.0)
        tolerance = rospy.get_param('~tolerance', 0.02)
        # Walking first: a heel strike means the controller drives the walker.
        first = rospy.wait_for_message('/walker/gait_event', GaitEvent, timeout=60.0)
        self.assertIsNotNone(first)
        with self.lock:
            self.counting = True
        start = time.monotonic()
        time.sleep(window)  # the measurement window itself (wall time), not a synchronisation
        with self.lock:
            self.counting = False
            elapsed = time.monotonic() - start
            count, stamps, steps, falls, efforts = self.count, list(self.stamps), self.heel_strikes, \
                list(self.falls), self.efforts
        measured = count / elapsed
        span = stamps[-1] - stamps[0] if len(stamps) > 1 else 0.0
        context = self.load_context()
        print('[ MEASURED ] %d joint states in %.3f s wall: %.1f Hz; stamps span %.3f s; %d heel strikes; '
              '%d states with hip torque; %s' % (count, elapsed, measured, span, steps, efforts, context))
        self.assertEqual(falls, [], 'the walker fell: %s' % falls)
        self.assertAlmostEqual(measured / rate, 1.0, delta=tolerance,
                               msg='%.1f Hz measured, %.1f Hz wanted (%s)' % (measured, rate, context))
        # Stamped on the wall clock: the stamps cover the window too.
        self.assertAlmostEqual(span / elapsed, 1.0, delta=tolerance, msg=context)
        self.assertGreaterEqual(steps, 10, 'only %d heel strikes in %.1f s' % (steps, elapsed))
        self.assertGreater(efforts, count // 10, 'the controller hardly commanded any torque')


if __name__ == '__main__':
    rospy.init_node('test_realtime_rate')
    rostest.rosrun('walker_sim', 'realtime_rate', RealtimeRate, sys.argv)

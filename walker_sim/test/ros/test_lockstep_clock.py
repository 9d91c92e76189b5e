#!/usr/bin/python3
"""rostest node: a lockstep run survives a /clock that another node moves.

Fifty /clock messages of 1.0 s over half a second at sim time 5 s (a stray publisher going back),
then `rosbag play --clock --loop` of a one-second bag beside the run for 3 s: the controller
judges each state against its source's own time, so it rejects none (before, every resend was
"ahead" and the run ended after 5 s with a wrong diagnosis); the simulator resends no state, and
the run keeps its pace (before: 60-80 cycles/s with rosbag play beside it). This node paces
itself on the wall clock (its own rospy clock is moved too)."""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from suite_probe import SuiteProbe

MIN_CYCLES_PER_S = 300.0  # with rosbag play --clock beside the run (60-80 before the fix)


class LockstepClock(unittest.TestCase):
    def setUp(self):
        self.latest_clock = 0.0
        rospy.Subscriber('/clock', Clock, self.on_clock, queue_size=100)

    def on_clock(self, m):
        self.latest_clock = max(self.latest_clock, m.clock.to_sec())

    def cycles(self, probe):
        return probe.counter('walker_sim', 'lockstep cycles')

    def test_a_moved_clock_does_not_end_or_slow_the_run(self):
        probe = SuiteProbe(self, watch_joint_states=False)
        probe.wait('sim time 5 s', lambda: self.latest_clock >= 5.0, 60.0)
        stray = rospy.Publisher('/clock', Clock, queue_size=100)
        probe.wait('the stray /clock to be connected', lambda: stray.get_num_connections() >= 2, 10.0)
        for _ in range(50):
            stray.publish(Clock(clock=rospy.Time(1.0)))
            time.sleep(0.01)  # pacing: 50 messages over half a second, as the report had it
        stray.unregister()
        reached = self.latest_clock
        probe.wait('the run to go on 3 s of sim time', lambda: self.latest_clock >= reached + 3.0, 20.0)

        bag_path = os.path.join(tempfile.mkdtemp(prefix='walker_clock_'), 'second.bag')
        with rosbag.Bag(bag_path, 'w') as bag:
            for i in range(10):
                bag.write('/walker_test/chatter', String(data='x'), rospy.Time(1.0 + 0.1 * i))
        seen = probe.diagnostics_received('walker_sim')
        probe.wait('a diagnostics message', lambda: probe.diagnostics_received('walker_sim') > seen, 10.0)
        cycles0, wall0 = self.cycles(probe), time.monotonic()
        player = subprocess.Popen(['rosbag', 'play', '--clock', '--loop', '-q', bag_path],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            time.sleep(3.0)  # the window measured: rosbag play runs beside the lockstep loop
            self.assertIsNone(player.poll(), 'rosbag play ended early')
        finally:
            os.killpg(player.pid, signal.SIGINT)
            player.wait(timeout=30)
        seen = probe.diagnostics_received('walker_sim')
        probe.wait('a diagnostics message', lambda: probe.diagnostics_received('walker_sim') > seen, 10.0)
        rate = (self.cycles(probe) - cycles0) / (time.monotonic() - wall0)

        self.assertEqual(probe.counter('walker_control', 'rejected: stamp out of range'), 0)
        self.assertEqual(probe.counter('walker_sim', 'lockstep resends'), 0)
        self.assertGreater(rate, MIN_CYCLES_PER_S)
        probe.walking_on()
        print('[ MEASURED ] 50 /clock messages of 1.0 s at sim time 5 s and rosbag play --clock --loop for 3 s: '
              'no state rejected, no resend, %.0f cycles/s beside rosbag play; walking on' % rate)


if __name__ == '__main__':
    rospy.init_node('test_lockstep_clock')
    rostest.rosrun('walker_sim', 'lockstep_clock', LockstepClock, sys.argv)

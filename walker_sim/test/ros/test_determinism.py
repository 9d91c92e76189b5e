#!/usr/bin/python3
"""rostest node: two lockstep runs of the suite (namespaces ~runs, default run_a and run_b, each
with its own simulator and controller) give identical joint states, sample for sample: the same
stamps, positions, velocities and efforts, bit for bit, for ~samples states (default 20000 =
20 s of simulated time, about 30 steps).
"""
import sys
import threading
import time
import unittest

import rospy
import rostest
from sensor_msgs.msg import JointState


class Collector:
    def __init__(self, topic, samples):
        self.samples = samples
        self.by_stamp = {}
        self.lock = threading.Lock()
        self.sub = rospy.Subscriber(topic, JointState, self.callback, queue_size=100000, tcp_nodelay=True)

    def callback(self, msg):
        with self.lock:
            # Keyed by stamp: a resent state (lockstep's retry) has the same stamp (roscpp gives
            # it a new header.seq); keep the first.
            self.by_stamp.setdefault(msg.header.stamp.to_nsec(), (tuple(msg.name), tuple(msg.position),
                                                                  tuple(msg.velocity), tuple(msg.effort)))

    def count(self):
        with self.lock:
            return len(self.by_stamp)


class Determinism(unittest.TestCase):
    def test_two_runs_are_identical(self):
        samples = rospy.get_param('~samples', 20000)
        runs = rospy.get_param('~runs', ['run_a', 'run_b'])
        timeout = rospy.get_param('~timeout', 120.0)
        collectors = [Collector('/%s/joint_states' % r, samples) for r in runs]
        deadline = time.monotonic() + timeout
        while not rospy.is_shutdown() and time.monotonic() < deadline and \
                min(c.count() for c in collectors) < samples:
            time.sleep(0.1)  # polling our own collectors, not waiting for a peer
        counts = [c.count() for c in collectors]
        self.assertGreaterEqual(min(counts), samples, 'joint states received per run: %s' % counts)
        a, b = collectors[0].by_stamp, collectors[1].by_stamp
        stamps = sorted(a)[:samples]
        period = stamps[1] - stamps[0]
        for i, t in enumerate(stamps):
            self.assertEqual(t, stamps[0] + i * period, 'run %s lost the joint state stamped %d ns' % (
                runs[0], stamps[0] + i * period))
            self.assertIn(t, b, 'run %s has no joint state stamped %d ns' % (runs[1], t))
            if a[t] != b[t]:
                self.fail('the runs differ first at joint state %d (stamp %d ns):\n  %s: %s\n  %s: %s' % (
                    i, t, runs[0], a[t], runs[1], b[t]))
        # They walked: the hip angle changed sign many times.
        hips = [a[t][1][0] for t in stamps]
        crossings = sum(1 for x, y in zip(hips, hips[1:]) if (x < 0) != (y < 0))
        self.assertGreater(crossings, 20, 'the hip angle crossed zero only %d times' % crossings)


if __name__ == '__main__':
    rospy.init_node('test_determinism')
    rostest.rosrun('walker_sim', 'lockstep_determinism', Determinism, sys.argv)

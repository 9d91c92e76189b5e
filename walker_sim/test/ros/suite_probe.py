"""What the hostile-input rostests watch in the running suite: the diagnostics of each node (values
and summary), gait events (heel strikes, falls), and every /joint_states message (count, the
largest |hip effort|, any non-finite entry)."""
import math
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState
from walker_msgs.conventions import FAILURES
from walker_msgs.msg import GaitEvent


class SuiteProbe:
    def __init__(self, test, watch_joint_states=True):
        self.test = test
        self.lock = threading.Lock()
        self.diag = {}
        self.summaries = {}  # hardware_id -> list of (level, message) seen
        self.heel_strikes = 0
        self.falls = []
        self.events = []
        self.joint_states = 0
        self.max_abs_effort = 0.0
        self.non_finite = []
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=50)
        rospy.Subscriber('/walker/gait_event', GaitEvent, self.on_event, queue_size=100)
        # Not for tests that send huge messages on /joint_states: rospy would decode them too.
        self.watch_joint_states = watch_joint_states
        if watch_joint_states:
            rospy.Subscriber('/joint_states', JointState, self.on_joint_state, queue_size=2000, tcp_nodelay=True)

    def on_diag(self, m):
        with self.lock:
            for s in m.status:
                self.diag[s.hardware_id] = {kv.key: kv.value for kv in s.values}
                self.summaries.setdefault(s.hardware_id, []).append((s.level, s.message))

    def on_event(self, m):
        with self.lock:
            self.events.append(m)
            if m.type == GaitEvent.HEEL_STRIKE:
                self.heel_strikes += 1
            if m.type in FAILURES:
                self.falls.append(m.description)

    def on_joint_state(self, m):
        values = list(m.position) + list(m.velocity) + list(m.effort)
        with self.lock:
            self.joint_states += 1
            if not all(math.isfinite(v) for v in values) and len(self.non_finite) < 5:
                self.non_finite.append(values)
            if m.effort:
                self.max_abs_effort = max(self.max_abs_effort, abs(m.effort[0]))

    def value(self, node, key, default='0'):
        with self.lock:
            return self.diag.get(node, {}).get(key, default)

    def counter(self, node, key):
        return int(self.value(node, key))

    def diagnostics_received(self, node):
        with self.lock:
            return len(self.summaries.get(node, []))

    def saw_summary(self, node, level, text):
        with self.lock:
            return any(lv == level and text in msg for lv, msg in self.summaries.get(node, []))

    def wait(self, what, condition, timeout):
        deadline = time.monotonic() + timeout
        while not condition():
            with self.lock:
                seen = dict(self.diag)
            self.test.assertLess(time.monotonic(), deadline, 'timed out waiting for %s (diagnostics: %s)' % (what, seen))
            time.sleep(0.01)  # polling our own subscribers' state

    def wait_connected(self, pub, timeout=10.0):
        self.wait('subscribers of %s' % pub.name, lambda: pub.get_num_connections() > 0, timeout)

    def walking_on(self, steps=3, timeout=30.0):
        """steps more heel strikes, no fall, joint states flowing and finite."""
        with self.lock:
            strikes, states = self.heel_strikes, self.joint_states
        self.wait('%d more heel strikes' % steps, lambda: self.heel_strikes >= strikes + steps, timeout)
        with self.lock:
            self.test.assertEqual(self.falls, [], 'the walker fell: %s' % self.falls)
            if not self.watch_joint_states:
                return
            self.test.assertGreater(self.joint_states - states, 500)
            self.test.assertEqual(self.non_finite, [], 'non-finite joint states were published')

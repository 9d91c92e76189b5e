#!/usr/bin/python3
"""rostest node: malformed and NaN inputs are rejected and counted, and the nodes keep running.

Injects into the running suite (real time, theta3 from ground truth):
  /joint_states (to the controller): names missing, a renamed joint, sizes that differ, NaN and
    infinite positions and velocities, an empty message;
  /walker/state (to the controller): NaN angles;
  /walker/hip_torque (to the simulator): NaN, infinite and out-of-range torques.
Then checks the counts in both nodes' diagnostics, and that the walker still walks: heel strikes
go on without a fall, states and commands keep flowing."""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import JointState
from walker_msgs.conventions import FAILURES, JOINT_NAMES
from walker_msgs.msg import GaitEvent, HipTorque, WalkerState

N = 5  # of each kind


def joint_state(names, position, velocity=None, effort=None):
    m = JointState()
    m.header.stamp = rospy.Time.now()
    m.name = names
    m.position = position
    m.velocity = velocity if velocity is not None else [0.0] * len(position)
    m.effort = effort if effort is not None else []
    return m


class MalformedInputs(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.diag = {}
        self.heel_strikes = 0
        self.falls = []
        self.states = 0
        self.commands = 0
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=50)
        rospy.Subscriber('/walker/gait_event', GaitEvent, self.on_event, queue_size=100)
        rospy.Subscriber('/walker/state', WalkerState, self.on_state, queue_size=10)
        rospy.Subscriber('/walker/hip_torque', HipTorque, self.on_command, queue_size=10)
        self.js_pub = rospy.Publisher('/joint_states', JointState, queue_size=100)
        self.ws_pub = rospy.Publisher('/walker/state', WalkerState, queue_size=100)
        self.cmd_pub = rospy.Publisher('/walker/hip_torque', HipTorque, queue_size=100)

    def on_diag(self, m):
        with self.lock:
            for s in m.status:
                self.diag[s.hardware_id] = {kv.key: kv.value for kv in s.values}

    def on_event(self, m):
        with self.lock:
            if m.type == GaitEvent.HEEL_STRIKE:
                self.heel_strikes += 1
            if m.type in FAILURES:
                self.falls.append(m.description)

    def on_state(self, m):
        with self.lock:
            self.states += 1

    def on_command(self, m):
        with self.lock:
            self.commands += 1

    def counter(self, node, key):
        with self.lock:
            return int(self.diag.get(node, {}).get(key, '0'))

    def wait(self, what, condition, timeout):
        deadline = time.monotonic() + timeout
        while not condition():
            with self.lock:
                seen = dict(self.diag)
            self.assertLess(time.monotonic(), deadline, 'timed out waiting for %s (diagnostics: %s)' % (what, seen))
            time.sleep(0.01)  # polling our own subscribers' state

    def connected(self, pub):
        return pub.get_num_connections() > 0

    def test_rejected_counted_and_still_walking(self):
        self.wait('two heel strikes', lambda: self.heel_strikes >= 2, 60.0)
        for pub in (self.js_pub, self.ws_pub, self.cmd_pub):
            self.wait('subscribers of %s' % pub.name, lambda: self.connected(pub), 10.0)
        names = list(JOINT_NAMES)
        nan, inf = float('nan'), float('inf')
        bad_states = {
            'missing joint': [joint_state(['hip', 'inner_knee'], [0.1, 0.0]),
                              joint_state(['hip', 'left_knee', 'outer_knee'], [0.1, 0.0, 0.2]),
                              joint_state([], [])],
            'size mismatch': [joint_state(names, [0.1, 0.0]), joint_state(names, [0.1, 0.0, 0.2], [0.0])],
            'non-finite value': [joint_state(names, [nan, 0.0, 0.2]), joint_state(names, [0.1, 0.0, 0.2], [0, inf, 0])],
        }
        for kind, messages in bad_states.items():
            for _ in range(N):
                for m in messages:
                    self.js_pub.publish(m)
        bad_truth = WalkerState()
        bad_truth.theta_rad = [math.pi, nan, nan]
        for _ in range(N):
            self.ws_pub.publish(bad_truth)
        for torque in (nan, inf, -inf):
            for _ in range(N):
                self.cmd_pub.publish(HipTorque(torque_nm=torque))
        for _ in range(N):
            self.cmd_pub.publish(HipTorque(torque_nm=1e6))

        expect_controller = {'rejected: missing joint': 3 * N, 'rejected: size mismatch': 2 * N,
                             'rejected: non-finite value': 2 * N, 'rejected: walker state': N}
        expect_sim = {'commands rejected: non-finite': 3 * N, 'commands rejected: out of range': N}
        self.wait('the controller to count the rejected inputs',
                  lambda: all(self.counter('walker_control', k) >= v for k, v in expect_controller.items()), 15.0)
        self.wait('the simulator to count the rejected commands',
                  lambda: all(self.counter('walker_sim', k) >= v for k, v in expect_sim.items()), 15.0)
        for k, v in expect_controller.items():
            self.assertEqual(self.counter('walker_control', k), v, k)
        for k, v in expect_sim.items():
            self.assertEqual(self.counter('walker_sim', k), v, k)

        # Still running and walking.
        with self.lock:
            steps, states, commands = self.heel_strikes, self.states, self.commands
        self.wait('three more heel strikes', lambda: self.heel_strikes >= steps + 3, 30.0)
        with self.lock:
            self.assertEqual(self.falls, [], 'the walker fell: %s' % self.falls)
            self.assertGreater(self.states - states, 1000)
            self.assertGreater(self.commands - commands, 1000)
        print('[ MEASURED ] rejected and counted: controller %s; simulator %s; walking on: %d heel strikes' % (
            {k: self.counter('walker_control', k) for k in expect_controller},
            {k: self.counter('walker_sim', k) for k in expect_sim}, self.heel_strikes))


if __name__ == '__main__':
    rospy.init_node('test_malformed_inputs')
    rostest.rosrun('walker_sim', 'malformed_inputs', MalformedInputs, sys.argv)

#!/usr/bin/python3
"""rostest node: the controller killed mid-walk (real time). The simulator holds the last command
for at most command_timeout, then the hip torque it applies (the hip effort of /joint_states) is
zero and stays zero, its diagnostics report an error, and it keeps publishing."""
import sys
import threading
import time
import unittest

import rosnode
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from sensor_msgs.msg import JointState
from walker_msgs.msg import GaitEvent, HipTorque, WalkerState


class ControllerKilled(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.states = []        # (stamp, hip effort)
        self.commands = []      # (stamp, torque)
        self.phase = None
        self.heel_strikes = 0
        self.diag = None
        rospy.Subscriber('/joint_states', JointState, self.on_state, queue_size=20000, tcp_nodelay=True)
        rospy.Subscriber('/walker/hip_torque', HipTorque, self.on_command, queue_size=20000, tcp_nodelay=True)
        rospy.Subscriber('/walker/state', WalkerState, self.on_walker, queue_size=10)
        rospy.Subscriber('/walker/gait_event', GaitEvent, self.on_event, queue_size=100)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=10)

    def on_state(self, m):
        with self.lock:
            self.states.append((m.header.stamp.to_sec(), m.effort[0]))

    def on_command(self, m):
        with self.lock:
            self.commands.append((m.header.stamp.to_sec(), m.torque_nm))

    def on_walker(self, m):
        self.phase = m.phase

    def on_event(self, m):
        if m.type == GaitEvent.HEEL_STRIKE:
            with self.lock:
                self.heel_strikes += 1

    def on_diag(self, m):
        for s in m.status:
            if s.hardware_id == 'walker_sim':
                self.diag = s

    def wait(self, what, condition, timeout):
        deadline = time.monotonic() + timeout
        while not condition():
            self.assertLess(time.monotonic(), deadline, 'timed out waiting for ' + what)
            time.sleep(0.001)  # polling our own subscribers' state

    def test_torque_goes_to_zero_within_the_timeout(self):
        timeout = rospy.get_param('/walker_sim/command_timeout')
        self.wait('three heel strikes', lambda: self.heel_strikes >= 3, 60.0)
        # Kill in phase 1 while a clearly non-zero torque is commanded, so holding it shows.
        self.wait('a large command in phase 1', lambda: self.phase == WalkerState.PHASE_KNEE_FREE and
                  self.commands and abs(self.commands[-1][1]) > 0.3, 10.0)
        rosnode.kill_nodes(['/walker_control'])
        killed_at = rospy.Time.now().to_sec()
        self.wait('the controller to stop', lambda: '/walker_control' not in rosnode.get_node_names(), 10.0)
        time.sleep(1.0)  # a second of states after the kill, to see the torque stay at zero
        with self.lock:
            states, commands = list(self.states), list(self.commands)
        # The simulator's own record: the hip effort of /joint_states is the torque it applied.
        # (The last commands may never reach this node: a killed publisher drops what it had
        # queued for its slower subscribers.) Find the last command it held, and for how long.
        after = [(t, e) for t, e in states if t > killed_at - 0.1]
        self.assertTrue(after and after[-1][1] == 0.0, 'the torque is not zero after the kill')
        i = len(after) - 1
        while i > 0 and after[i - 1][1] == 0.0:
            i -= 1
        zero_at = after[i][0]
        self.assertGreater(after[-1][0] - zero_at, 0.5, 'zero torque not held for the rest of the run')
        self.assertGreater(i, 0, 'no torque before the zero')
        held_value = after[i - 1][1]
        j = i - 1
        while j > 0 and after[j - 1][1] == held_value:
            j -= 1
        held_from = after[j][0]
        held = zero_at - held_from
        print('[ MEASURED ] the last command, %.4f N m, acted from %.4f s to %.4f s: %.2f ms (command_timeout '
              '%.1f ms); the kill at %.4f s; the last command this node saw was stamped %.4f s' % (
                  held_value, held_from, zero_at, held * 1e3, timeout * 1e3, killed_at, commands[-1][0]))
        self.assertNotEqual(held_value, 0.0, 'the last command held was already zero')
        # Applied from the first 1 ms tick after its arrival while its age is <= the timeout: 20 or
        # 21 ticks; one more either way for a tick's wake-up jitter on a loaded machine.
        self.assertLessEqual(held, timeout + 0.0025, 'held longer than command_timeout')
        self.assertGreaterEqual(held, timeout - 0.0025, 'not held for command_timeout')
        self.assertGreater(len(after), 900, 'the simulator stopped publishing')
        self.wait('a diagnostics error', lambda: self.diag is not None and self.diag.level == DiagnosticStatus.ERROR,
                  5.0)
        self.assertIn('timeout', self.diag.message)


if __name__ == '__main__':
    rospy.init_node('test_controller_killed')
    rostest.rosrun('walker_sim', 'controller_killed', ControllerKilled, sys.argv)

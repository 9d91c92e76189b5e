#!/usr/bin/python3
"""rostest node: the simulator's services and its falls (lockstep).

  pause / resume   the clock and the states stop, and go on (std_srvs/Trigger, with messages);
  reset            MODE_LIMIT_CYCLE starts on the core's limit cycle (the very next steps have its
                   period); bad requests are refused with a reason; MODE_STEP_LENGTH restarts;
  a fall           (a start outside the basin) is published as a GaitEvent, logged, shown in the
                   diagnostics, and the walker stays down until a reset;
  auto_reset       a second simulator (namespace auto, auto_reset: true) gets up by itself.
"""
import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from std_srvs.srv import Trigger
from walker_msgs.conventions import FAILURES
from walker_msgs.msg import GaitEvent, WalkerState
from walker_msgs.srv import Reset, ResetRequest

import limit_cycle_reference

FALLING_STEP_M = 0.05  # far outside the k = 6 gait's basin: it scuffs in the first step


class Suite:
    """What one simulator publishes, and its services."""

    def __init__(self, ns):
        self.ns = ns
        self.lock = threading.Lock()
        self.events = []
        self.states = []  # the last 2000
        self.states_received = 0
        self.diag = None
        rospy.Subscriber(ns + '/walker/gait_event', GaitEvent, self.on_event, queue_size=1000)
        rospy.Subscriber(ns + '/walker/state', WalkerState, self.on_state, queue_size=1000)
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=100)
        for s in ('reset', 'pause', 'resume'):
            rospy.wait_for_service(ns + '/walker/' + s, timeout=60.0)
        self.reset = rospy.ServiceProxy(ns + '/walker/reset', Reset)
        self.pause = rospy.ServiceProxy(ns + '/walker/pause', Trigger)
        self.resume = rospy.ServiceProxy(ns + '/walker/resume', Trigger)

    def on_event(self, m):
        with self.lock:
            self.events.append(m)

    def on_state(self, m):
        with self.lock:
            self.states.append((m.header.stamp.to_sec(), tuple(m.theta_rad), m.step_index))
            del self.states[:-2000]
            self.states_received += 1

    def on_diag(self, m):
        for s in m.status:
            if s.hardware_id == 'walker_sim' and s.name.startswith(self.ns.strip('/') or 'walker_sim'):
                self.diag = s

    def heel_strikes(self):
        with self.lock:
            return [e for e in self.events if e.type == GaitEvent.HEEL_STRIKE]

    def falls(self):
        with self.lock:
            return [e for e in self.events if e.type in FAILURES]

    def state_count(self):
        with self.lock:
            return self.states_received


def wait(test, what, condition, timeout):
    deadline = time.monotonic() + timeout
    while not condition():
        test.assertLess(time.monotonic(), deadline, 'timed out waiting for ' + what)
        time.sleep(0.01)  # polling our own subscribers' state


class ServicesAndFalls(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.main = Suite('')
        cls.auto = Suite('/auto')

    def test_1_pause_and_resume(self):
        s = self.main
        wait(self, 'a heel strike', lambda: len(s.heel_strikes()) >= 1, 60.0)
        r = s.pause()
        self.assertTrue(r.success, r.message)
        self.assertIn('paused at t =', r.message)
        time.sleep(0.3)  # let the last state of the cycle arrive
        n = s.state_count()
        clock = rospy.get_rostime()
        time.sleep(1.0)  # a paused simulator publishes nothing for this second of wall time
        self.assertEqual(s.state_count(), n, 'states came while paused')
        self.assertEqual(rospy.get_rostime(), clock, 'the clock moved while paused')
        again = s.pause()
        self.assertFalse(again.success)
        self.assertEqual(again.message, 'already paused')
        r = s.resume()
        self.assertTrue(r.success, r.message)
        wait(self, 'states after resume', lambda: s.state_count() > n + 100, 10.0)
        self.assertGreater(rospy.get_rostime(), clock)
        self.assertFalse(s.resume().success)

    def test_2_reset_to_the_limit_cycle(self):
        s = self.main
        ref = limit_cycle_reference.uniform_k6()
        self.assertTrue(ref['found'], ref)
        r = s.reset(ResetRequest(mode=ResetRequest.MODE_LIMIT_CYCLE, stance_leg=WalkerState.LEG_INNER))
        self.assertTrue(r.success, r.message)
        n = len(s.heel_strikes())
        wait(self, 'four steps after the reset', lambda: len(s.heel_strikes()) >= n + 4, 60.0)
        steps = s.heel_strikes()[n:n + 4]
        self.assertEqual([e.step_index for e in steps], [0, 1, 2, 3], 'the step index restarts at the reset')
        step = ref['period_s'] / 2.0
        for e in steps:
            # On the cycle from the first step on (no transient): the core's step to 0.5 %.
            self.assertAlmostEqual(e.step_duration_s / step, 1.0, delta=0.005, msg='step %s' % e)
            self.assertAlmostEqual(e.step_length_m / ref['step_length_m'], 1.0, delta=0.005)
        print('[ MEASURED ] after MODE_LIMIT_CYCLE: steps %s s, %s m; core %.5f s, %.5f m' % (
            ['%.5f' % e.step_duration_s for e in steps], ['%.5f' % e.step_length_m for e in steps], step,
            ref['step_length_m']))

    def test_3_bad_resets_are_refused(self):
        s = self.main
        r = s.reset(ResetRequest(mode=ResetRequest.MODE_STEP_LENGTH, step_length_m=5.0))
        self.assertFalse(r.success)
        self.assertIn('out of range', r.message)
        r = s.reset(ResetRequest(mode=7))
        self.assertFalse(r.success)
        self.assertIn('unknown mode', r.message)
        r = s.reset(ResetRequest(mode=ResetRequest.MODE_STATE, theta_rad=[math.pi, float('nan'), 0.0]))
        self.assertFalse(r.success)
        self.assertIn('non-finite', r.message)
        r = s.reset(ResetRequest(mode=ResetRequest.MODE_STEP_LENGTH, step_length_m=0.2, stance_leg=5))
        self.assertFalse(r.success)
        self.assertIn('stance_leg', r.message)
        # Still walking after the refusals.
        n = len(s.heel_strikes())
        wait(self, 'walking on', lambda: len(s.heel_strikes()) >= n + 2, 30.0)

    def test_4_a_fall_stops_until_reset(self):
        s = self.main
        falls = len(s.falls())
        r = s.reset(ResetRequest(mode=ResetRequest.MODE_STEP_LENGTH, step_length_m=FALLING_STEP_M))
        self.assertTrue(r.success, r.message)
        wait(self, 'the fall', lambda: len(s.falls()) > falls, 30.0)
        fall = s.falls()[-1]
        self.assertIn('until reset', fall.description)
        # Down: the state stays as it is while the clock goes on.
        time.sleep(0.5)  # sim time runs on meanwhile (lockstep cycles)
        with s.lock:
            last = s.states[-200:]
        self.assertGreater(last[-1][0], last[0][0], 'the clock stopped')
        self.assertTrue(all(x[1] == last[0][1] for x in last), 'the fallen walker moved')
        wait(self, 'the fall in the diagnostics', lambda: s.diag is not None and 'fallen' in s.diag.message, 5.0)
        n = len(s.heel_strikes())
        time.sleep(0.5)
        self.assertEqual(len(s.heel_strikes()), n, 'a fallen walker walked')
        r = s.reset(ResetRequest(mode=ResetRequest.MODE_STEP_LENGTH, step_length_m=0.22))
        self.assertTrue(r.success, r.message)
        wait(self, 'walking again', lambda: len(s.heel_strikes()) >= n + 3, 30.0)
        self.assertEqual(len(s.falls()), falls + 1)

    def test_5_auto_reset(self):
        s = self.auto
        wait(self, 'the auto suite walking', lambda: len(s.heel_strikes()) >= 1, 60.0)
        r = s.reset(ResetRequest(mode=ResetRequest.MODE_STEP_LENGTH, step_length_m=FALLING_STEP_M))
        self.assertTrue(r.success, r.message)
        wait(self, 'the fall', lambda: len(s.falls()) >= 1, 30.0)
        fell_at = s.falls()[-1].header.stamp.to_sec()
        n = len(s.heel_strikes())
        wait(self, 'walking again by itself', lambda: len(s.heel_strikes()) >= n + 3, 30.0)
        first = s.heel_strikes()[n]
        self.assertGreater(first.header.stamp.to_sec() - fell_at, 1.0, 'got up before auto_reset_delay')


if __name__ == '__main__':
    rospy.init_node('test_services_and_falls')
    rostest.rosrun('walker_sim', 'services_and_falls', ServicesAndFalls, sys.argv)

#!/usr/bin/python3
"""rostest node: ~30 steps of the emulated robot (hardware_bag.test) recorded with the emulator's
ground truth; the bag filtered into what the robot gives (the ground truth's topics left out),
with the gait estimator's /walker/gait_event and without any gait events. walker_bag_report on
each must name its step source (gait_event, joint_states) and find, over its steady steps, the
ground truth's heel strikes in the same time window:
  - the period within 1 %, the mean step length within 1 cm (each stance leg's too),
  - the mechanical power from /joint_states (hip effort x hip rate) within 5 % of the ground
    truth's T2 (theta2' - theta1') over that window.
Measured (three runs, ~20 s of walking, ~65 s in all): without gait events period -0.005 to
-0.19 %, step length +0.8 to +1.7 mm, power +0.41 to +0.43 %; with the estimator's events period
within 0.004 %, step length -0.5 to -0.6 mm, power +0.41 to +0.43 %."""
import json
import os
import signal
import subprocess
import sys
import time
import unittest
from xmlrpc.client import ServerProxy

import numpy as np
import rosbag
import rosgraph
import rospy
import rostest
from walker_msgs.msg import GaitEvent

ROBOT_TOPICS = ('/joint_states', '/walker/hip_torque', '/diagnostics')
PERIOD_TOLERANCE = 0.01     # relative
STEP_TOLERANCE_M = 0.01
POWER_TOLERANCE = 0.05      # relative


def filtered(src, dst, topics):
    """dst: the messages of topics in src, as recorded (rosbag's Python API, raw)."""
    with rosbag.Bag(src) as i, rosbag.Bag(dst, 'w') as o:
        for topic, msg, t in i.read_messages(topics=list(topics), raw=True):
            o.write(topic, msg, t, raw=True)


def ground_truth(bag, t0, t1):
    """The emulator's heel strikes in [t0, t1] (stamp, stance before, length, duration) and its
    mean mechanical power over [t0, t1]."""
    steps, tt, p = [], [], []
    with rosbag.Bag(bag) as b:
        for topic, m, _ in b.read_messages(topics=['/walker_emulator/gait_event', '/walker_emulator/ground_truth']):
            t = m.header.stamp.to_sec()
            if topic == '/walker_emulator/gait_event':
                if m.type == GaitEvent.HEEL_STRIKE and t0 + 0.05 < t < t1 + 0.05:
                    steps.append((t, m.stance_leg, m.step_length_m, m.step_duration_s))
            elif t0 <= t <= t1:
                tt.append(t)
                p.append(m.input_power_mechanical_w)
    tt, p = np.array(tt), np.array(p)
    return steps, float(np.trapz(p, tt) / (tt[-1] - tt[0]))


class HardwareBag(unittest.TestCase):
    def setUp(self):
        self.truth_steps = 0
        rospy.Subscriber('/walker_emulator/gait_event', GaitEvent, self.on_event, queue_size=100)

    def on_event(self, m):
        if m.type == GaitEvent.HEEL_STRIKE:
            self.truth_steps += 1

    def wait(self, what, condition, timeout):
        deadline = time.monotonic() + timeout
        while not condition():
            self.assertLess(time.monotonic(), deadline, 'timed out waiting for ' + what)
            time.sleep(0.05)

    def report(self, bag):
        t = time.monotonic()
        p = subprocess.run(['rosrun', 'walker_analysis', 'walker_bag_report', bag, '--json', '--no-plots',
                            '--model', 'uniform'], stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr.decode())
        m = json.loads(p.stdout)
        m['report_s'] = time.monotonic() - t
        return m

    def test_a_hardware_bag_gives_the_ground_truth(self):
        bag = rospy.get_param('~bag')
        steps = rospy.get_param('~steps')
        started = time.monotonic()
        self.wait('%d heel strikes of the emulated robot' % steps, lambda: self.truth_steps >= steps, 180.0)
        walked = time.monotonic() - started
        uri = rosgraph.Master(rospy.get_name()).lookupNode('/hardware_bag_record')
        os.kill(ServerProxy(uri).getPid(rospy.get_name())[2], signal.SIGINT)
        self.wait('the closed bag ' + bag, lambda: os.path.exists(bag) and not os.path.exists(bag + '.active'), 60.0)
        bags = {'gait_event': bag[:-4] + '_robot.bag', 'joint_states': bag[:-4] + '_joint_states.bag'}
        filtered(bag, bags['gait_event'], ROBOT_TOPICS + ('/walker/gait_event',))
        filtered(bag, bags['joint_states'], ROBOT_TOPICS)
        with rosbag.Bag(bags['joint_states']) as b:
            self.assertEqual(sorted(b.get_type_and_topic_info().topics), sorted(ROBOT_TOPICS))
        for source, path in sorted(bags.items()):
            m = self.report(path)
            self.assertEqual(m['step_source'], source, m.get('step_source_error'))
            self.assertEqual(m['falls'], [])
            self.assertGreaterEqual(m['steady_steps'], 10)
            truth, truth_power = ground_truth(bag, m['steady_from_s'], m['steady_to_s'])
            self.assertEqual(len(truth), m['steady_steps'], 'the ground truth\'s heel strikes in the window')
            d = np.array([s[3] for s in truth])
            period, length = 2.0 * d.mean(), float(np.mean([s[2] for s in truth]))
            power = m['power_mechanical_from_joint_states_w']
            print('[ MEASURED ] %s: %d steps (%d steady) in %.1f s of walking; period %.5f s (truth %.5f: %+.3f %%), '
                  'step %.5f m (truth %.5f: %+.2f mm), mechanical power %.4f W (truth %.4f: %+.2f %%); report %.2f s'
                  % (source, m['steps'], m['steady_steps'], walked, m['period_s'], period,
                     100 * (m['period_s'] / period - 1), m['step_length_m'], length,
                     1e3 * (m['step_length_m'] - length), power, truth_power, 100 * (power / truth_power - 1),
                     m['report_s']))
            self.assertAlmostEqual(m['period_s'] / period, 1.0, delta=PERIOD_TOLERANCE)
            self.assertAlmostEqual(m['step_length_m'], length, delta=STEP_TOLERANCE_M)
            for leg, v in m['by_stance_leg'].items():
                legs = [s[2] for s in truth if s[1] == (0 if leg == 'inner' else 1)]
                self.assertAlmostEqual(v['step_length_m'], float(np.mean(legs)), delta=STEP_TOLERANCE_M, msg=leg)
            self.assertAlmostEqual(power / truth_power, 1.0, delta=POWER_TOLERANCE)


if __name__ == '__main__':
    rospy.init_node('test_hardware_bag')
    rostest.rosrun('walker_analysis', 'hardware_bag', HardwareBag, sys.argv)

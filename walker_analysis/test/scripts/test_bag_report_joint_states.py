#!/usr/bin/python3
"""walker_bag_report on a bag without gait events: its steps from /joint_states alone
(`walker_analysis bag-steps`: walker_control's heel-strike detector), the source named. The bag
is made here with the rosbag API from `walker_analysis simulate --from-limit-cycle` (the uniform
model, 24 steps sampled at 1 kHz: /joint_states with the joint angles, rates and the hip torque
as the driver reports them); the report's period, step length, velocity and mechanical power
against the simulator's own steps and power within 0.01 %, 0.1 mm and 0.1 % (measured: period
+0.0002 %, step length +0.016 mm, power +0.002 %). The same bag with the simulator's heel strikes as GaitEvents: source
gait_event, the same figures. No master, no node: rosunit runs it (catkin's run_tests)."""

import importlib.machinery
import json
import math
import os
import subprocess
import types

import numpy as np
import rospy
import rosunit
from bag_report_support import REPORT, BagReportTestCase, run_report, write_bag
from sensor_msgs.msg import JointState
from walker_msgs.conventions import JOINT_NAMES
from walker_msgs.msg import GaitEvent

T0 = 100.0  # the bag's first stamp, s
SKIP = 4


def joint_state(k, s):
    """A simulator sample as the driver's /joint_states: the relative joint angles and rates
    (walker_sim's jointAngles, knees without offset in the uniform model) and the hip torque."""
    th = (s['theta1_rad'], s['theta2_rad'], s['theta3_rad'])
    om = (s['omega1_radps'], s['omega2_radps'], s['omega3_radps'])
    stance_thigh, swing_knee = th[0] - math.pi, th[2] - th[1]
    if s['stance'] == 'inner':
        pos = (stance_thigh - th[1], 0.0, swing_knee)
        vel = (om[0] - om[1], 0.0, om[2] - om[1])
    else:
        pos = (th[1] - stance_thigh, swing_knee, 0.0)
        vel = (om[1] - om[0], om[2] - om[1], 0.0)
    m = JointState(name=list(JOINT_NAMES), position=list(pos), velocity=list(vel),
                   effort=[s['hip_torque_nm'], 0.0, 0.0])
    m.header.seq = k
    m.header.stamp = rospy.Time.from_sec(T0 + s['t_s'])
    return m


class BagReportJointStates(BagReportTestCase):
    TEMP_PREFIX = 'walker_bag_report_joint_states_'

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        loader = importlib.machinery.SourceFileLoader('walker_bag_report', REPORT)
        script = types.ModuleType(loader.name)
        loader.exec_module(script)
        tool = script.find_analysis()  # the walker_analysis the report runs
        assert tool, 'walker_analysis not found'
        out = subprocess.run([tool, 'simulate', '--from-limit-cycle', '--steps', '24', '--sample-period', '0.001',
                              '--json'], stdout=subprocess.PIPE, check=True, universal_newlines=True).stdout
        cls.sim = json.loads(out)
        samples = cls.sim['samples']
        messages = [('/joint_states', joint_state(k, s)) for k, s in enumerate(samples)]
        times = [m.header.stamp for _, m in messages]
        cls.joints = cls.path(cls, 'joints.bag')
        write_bag(cls.joints, messages, times)
        # With the simulator's heel strikes, each after the sample of its time.
        t, events = 0.0, []
        for k, step in enumerate(cls.sim['steps']):
            t += step['duration_s']
            e = GaitEvent(type=GaitEvent.HEEL_STRIKE, step_index=k, step_length_m=step['length_m'],
                          step_duration_s=step['duration_s'], stance_leg=0 if step['stance'] == 'inner' else 1)
            e.header.stamp = rospy.Time.from_sec(T0 + t)
            events.append(('/walker/gait_event', e))
        both = sorted(messages + events, key=lambda m: m[1].header.stamp)
        cls.events = cls.path(cls, 'events.bag')
        write_bag(cls.events, both, [m.header.stamp for _, m in both])

    def truth(self, t0, t1):
        """The simulator's steps ending in (t0, t1] and its mean mechanical power over [t0, t1]."""
        t, steps = 0.0, []
        for step in self.sim['steps']:
            t += step['duration_s']
            if t0 + 1e-3 < T0 + t <= t1 + 1e-3:
                steps.append(step)
        s = [x for x in self.sim['samples'] if t0 <= T0 + x['t_s'] <= t1]
        tt = np.array([x['t_s'] for x in s])
        p = np.array([x['power_mechanical_w'] for x in s])
        return steps, float(np.trapz(p, tt) / (tt[-1] - tt[0]))

    def check(self, bag, source):
        p = run_report([bag, '--json', '--no-plots', '--skip-steps', str(SKIP)])
        self.assertEqual(p.returncode, 0, p.stderr)
        m = json.loads(p.stdout)
        self.assertEqual(m['step_source'], source)
        self.assertIsNone(m['clearance_m'])
        steps, power = self.truth(m['steady_from_s'], m['steady_to_s'])
        self.assertEqual(len(steps), m['steady_steps'])
        self.assertGreaterEqual(len(steps), 14)
        d = np.array([s['duration_s'] for s in steps])
        length = np.array([s['length_m'] for s in steps])
        self.assertAlmostEqual(m['period_s'] / (2.0 * d.mean()), 1.0, delta=1e-4)
        self.assertAlmostEqual(m['step_length_m'], float(length.mean()), delta=1e-4)
        self.assertAlmostEqual(m['velocity_mps'] / (length.sum() / d.sum()), 1.0, delta=1e-3)
        self.assertAlmostEqual(m['power_mechanical_from_joint_states_w'] / power, 1.0, delta=1e-3)
        for leg in ('inner', 'outer'):
            self.assertGreaterEqual(m['by_stance_leg'][leg]['steps'], 7)
        print('%s: period %.6f s (simulator %.6f), step %.6f m (%.6f), power %.5f W (%.5f)' % (
            source, m['period_s'], 2.0 * d.mean(), m['step_length_m'], length.mean(),
            m['power_mechanical_from_joint_states_w'], power))
        return m

    def test_steps_from_joint_states_alone(self):
        m = self.check(self.joints, 'joint_states')
        self.assertEqual(m['events'], {})
        p = run_report([self.joints, '--no-plots', '--skip-steps', str(SKIP)])
        self.assertIn('from /joint_states alone', p.stdout)

    def test_steps_from_gait_events(self):
        self.check(self.events, 'gait_event')
        p = run_report([self.events, '--no-plots', '--skip-steps', str(SKIP)])
        self.assertIn('from /walker/gait_event', p.stdout)

    def test_no_walker_analysis_no_steps_and_says_why(self):
        env = dict(os.environ, WALKER_ANALYSIS='/nonexistent', CMAKE_PREFIX_PATH='', PATH='/usr/bin:/bin')
        p = run_report([self.joints, '--json', '--no-plots'], env=env)
        self.assertEqual(p.returncode, 0, p.stderr)
        m = json.loads(p.stdout)
        self.assertEqual(m['step_source'], 'none')
        self.assertIn('walker_analysis', m['step_source_error'])
        self.assertEqual(m['steps'], 0)


if __name__ == '__main__':
    rosunit.unitrun('walker_analysis', 'bag_report_joint_states', BagReportJointStates)

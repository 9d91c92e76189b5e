#!/usr/bin/python3
"""rostest node of fit_emulated_bag.test (issue 11, the proof on a truth we know).

The emulator walks a robot whose hidden parameters differ from the URDF everyone else reads
(test/data/walker_uniform_hidden.urdf: hip damping 0.2 N m s/rad, outer knees' damping 0.1
instead of 0.15, the inner knee's stopper 0.5 deg past straight; and the hip rotor given to the
emulator alone). This node records what the robot's owner has, /joint_states from the driver
(encoder angles), into a bag, for RECORD_STEPS heel strikes after SKIP_STEPS (the emulator's
ground-truth gait events say only when to stop and whether it fell; the fit never sees them),
then runs `walker_analysis fit --bag` from walker_uniform.urdf and checks each hidden parameter
is recovered within its tolerance, and that the report says it is determined.

The fit's model is not the emulated chain: the controller's torque reaches the device a ROS round
trip after the state it answers (a few ms at normal priority), and only once the swing knee is
2.5 counts off its stopper, while the model's law acts from the impact. That lag slows the
emulated gait by about 0.7 % (recorded stride 1.354-1.358 s against the hidden model's 1.3453 s;
walker_section5_core, the same chain without ROS, gives 1.348 s), and the fit puts it into the
parameters: over three recordings hip damping 0.168-0.193 (truth 0.2), outer knee damping
0.105-0.112 (0.1), inner offset 0.35-0.46 deg (0.5), each a few standard errors (0.006, 0.005,
0.07 deg for the 0.5 deg / 5 ms sigmas) off. TOLERANCES are those spreads with room. The rotor
(J_r 2e-5 kg m^2 at the motor, 0.002 kg m^2 at the hip, 1 % of a leg's inertia) changes the
stride by 0.1 %: its standard error (about 3.4e-5) is larger than its value, and the fit must
say it is not identified.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rosbag
import rospy
import rostest
from sensor_msgs.msg import JointState
from walker_msgs.conventions import FAILURES
from walker_msgs.msg import GaitEvent

SKIP_STEPS = 6
RECORD_STEPS = 24
RECORD_TIMEOUT_S = 120.0

# name: (truth, tolerance, the --free box)
IDENTIFIED = {
    'hip-damping': (0.2, 0.05, '0:0.5'),
    'outer-knee-damping': (0.1, 0.025, '0:0.3'),
    'inner-knee-offset-deg': (0.5, 0.2, '0:1.5'),
}
NOT_IDENTIFIED = {'rotor-inertia': (2e-5, '0:0.0001')}
FIT = ['--model', 'uniform', '--k', '5', '--theta3', 'estimate', '--skip-steps', '0', '--threads',
       '2', '--json', '--no-progress']


class Recorder:
    def __init__(self, path):
        self.bag = rosbag.Bag(path, 'w')
        self.lock = threading.Lock()
        self.heel_strikes = 0
        self.failure = None
        self.recording = False
        self.messages = 0
        self.done = threading.Event()

    def joint_state(self, msg):
        with self.lock:
            if self.recording and not self.done.is_set():
                self.bag.write('/joint_states', msg, msg.header.stamp)
                self.messages += 1

    def gait_event(self, msg):
        with self.lock:
            if msg.type in FAILURES:
                self.failure = 'gait event %d at step %d' % (msg.type, msg.step_index)
                self.done.set()
            elif msg.type == GaitEvent.HEEL_STRIKE:
                self.heel_strikes += 1
                if self.heel_strikes == SKIP_STEPS:
                    self.recording = True
                if self.heel_strikes >= SKIP_STEPS + RECORD_STEPS:
                    self.done.set()

    def close(self):
        with self.lock:
            self.done.set()
            self.bag.close()


class FitEmulatedBag(unittest.TestCase):
    def test_fit_recovers_the_hidden_parameters(self):
        directory = tempfile.mkdtemp(prefix='walker_fit_bag_')
        path = os.path.join(directory, 'walk.bag')
        recorder = Recorder(path)
        rospy.Subscriber('/joint_states', JointState, recorder.joint_state, queue_size=5000,
                         tcp_nodelay=True)
        rospy.Subscriber('/walker_emulator/gait_event', GaitEvent, recorder.gait_event,
                         queue_size=100)
        ended = recorder.done.wait(RECORD_TIMEOUT_S)
        recorder.close()
        rospy.loginfo('fit_emulated_bag: %d heel strikes, %d /joint_states recorded, failure: %s',
                      recorder.heel_strikes, recorder.messages, recorder.failure)
        self.assertTrue(ended, 'the walk did not reach %d heel strikes in %g s (%d)' %
                        (SKIP_STEPS + RECORD_STEPS, RECORD_TIMEOUT_S, recorder.heel_strikes))
        self.assertIsNone(recorder.failure)
        rospy.loginfo('fit_emulated_bag: %d /joint_states over %d steps in %s', recorder.messages,
                      RECORD_STEPS, path)
        keep = os.environ.get('WALKER_FIT_BAG_KEEP')
        if keep:
            shutil.copy(path, keep)
        boxes = [name + '=' + box for name, (_, _, box) in IDENTIFIED.items()]
        boxes += [name + '=' + box for name, (_, box) in NOT_IDENTIFIED.items()]
        command = ['rosrun', 'walker_analysis', 'walker_analysis', 'fit', '--bag', path,
                   '--free', ','.join(boxes)] + FIT
        started = time.monotonic()
        run = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             timeout=300)
        self.assertEqual(run.returncode, 0, run.stderr)
        report = json.loads(run.stdout)
        print('fit_emulated_bag: fit in %.1f s, cost %.3f, recorded stride %.4f s' %
              (time.monotonic() - started, report['cost'], report['recorded_period_s']))
        # The encoders' heel strikes: those of the recording but the last (it ends at one).
        self.assertGreaterEqual(report['heel_strikes'], RECORD_STEPS - 2)
        self.assertLessEqual(report['heel_strikes'], RECORD_STEPS)
        fitted = {p['name']: p for p in report['parameters']}
        for name, (truth, tolerance, _) in IDENTIFIED.items():
            p = fitted[name]
            print('fit_emulated_bag: %s = %.4f +- %.4f (truth %g)' %
                  (name, p['value'], p['standard_error'], truth))  # into the test's XML
            self.assertLess(abs(p['value'] - truth), tolerance, '%s: %r' % (name, p))
            self.assertTrue(p['identified'], '%s: %r' % (name, p))
        for name, (truth, _) in NOT_IDENTIFIED.items():
            p = fitted[name]
            print('fit_emulated_bag: %s = %.3g +- %.3g (truth %g)' %
                  (name, p['value'], p['standard_error'], truth))
            self.assertFalse(p['identified'], '%s: %r' % (name, p))
            self.assertIn(name, report['not_identified'])
        self.assertEqual(sorted(report['not_identified']), sorted(NOT_IDENTIFIED))
        shutil.rmtree(directory)


if __name__ == '__main__':
    rospy.init_node('test_fit_emulated_bag')
    rostest.rosrun('walker_launch', 'fit_emulated_bag', FitEmulatedBag, sys.argv)

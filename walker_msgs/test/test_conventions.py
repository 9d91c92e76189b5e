#!/usr/bin/python3
"""walker_msgs.conventions against walker_msgs/GaitEvent: every constant the message class has
(its upper-case int attributes) is named and classified, failure or not, so a constant added to
GaitEvent.msg fails here until the module knows it. No master: rosunit runs it (catkin's
run_tests)."""

import unittest

import rosunit
from walker_msgs import conventions
from walker_msgs.msg import GaitEvent


class Conventions(unittest.TestCase):
    def test_the_message_has_the_constants(self):
        constants = conventions.gait_event_constants()
        self.assertEqual(constants['KNEE_STRIKE'], 0)
        self.assertEqual(constants['INTEGRATION_FAILED'], 11)
        self.assertNotIn('type', constants)  # a field, not a constant
        self.assertEqual(len(set(constants.values())), len(constants), constants)

    def test_every_constant_is_named(self):
        for name, value in sorted(conventions.gait_event_constants().items()):
            self.assertIn(value, conventions.EVENT_NAMES, name)
            # The name is the constant's, in words (KNEE_STRIKE: 'knee strike').
            self.assertEqual(conventions.event_name(value), name.lower().replace('_', ' '), name)
        self.assertEqual(set(conventions.EVENT_NAMES), set(conventions.gait_event_constants().values()))
        self.assertEqual(conventions.event_name(200), 'type 200')

    def test_every_constant_is_classified(self):
        values = set(conventions.gait_event_constants().values())
        self.assertEqual(conventions.FAILURES & conventions.NON_FAILURES, set())
        self.assertEqual(conventions.FAILURES | conventions.NON_FAILURES, values)

    def test_the_failure_set(self):
        self.assertEqual(conventions.FAILURES,
                         {GaitEvent.SCUFF, GaitEvent.FALL_FORWARD, GaitEvent.FALL_BACKWARD,
                          GaitEvent.FOOT_DID_NOT_LIFT, GaitEvent.STEP_TIMEOUT,
                          GaitEvent.INTEGRATION_FAILED})
        self.assertTrue(conventions.is_failure(GaitEvent.INTEGRATION_FAILED))
        self.assertFalse(conventions.is_failure(GaitEvent.HEEL_STRIKE))
        self.assertFalse(conventions.is_failure(200))

    def test_joint_names(self):
        self.assertEqual(conventions.JOINT_NAMES, ('hip', 'inner_knee', 'outer_knee'))


if __name__ == '__main__':
    rosunit.unitrun('walker_msgs', 'conventions', Conventions)

#!/usr/bin/python3
"""The suite's conventions in C++ and in Python are the same lists: walker_control's
kWalkerJointNames against walker_msgs.conventions.JOINT_NAMES (the names and their order), and
walker_sim's EventType, eventName() and isFailure() against EVENT_NAMES and FAILURES, over every
constant of walker_msgs/GaitEvent. The C++ side is what walker_test_conventions_dump prints (built
beside the package's programs; its values are GaitEvent's constants by gait_event.h's
static_asserts), the Python side the module itself, imported. A name, an order, a failure or a
constant that one side has and the other has not fails here.

  test_conventions_match.py --dump=PATH/walker_test_conventions_dump [--gtest_output=xml:FILE]

No master, no node: rosunit runs it (catkin's run_tests)."""

import os
import subprocess
import sys
import unittest

import rosunit
from walker_msgs import conventions

DUMP = None


def dump_argument():
    """The path given by --dump=PATH (removed from sys.argv); exits if it names no program."""
    path = None
    for arg in list(sys.argv[1:]):
        if arg.startswith('--dump='):
            path = arg.split('=', 1)[1]
            sys.argv.remove(arg)
    if not path or not os.access(path, os.X_OK):
        sys.exit('test_conventions_match: give --dump=PATH of a built walker_test_conventions_dump (got %r)' % path)
    return path


def cpp_conventions(dump):
    """(joint names in order, {event value: name}, {failure values}) as the C++ code has them."""
    out = subprocess.run([dump], stdout=subprocess.PIPE, universal_newlines=True, timeout=30,
                         check=True).stdout
    joints, names, failures = [], {}, set()
    for line in out.splitlines():
        fields = line.split('\t')
        if fields[0] == 'joint' and len(fields) == 2:
            joints.append(fields[1])
        elif fields[0] == 'event' and len(fields) == 4 and fields[2] in ('failure', 'other'):
            value = int(fields[1])
            if value in names:
                raise ValueError('%s: event value %d twice' % (dump, value))
            names[value] = fields[3]
            if fields[2] == 'failure':
                failures.add(value)
        else:
            raise ValueError('%s: unexpected line %r' % (dump, line))
    return tuple(joints), names, failures


class ConventionsMatch(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.joints, cls.names, cls.failures = cpp_conventions(DUMP)
        print('C++: joints %s; events %s; failures %s' % (cls.joints, cls.names, sorted(cls.failures)))

    def test_joint_names_and_their_order(self):
        self.assertEqual(self.joints, conventions.JOINT_NAMES)

    def test_every_gait_event_constant_is_an_event_type_of_the_core(self):
        constants = conventions.gait_event_constants()
        self.assertEqual(set(self.names), set(constants.values()), constants)

    def test_event_names(self):
        self.assertEqual(self.names, conventions.EVENT_NAMES)

    def test_failures(self):
        self.assertEqual(self.failures, conventions.FAILURES)
        self.assertEqual(set(self.names) - self.failures, conventions.NON_FAILURES)


if __name__ == '__main__':
    DUMP = dump_argument()
    rosunit.unitrun('walker_sim', 'conventions_match', ConventionsMatch, sys.argv)

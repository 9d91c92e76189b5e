"""What walker_bag_report's tests (test_bag_report_errors.py, test_bag_report_events.py) share: the
script under test and its run, the /joint_states messages and the bags they write with the rosbag
API, and a temporary directory per test class. Test support: imported from this directory (a
test's own directory is the first entry of its sys.path), not installed.

WALKER_BAG_REPORT: another copy of the script to test (e.g. an older one, to see the tests fail).
"""

import os
import shutil
import subprocess
import tempfile
import unittest

import rosbag
import rospy
from sensor_msgs.msg import JointState
from walker_msgs.conventions import JOINT_NAMES

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT = os.environ.get('WALKER_BAG_REPORT', os.path.join(HERE, '..', '..', 'scripts', 'walker_bag_report'))


def stamp(ms):
    """1 s + ms milliseconds: the bags' times start at 1 s."""
    return rospy.Time(1, ms * 1000000)


def joint_state(i, position, velocity, effort, frame_id=''):
    """The i-th /joint_states message: seq i, stamped 1 s + i ms, the suite's joint names."""
    m = JointState(name=list(JOINT_NAMES), position=position, velocity=velocity, effort=effort)
    m.header.seq = i
    m.header.stamp = stamp(i)
    m.header.frame_id = frame_id
    return m


def write_bag(path, messages, times=None):
    """messages: (topic, message) pairs, written at times (rospy.Time each; default: 1 ms apart
    from t = 1 s, in their order)."""
    with rosbag.Bag(path, 'w') as bag:
        for k, (topic, msg) in enumerate(messages):
            bag.write(topic, msg, stamp(k) if times is None else times[k])


def run_report(args, timeout=120, shown=400, env=None):
    """walker_bag_report ARGS (in env: default this process's), its output captured (printed,
    stdout's first `shown` characters: all of it for None); the CompletedProcess."""
    p = subprocess.run([REPORT] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=timeout, env=env)
    print('$ walker_bag_report %s -> %d\n%s%s' % (' '.join(args), p.returncode, p.stderr, p.stdout[:shown]))
    return p


class BagReportTestCase(unittest.TestCase):
    """A temporary directory for the test class (cls.dir; path(name) in it), removed after it."""
    TEMP_PREFIX = 'walker_bag_report_test_'

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix=cls.TEMP_PREFIX)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

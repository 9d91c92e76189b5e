#!/usr/bin/python3
"""rostest node: commands of a second publisher are rejected, counted and reported."""
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus
from walker_msgs.msg import HipTorque

from suite_probe import SuiteProbe

FOREIGN_NM = 40.0
CONTROLLER_MAX_NM = 20.0  # walker_control's max_torque


def publish_at_1khz(pub, torque, seconds):
    """Paces a publisher (not a synchronisation): ~1000 commands a second, stamped now."""
    sent, end = 0, time.monotonic() + seconds
    while time.monotonic() < end:
        m = HipTorque(torque_nm=torque)
        m.header.stamp = rospy.Time.now()
        pub.publish(m)
        sent += 1
        time.sleep(0.001)
    return sent


class SecondPublisher(unittest.TestCase):
    def test_only_the_controller_is_obeyed(self):
        probe = SuiteProbe(self)
        pub = rospy.Publisher('/walker/hip_torque', HipTorque, queue_size=1000, tcp_nodelay=True)
        probe.wait('two heel strikes', lambda: probe.heel_strikes >= 2, 60.0)
        probe.wait_connected(pub)
        with probe.lock:
            probe.max_abs_effort = 0.0
        sent = publish_at_1khz(pub, FOREIGN_NM, 3.0)
        probe.wait('the simulator to count the foreign commands',
                   lambda: probe.counter('walker_sim', 'commands rejected: not from the command source') >= sent, 15.0)
        self.assertEqual(probe.counter('walker_sim', 'commands rejected: not from the command source'), sent)
        self.assertEqual(probe.value('walker_sim', 'last foreign command source', ''), rospy.get_name())
        probe.wait('the diagnostics to report the second publisher',
                   lambda: probe.saw_summary('walker_sim', DiagnosticStatus.WARN, '2 publishers on'), 10.0)
        with probe.lock:
            self.assertLessEqual(probe.max_abs_effort, CONTROLLER_MAX_NM)
        probe.walking_on()
        print('[ MEASURED ] %d foreign commands of %.0f N m rejected; hip effort at most %.3f N m; walking on' % (
            sent, FOREIGN_NM, probe.max_abs_effort))


if __name__ == '__main__':
    rospy.init_node('test_second_publisher')
    rostest.rosrun('walker_sim', 'second_publisher', SecondPublisher, sys.argv)

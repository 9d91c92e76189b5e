#!/usr/bin/python3
"""rostest node: a second publisher is never connected, is named in the diagnostics, and nothing it
sends acts (walker_ros_utils/guarded_subscriber.h):
  - of commands (40 N m at 1 kHz): the simulator connects only to its ~command_source;
  - of joint states (walker_description's display.launch started beside the suite, whose
    joint_state_publisher publishes /joint_states): the controller connects only to its
    ~state_source, and the suite's own robot_state_publisher (walker_state_publisher) stays up
    beside display.launch's robot_state_publisher."""
import os
import signal
import subprocess
import sys
import threading
import time
import unittest

import rosgraph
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
        probe.wait('the simulator to name the second publisher as ignored',
                   lambda: probe.value('walker_sim', 'ignored command publishers (not connected)', '')
                   == rospy.get_name(), 15.0)
        with probe.lock:
            probe.max_abs_effort = 0.0
        sent = publish_at_1khz(pub, FOREIGN_NM, 3.0)
        # Nothing of it was read: the simulator never connected to this node.
        self.assertEqual(pub.get_num_connections(), 0)
        self.assertEqual(probe.counter('walker_sim', 'commands rejected: not from the command source'), 0)
        self.assertEqual(probe.value('walker_sim', 'last foreign command source', ''), rospy.get_name())
        probe.wait('the diagnostics to report the second publisher',
                   lambda: probe.saw_summary('walker_sim', DiagnosticStatus.WARN, '2 publishers on'), 10.0)
        with probe.lock:
            self.assertLessEqual(probe.max_abs_effort, CONTROLLER_MAX_NM)
        probe.walking_on()
        print('[ MEASURED ] %d foreign commands of %.0f N m never read (publisher not connected); hip effort at '
              'most %.3f N m; walking on' % (sent, FOREIGN_NM, probe.max_abs_effort))


    def test_a_foreign_joint_state_publisher_is_not_read(self):
        probe = SuiteProbe(self)
        probe.wait('two heel strikes', lambda: probe.heel_strikes >= 2, 60.0)
        master = rosgraph.Master(rospy.get_name())
        log = open(os.path.join(os.environ.get('ROS_LOG_DIR', '/tmp'), 'display_beside.log'), 'w')
        # Debian's Python first: joint_state_publisher starts with `#!/usr/bin/env python3`.
        env = dict(os.environ, PATH='/usr/bin:' + os.environ.get('PATH', ''))
        display = subprocess.Popen(['roslaunch', 'walker_description', 'display.launch', 'rviz:=false',
                                    'gui:=false', 'load_description:=false'],
                                   stdout=log, stderr=subprocess.STDOUT, start_new_session=True, env=env)
        try:
            def publishers_of_joint_states():
                publishers, _, _ = master.getSystemState()
                return [n for topic, nodes in publishers if topic == '/joint_states' for n in nodes]
            probe.wait('display.launch\'s joint_state_publisher to publish /joint_states',
                       lambda: '/joint_state_publisher' in publishers_of_joint_states(), 30.0)
            probe.wait('the controller to name it as ignored',
                       lambda: '/joint_state_publisher' in probe.value(
                           'walker_control', 'ignored publishers (not connected)', ''), 15.0)
            probe.wait('the controller to warn of it',
                       lambda: probe.saw_summary('walker_control', DiagnosticStatus.WARN,
                                                 'ignoring /joint_state_publisher'), 10.0)
            accepted = probe.counter('walker_control', 'joint states accepted')
            probe.walking_on()
            nodes = rosgraph.Master(rospy.get_name()).getSystemState()
            names = {n for kind in nodes for _, ns in kind for n in ns}
            self.assertIn('/walker_state_publisher', names, 'the suite\'s robot_state_publisher was shut down')
            self.assertIn('/robot_state_publisher', names)
            self.assertEqual(probe.value('walker_control', 'rejected total'), '0')
            print('[ MEASURED ] display.launch beside the suite: /joint_state_publisher ignored by the controller '
                  '(%d joint states accepted meanwhile, none rejected), walker_state_publisher up, walking on' % (
                      probe.counter('walker_control', 'joint states accepted') - accepted))
        finally:
            os.killpg(display.pid, signal.SIGINT)
            display.wait(timeout=30)
            log.close()


if __name__ == '__main__':
    rospy.init_node('test_second_publisher')
    rostest.rosrun('walker_sim', 'second_publisher', SecondPublisher, sys.argv)

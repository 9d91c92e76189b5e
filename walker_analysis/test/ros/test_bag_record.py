#!/usr/bin/python3
"""rostest node: a 60 s (simulated) lockstep walk recorded with record:=true holds every
/joint_states message the simulator published (none lost: as many distinct states as the
simulator counted, header.seq without a gap), and walker_bag_report on the bag finds the period
of the core's limit cycle to 0.5 % (walker_analysis limit-cycle), and writes its plots."""
import json
import os
import signal
import subprocess
import sys
import time
import unittest
from xmlrpc.client import ServerProxy

import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray

import limit_cycle_reference


class BagRecord(unittest.TestCase):
    def setUp(self):
        self.sim = None
        rospy.Subscriber('/diagnostics', DiagnosticArray, self.on_diag, queue_size=10)

    def on_diag(self, m):
        for s in m.status:
            if s.hardware_id == 'walker_sim':
                self.sim = s

    def wait(self, what, condition, timeout):
        deadline = time.monotonic() + timeout
        while not condition():
            self.assertLess(time.monotonic(), deadline, 'timed out waiting for ' + what)
            time.sleep(0.05)  # polling our own subscriber's state and the file system

    def test_every_state_in_the_bag(self):
        bag = rospy.get_param('~bag')
        duration = rospy.get_param('/walker_sim/duration')
        self.wait('the end of the %g s walk' % duration,
                  lambda: self.sim is not None and self.sim.message.startswith('stopped: duration'), 150.0)
        values = {kv.key: kv.value for kv in self.sim.values}
        published = int(values['joint states published'])
        # Stop the recorder the way roslaunch does (SIGINT): it writes what its queues hold,
        # closes the bag and renames it (BAG.active -> BAG).
        uri = rosgraph.Master(rospy.get_name()).lookupNode('/walker_record')
        pid = ServerProxy(uri).getPid(rospy.get_name())[2]
        os.kill(pid, signal.SIGINT)
        self.wait('the closed bag ' + bag, lambda: os.path.exists(bag) and not os.path.exists(bag + '.active'), 60.0)
        out_dir = bag[:-4] + '_report'
        report = subprocess.run(['rosrun', 'walker_analysis', 'walker_bag_report', bag, '--json', '--out', out_dir],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=300)
        self.assertEqual(report.returncode, 0, report.stderr.decode())
        m = json.loads(report.stdout)
        ref = limit_cycle_reference.uniform_k6()
        print('[ MEASURED ] published %d joint states; the bag has %d (%d duplicates from resends, %d seq gaps); '
              'bag report: %d steps, period %.5f s, step %.5f m, %.4f m/s, power %.4f W (eq. 9) / %.4f W '
              '(mechanical); core limit cycle: period %.5f s' % (
                  published, m['joint_states'], m['joint_state_duplicates'], m['joint_state_seq_gaps'], m['steps'],
                  m['period_s'], m['step_length_m'], m['velocity_mps'], m['power_paper_w'],
                  m['power_mechanical_w'], ref['period_s']))
        self.assertEqual(m['joint_states'] - m['joint_state_duplicates'], published, 'states lost in the bag')
        self.assertEqual(m['joint_state_seq_gaps'], 0)
        self.assertGreaterEqual(published, int(duration * 1000))
        self.assertEqual(m['falls'], [])
        self.assertGreater(m['steps'], 80)
        self.assertAlmostEqual(m['period_s'] / ref['period_s'], 1.0, delta=0.005)
        self.assertAlmostEqual(m['step_length_m'] / ref['step_length_m'], 1.0, delta=0.005)
        for png in ('joint_angles.png', 'theta3_phase_plane.png', 'hip_torque.png', 'stick_figure.png'):
            path = os.path.join(out_dir, png)
            self.assertTrue(os.path.getsize(path) > 10000, path)


if __name__ == '__main__':
    rospy.init_node('test_bag_record')
    rostest.rosrun('walker_analysis', 'bag_record', BagRecord, sys.argv)

#!/usr/bin/python3
"""rostest node: `duration:=` ends the whole launch cleanly (exit code 0, every node gone) after
that much simulated time: as processes and in one nodelet manager, in lockstep and in real time.
A lockstep run of a few simulated seconds ends within milliseconds of its start in a nodelet
manager, before the nodelet load client is quite ready for it: a launch that hangs there fails."""
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import unittest

import rostest

END_TIMEOUT_S = 60.0


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def launch(*args):
    """Runs walker_sim.launch with a master of its own; returns (exit code or None on a hang, output)."""
    home = tempfile.mkdtemp(prefix='walker_duration_')
    port = free_port()
    env = dict(os.environ, ROS_HOME=home, ROS_LOG_DIR=os.path.join(home, 'log'), ROS_IP='127.0.0.1',
               ROS_MASTER_URI='http://127.0.0.1:%d' % port)
    env.pop('ROS_HOSTNAME', None)
    p = subprocess.Popen(['roslaunch', '-p', str(port), 'walker_sim', 'walker_sim.launch', 'rviz:=false', 'rsp:=false']
                         + list(args), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env,
                         start_new_session=True)
    try:
        out, _ = p.communicate(timeout=END_TIMEOUT_S)
        code = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGINT)
        out, _ = p.communicate(timeout=30)
        code = None
    shutil.rmtree(home, ignore_errors=True)
    return code, out.decode(errors='replace')


class DurationEnds(unittest.TestCase):
    def expect_clean_end(self, seconds, *args):
        code, out = launch('duration:=%g' % seconds, *args)
        self.assertIsNotNone(code, 'the launch %s did not end within %g s:\n%s' % (args, END_TIMEOUT_S, out[-3000:]))
        self.assertEqual(code, 0, 'the launch %s ended with %s:\n%s' % (args, code, out[-3000:]))
        self.assertIn('duration %g s of simulated time reached' % seconds, out)

    def test_lockstep_processes(self):
        self.expect_clean_end(3, 'mode:=lockstep')

    def test_lockstep_nodelets_short_runs(self):
        for _ in range(3):
            self.expect_clean_end(3, 'mode:=lockstep', 'nodelets:=true')

    def test_realtime_nodelets(self):
        self.expect_clean_end(1, 'mode:=realtime', 'nodelets:=true')


if __name__ == '__main__':
    rostest.rosrun('walker_sim', 'duration_ends', DurationEnds, sys.argv)

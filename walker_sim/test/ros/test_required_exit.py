#!/usr/bin/python3
"""rostest node: walker_ros_utils' walker_roslaunch (and walker_demo, which runs it) exits with the
status of a required node that ends with a non-zero one (plain roslaunch exits 0 then): a bad
parameter (k:=99 stops walker_control with 1), a simulator killed by SIGKILL (128 + 9), a lockstep
run that ends on an error (its controller killed: walker_sim exits 1); a launch that ends cleanly
(duration:=, also after a fall) or by Ctrl-C still exits 0. Each launch has a master of its own."""
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import xmlrpc.client

import rostest

END_TIMEOUT_S = 60.0
UP_TIMEOUT_S = 60.0


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


class Launch:
    """A launch command with a master of its own on a free loopback port."""

    def __init__(self, command, *args):
        self.home = tempfile.mkdtemp(prefix='walker_required_exit_')
        self.port = free_port()
        self.master_uri = 'http://127.0.0.1:%d' % self.port
        env = dict(os.environ, ROS_HOME=self.home, ROS_LOG_DIR=os.path.join(self.home, 'log'), ROS_IP='127.0.0.1',
                   ROS_MASTER_URI=self.master_uri)
        env.pop('ROS_HOSTNAME', None)
        self.env = env
        self.log = open(os.path.join(self.home, 'out.log'), 'w+')
        self.p = subprocess.Popen(command + ['rviz:=false', 'rsp:=false'] + list(args),
                                  stdout=self.log, stderr=subprocess.STDOUT, env=env, start_new_session=True)

    def wait(self, timeout=END_TIMEOUT_S):
        """The exit status, or None when the launch did not end within timeout (then it is stopped)."""
        try:
            return self.p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def output(self):
        self.log.flush()
        self.log.seek(0)
        return self.log.read()

    def wait_until_walking(self):
        """Until the master lists walker_sim as publisher of /joint_states and walker_control as its subscriber."""
        master = xmlrpc.client.ServerProxy(self.master_uri)
        deadline = time.monotonic() + UP_TIMEOUT_S
        while time.monotonic() < deadline and self.p.poll() is None:
            try:
                _, _, (pubs, subs, _) = master.getSystemState('/test_required_exit')
                if ['/joint_states', ['/walker_sim']] in pubs and any(
                        t == '/joint_states' and '/walker_control' in n for t, n in subs):
                    return master
            except OSError:
                pass
            time.sleep(0.1)  # polling the condition, with a deadline
        raise AssertionError('the suite did not come up within %g s:\n%s' % (UP_TIMEOUT_S, self.output()[-3000:]))

    def wait_for_message(self, topic, timeout=UP_TIMEOUT_S):
        """Until one message comes on topic (rostopic echo against this launch's master)."""
        try:
            subprocess.run(['rostopic', 'echo', '-n', '1', '--noarr', topic], env=self.env, timeout=timeout,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        except (subprocess.TimeoutExpired, subprocess.CalledProcessError) as e:
            raise AssertionError('no message on %s (%s):\n%s' % (topic, e, self.output()[-3000:]))

    def node_pid(self, master, node):
        code, msg, uri = master.lookupNode('/test_required_exit', node)
        assert code == 1, msg
        code, msg, pid = xmlrpc.client.ServerProxy(uri).getPid('/test_required_exit')
        assert code == 1, msg
        return pid

    def close(self):
        if self.p.poll() is None:
            os.killpg(self.p.pid, signal.SIGINT)
            try:
                self.p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(self.p.pid, signal.SIGKILL)
                self.p.wait()
        self.log.close()
        shutil.rmtree(self.home, ignore_errors=True)


WALKER_ROSLAUNCH = ['rosrun', 'walker_ros_utils', 'walker_roslaunch', 'walker_sim', 'walker_sim.launch']
WALKER_DEMO = ['rosrun', 'walker_sim', 'walker_demo']  # walker_sim.launch


class RequiredExit(unittest.TestCase):
    def run_launch(self, command, *args):
        launch = Launch(command, *args)
        self.addCleanup(launch.close)
        return launch

    def expect_exit(self, launch, expected):
        code = launch.wait()
        out = launch.output()
        print(out[-2000:])
        self.assertIsNotNone(code, 'the launch did not end within %g s:\n%s' % (END_TIMEOUT_S, out[-3000:]))
        self.assertEqual(code, expected, 'exit %s, not %s:\n%s' % (code, expected, out[-3000:]))
        return out

    def test_bad_parameter(self):
        out = self.expect_exit(self.run_launch(WALKER_ROSLAUNCH, 'k:=99'), 1)
        self.assertIn('parameter /walker_control/k = 99 is out of range', out)
        # The simulator refuses it too (~reference_k): whichever of the two ends first is named.
        self.assertRegex(out, r'REQUIRED process \[(walker_control|walker_sim)-')
        self.assertRegex(out, r'walker_roslaunch: the required process \[(walker_control|walker_sim)-')

    def test_walker_demo_bad_parameter(self):
        out = self.expect_exit(self.run_launch(WALKER_DEMO, 'k:=99'), 1)
        self.assertRegex(out, r'REQUIRED process \[(walker_control|walker_sim)-')

    def test_killed_simulator(self):
        launch = self.run_launch(WALKER_ROSLAUNCH)
        master = launch.wait_until_walking()
        os.kill(launch.node_pid(master, '/walker_sim'), signal.SIGKILL)
        out = self.expect_exit(launch, 128 + signal.SIGKILL)
        self.assertIn('REQUIRED process [walker_sim-', out)

    def test_duration_ends_with_zero(self):
        out = self.expect_exit(self.run_launch(WALKER_ROSLAUNCH, 'mode:=lockstep', 'duration:=2'), 0)
        self.assertIn('duration 2 s of simulated time reached', out)

    def test_lockstep_error_ends_non_zero(self):
        launch = self.run_launch(WALKER_ROSLAUNCH, 'mode:=lockstep', 'max_speed:=5', 'controller_required:=false')
        master = launch.wait_until_walking()
        launch.wait_for_message('/joint_states')  # the lockstep loop has started
        os.kill(launch.node_pid(master, '/walker_control'), signal.SIGKILL)
        out = self.expect_exit(launch, 1)
        self.assertIn('lockstep: no HipTorque on /walker/hip_torque answered the state stamped', out)
        self.assertIn('the command source (/walker_control) is gone', out)
        self.assertIn('walker_roslaunch: the required process [walker_sim-', out)

    def test_a_fall_ends_with_zero(self):
        out = self.expect_exit(self.run_launch(WALKER_ROSLAUNCH, 'mode:=lockstep', 'k:=1', 'duration:=8'), 0)
        self.assertIn('the walker fell', out)
        self.assertIn('duration 8 s of simulated time reached', out)

    def test_ctrl_c_ends_with_zero(self):
        launch = self.run_launch(WALKER_ROSLAUNCH)
        launch.wait_until_walking()
        os.killpg(launch.p.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
        self.expect_exit(launch, 0)


if __name__ == '__main__':
    rostest.rosrun('walker_sim', 'required_exit', RequiredExit, sys.argv)

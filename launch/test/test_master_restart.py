#!/usr/bin/python3
"""Python unittest (rosunit; a rostest cannot kill its own master): the suite survives its ROS
master. The test starts a master of its own (rosmaster --core on a free loopback port) and
walker_sim.launch against it, kills the master (SIGKILL), and checks that the simulator and the
controller each say once that it is gone; then it starts a master again on the same port and
checks that both register again by themselves: the new master lists walker_sim as publisher of
/joint_states and /walker/state, subscriber of /walker/hip_torque, provider of /walker/reset,
/walker/pause and /walker/resume, walker_control as publisher of /walker/hip_torque,
subscriber of /joint_states and provider of /walker_control/set_parameters, with their types; a new subscriber gets /joint_states, a service
call reaches the simulator; then a master killed and started again at once (a new pid within
one check) gets them back too. As processes, in one nodelet manager (one watch, one message), and
for the driver and the emulator (hardware.launch emulated:=true)."""
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import xmlrpc.client

import rosunit

UP_TIMEOUT_S = 60.0
# The watch checks every second; a message or a registration that takes longer than this is lost.
WATCH_TIMEOUT_S = 30.0
CALLER = '/test_master_restart'


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def stop(p, sig=signal.SIGINT, timeout=30):
    if p is None or p.poll() is not None:
        return
    os.killpg(p.pid, sig)
    try:
        p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()


class Suite:
    """A master of its own, walker_sim.launch against it, their output in files."""

    def __init__(self, *launch_args):
        self.home = tempfile.mkdtemp(prefix='walker_master_restart_')
        self.port = free_port()
        self.uri = 'http://127.0.0.1:%d' % self.port
        self.env = dict(os.environ, ROS_HOME=self.home, ROS_LOG_DIR=os.path.join(self.home, 'log'),
                        ROS_IP='127.0.0.1', ROS_MASTER_URI=self.uri,
                        ROSCONSOLE_STDOUT_LINE_BUFFERED='1')  # the nodes' INFO lines at once
        self.env.pop('ROS_HOSTNAME', None)
        self.master_proc = self.launch_proc = None
        self.masters = 0
        self.start_master()
        self.launch_log = open(os.path.join(self.home, 'launch.log'), 'w+')
        self.launch_proc = subprocess.Popen(['roslaunch'] + list(launch_args),
            stdout=self.launch_log, stderr=subprocess.STDOUT, env=self.env, start_new_session=True)

    def start_master(self):
        self.masters += 1
        log = open(os.path.join(self.home, 'master%d.log' % self.masters), 'w')
        self.master_proc = subprocess.Popen(['rosmaster', '--core', '-p', str(self.port)], stdout=log,
                                            stderr=subprocess.STDOUT, env=self.env, start_new_session=True)
        log.close()
        self.wait_for(lambda: self.master_pid() == self.master_proc.pid, UP_TIMEOUT_S, 'the master did not start')

    def kill_master(self):
        self.master_proc.kill()
        self.master_proc.wait()

    def master(self):
        return xmlrpc.client.ServerProxy(self.uri)

    def master_pid(self):
        try:
            code, _, pid = self.master().getPid(CALLER)
            return pid if code == 1 else None
        except OSError:
            return None

    def output(self):
        self.launch_log.flush()
        self.launch_log.seek(0)
        return re.sub(r'\x1b\[[0-9;]*m', '', self.launch_log.read())

    def wait_for(self, condition, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if self.launch_proc is not None and self.launch_proc.poll() is not None:
                raise AssertionError('%s: the launch ended (%s):\n%s' % (what, self.launch_proc.returncode,
                                                                       self.output()[-4000:]))
            result = condition()
            if result:
                return result
            time.sleep(0.1)  # polling the condition, with a deadline
        raise AssertionError('%s within %g s:\n%s' % (what, timeout, self.output()[-4000:]))

    def state(self):
        """(publishers, subscribers, services): {name: set of nodes}, or None without a master."""
        try:
            code, _, (pubs, subs, srvs) = self.master().getSystemState(CALLER)
        except OSError:
            return None
        return tuple({name: set(nodes) for name, nodes in part} for part in (pubs, subs, srvs))

    def topic_types(self):
        code, _, types = self.master().getTopicTypes(CALLER)
        return dict(types)

    def ros(self, *command, timeout=30):
        return subprocess.run(list(command), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=self.env,
                              timeout=timeout, universal_newlines=True)

    def close(self):
        stop(self.launch_proc)
        stop(self.master_proc, signal.SIGTERM)
        if self.launch_proc is not None:
            self.launch_log.close()
        shutil.rmtree(self.home, ignore_errors=True)


PUB, SUB, SRV = 0, 1, 2


class MasterRestart(unittest.TestCase):
    @staticmethod
    def registered(suite, expected):
        """A condition: the master lists every (PUB|SUB|SRV, name, node) of expected."""
        def check():
            state = suite.state()
            return state is not None and all(node in state[part].get(name, ()) for part, name, node in expected)
        return check

    def run_suite(self, launch, expected, watches, topic, service):
        """launch: the roslaunch arguments; expected: the registrations; watches: {node: the number of
        MasterWatch::instance() calls in its process}; then a new subscriber of topic, a call of service."""
        suite = Suite(*launch)
        self.addCleanup(suite.close)
        suite.wait_for(self.registered(suite, expected), UP_TIMEOUT_S, 'the suite did not register')
        # Every instance() call logs this once it has read the process's services from the master.
        watching = 'watching the ROS master at %s' % suite.uri
        for node, calls in watches.items():
            suite.wait_for(lambda: suite.output().count('%s: %s' % (node, watching)) >= calls, UP_TIMEOUT_S,
                           '%s did not start its watch %d times' % (node, calls))
        gone = 'the ROS master at %s is gone' % suite.uri
        back = 're-registered with the restarted master at %s' % suite.uri
        self.assertNotIn(gone, suite.output())

        suite.kill_master()
        killed = time.monotonic()
        for node in watches:
            suite.wait_for(lambda: '%s: %s' % (node, gone) in suite.output(), WATCH_TIMEOUT_S,
                           '%s did not report the lost master' % node)
        reported = time.monotonic()

        suite.start_master()
        restarted = time.monotonic()
        suite.wait_for(self.registered(suite, expected), WATCH_TIMEOUT_S,
                       'the suite did not register with the restarted master')
        print('master killed -> every node reported it: %.2f s; master up again -> every registration back: %.2f s'
              % (reported - killed, time.monotonic() - restarted))
        for node in watches:
            suite.wait_for(lambda: '%s: %s' % (node, back) in suite.output(), WATCH_TIMEOUT_S,
                           '%s did not say it re-registered' % node)
        out = suite.output()
        for node in watches:  # once per process, not per nodelet
            self.assertEqual(out.count('%s: %s' % (node, gone)), 1, out[-4000:])
        types = suite.topic_types()
        self.assertEqual(types.get('/joint_states'), 'sensor_msgs/JointState')
        self.assertEqual(types.get('/walker/hip_torque'), 'walker_msgs/HipTorque')

        # A new subscriber connects through the new master; a service call reaches its node.
        echo = suite.ros('rostopic', 'echo', '-n', '1', '--noarr', topic)
        self.assertEqual(echo.returncode, 0, echo.stdout)
        self.assertIn('header:', echo.stdout)
        call = suite.ros('rosservice', 'call', service)
        self.assertEqual(call.returncode, 0, call.stdout)
        self.assertIn('success: True', call.stdout)
        # The old connections still carry the loop: the controller answers the joint states.
        answer = suite.ros('rostopic', 'echo', '-n', '1', '/walker/hip_torque')
        self.assertEqual(answer.returncode, 0, answer.stdout)

        # A master killed and started again at once (often within one check: a new pid, no
        # failed check between): the registrations come back as well.
        suite.kill_master()
        suite.start_master()
        suite.wait_for(self.registered(suite, expected), WATCH_TIMEOUT_S,
                       'the suite did not register with the master restarted at once')
        for node in watches:
            suite.wait_for(lambda: suite.output().count('%s: %s' % (node, back)) >= 2, WATCH_TIMEOUT_S,
                           '%s did not say it re-registered the second time' % node)
        out = suite.output()
        print('second restart: %s' % ', '.join(
            '%s %s' % (node, 'saw the master gone' if out.count('%s: %s' % (node, gone)) == 2 else
                       'saw a new pid' if '%s: the ROS master at %s was restarted' % (node, suite.uri) in out else '?')
            for node in watches))
        print(out[-3000:])

    @staticmethod
    def simulation(sim, control):
        return [
            (PUB, '/joint_states', sim), (PUB, '/walker/state', sim), (SUB, '/walker/hip_torque', sim),
            (SRV, '/walker/reset', sim), (SRV, '/walker/pause', sim), (SRV, '/walker/resume', sim),
            (PUB, '/walker/hip_torque', control), (SUB, '/joint_states', control),
            (SRV, '/walker_control/set_parameters', control),
        ]

    def test_processes(self):
        self.run_suite(['walker_sim', 'walker_sim.launch', 'rviz:=false', 'rsp:=false'],
                       self.simulation('/walker_sim', '/walker_control'),
                       {'/walker_sim': 1, '/walker_control': 1}, '/joint_states', '/walker/pause')

    def test_nodelets(self):
        # The simulator and the controller in one manager: one watch, two instance() calls.
        self.run_suite(['walker_sim', 'walker_sim.launch', 'rviz:=false', 'rsp:=false', 'nodelets:=true'],
                       self.simulation('/walker_manager', '/walker_manager'),
                       {'/walker_manager': 2}, '/joint_states', '/walker/pause')

    def test_driver_and_emulator(self):
        self.run_suite(['walker_launch', 'hardware.launch', 'emulated:=true', 'model:=uniform'], [
            (PUB, '/joint_states', '/walker_driver'), (SUB, '/walker/hip_torque', '/walker_driver'),
            (SRV, '/walker_driver/enable', '/walker_driver'), (SRV, '/walker_driver/estop', '/walker_driver'),
            (PUB, '/walker_emulator/ground_truth', '/walker_emulator'),
            (SRV, '/walker_emulator/stall', '/walker_emulator'),
            (PUB, '/walker/hip_torque', '/walker_control'), (SUB, '/joint_states', '/walker_control'),
        ], {'/walker_driver': 1, '/walker_emulator': 1, '/walker_control': 1},
            '/walker_emulator/ground_truth', '/walker_driver/enable')


if __name__ == '__main__':
    rosunit.unitrun('walker_launch', 'master_restart', MasterRestart, sys.argv)

#!/usr/bin/python3
"""rostest node: walker_demo listens on loopback only. With its defaults (no ROS_IP, no
ROS_HOSTNAME; a master of its own on a free port of 127.0.0.1), every listening TCP socket and
every UDP socket of every process of the demo (roslaunch, rosmaster, rosout, every node) is on
127.0.0.0/8 or ::1: the roscpp nodes' XML-RPC servers too, which ROS_IP alone leaves on 0.0.0.0.
The nodes still talk (walker_state_publisher's /joint_states subscription is connected), and Ctrl-C
stops the whole tree. As processes with a recorder, as nodelets, and with rviz (under Xvfb)."""
import os
import shutil
import subprocess
import sys
import unittest

import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import demo_sockets  # noqa: E402


class DemoLoopback(unittest.TestCase):
    def check(self, *args, **env):
        args = ['mode:=realtime', 'duration:=300'] + list(args)
        with demo_sockets.Demo(args, **env) as demo:
            try:
                # The simulator publishes /joint_states from its own node, or from the manager's.
                publisher = '/walker_manager' if 'nodelets:=true' in args else '/walker_sim'
                connected = demo_sockets.wait_for_outbound(demo.nodes[publisher][0], '/joint_states',
                                                           '/walker_state_publisher')
                sockets = demo.sockets
                print('walker_demo %s: %d processes, %d listening sockets:\n%s'
                      % (' '.join(args), len(demo.tree), len(sockets), demo_sockets.describe(sockets)))
                exposed = [s for s in sockets if not demo_sockets.is_loopback(s['address'])]
                if exposed:
                    self.fail('walker_demo %s listens beyond loopback:\n%s\nall sockets:\n%s'
                              % (' '.join(args), demo_sockets.describe(exposed), demo_sockets.describe(sockets)))
                node_pids = set(pid for _, pid in demo.nodes.values())
                self.assertTrue(node_pids <= set(demo.tree), 'nodes %s outside the tree %s' % (demo.nodes, demo.tree))
                # Non-vacuous: a TCP listener in every node process (XML-RPC), the master's port,
                # roslaunch's server.
                tcp = [s for s in sockets if s['proto'].startswith('tcp')]
                for pid in node_pids:
                    self.assertTrue(any(s['pid'] == pid for s in tcp), 'no listening socket of pid %d found' % pid)
                self.assertIn(demo.port, [s['port'] for s in tcp], 'the master port %d is not in the list' % demo.port)
                self.assertTrue(connected, 'walker_state_publisher never got its /joint_states connection:\n' + demo.log())
            finally:
                code, left = demo.stop()
            self.assertEqual(left, [], 'processes left after Ctrl-C: %s' % left)
            self.assertEqual(code, 0, 'walker_demo ended with %s:\n%s' % (code, demo.log()))
            shutil.rmtree(demo.home, ignore_errors=True)

    def test_processes_with_recorder(self):
        self.check('rviz:=false', 'record:=true')

    def test_nodelets(self):
        self.check('rviz:=false', 'nodelets:=true')

    def test_rviz(self):
        if not shutil.which('Xvfb'):
            self.skipTest('no Xvfb')
        read_fd, write_fd = os.pipe()
        xvfb = subprocess.Popen(['Xvfb', '-displayfd', str(write_fd), '-screen', '0', '640x480x24', '-nolisten', 'tcp'],
                                pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write_fd)
        try:
            with os.fdopen(read_fd) as f:
                display = f.readline().strip()
            self.assertTrue(display, 'Xvfb did not start')
            self.check('rviz:=true', DISPLAY=':' + display, LIBGL_ALWAYS_SOFTWARE='1')
        finally:
            xvfb.terminate()
            xvfb.wait(timeout=10)


if __name__ == '__main__':
    rostest.rosrun('walker_sim', 'demo_loopback', DemoLoopback, sys.argv)

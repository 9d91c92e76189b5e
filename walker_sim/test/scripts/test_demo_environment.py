#!/usr/bin/python3
"""walker_demo on network settings it cannot serve: an IPv6 ROS_IP (::1 listed as loopback before,
then "Unable to contact my own server") or ROS_MASTER_URI is refused with one line naming the
variable and its value, exit status 2, before roslaunch starts anything. No master: rosunit runs
it (catkin's run_tests)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rosunit

PKG = 'walker_sim'
HERE = os.path.dirname(os.path.abspath(__file__))
DEMO = os.path.join(HERE, '..', '..', 'scripts', 'walker_demo')


class DemoEnvironment(unittest.TestCase):
    def setUp(self):
        self.home = tempfile.mkdtemp(prefix='walker_demo_environment_')
        self.env = dict(os.environ, ROS_HOME=self.home, ROS_LOG_DIR=os.path.join(self.home, 'log'),
                        PATH='/usr/bin:' + os.environ.get('PATH', ''))
        for name in ('ROS_IP', 'ROS_HOSTNAME', 'ROS_MASTER_URI', 'ROS_IPV6'):
            self.env.pop(name, None)

    def tearDown(self):
        shutil.rmtree(self.home, ignore_errors=True)

    def demo(self, **env):
        # A regression that starts the demo ends with duration:= (or the timeout): it fails too.
        p = subprocess.run([DEMO, 'mode:=lockstep', 'duration:=1', 'rviz:=false'], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, env=dict(self.env, **env), timeout=120, universal_newlines=True)
        print('== walker_demo with %s: exit %d\n%s%s' % (env, p.returncode, p.stderr, p.stdout[-2000:]))
        return p

    def test_ipv6_addresses_are_refused_before_anything_starts(self):
        for env, line in (
                ({'ROS_IP': '::1'}, 'walker_demo: ROS_IP=::1 is an IPv6 address, on which roslaunch cannot reach '
                                    'its own server: use an IPv4 one (loopback: 127.0.0.1)'),
                ({'ROS_IP': 'fd00::2'}, 'walker_demo: ROS_IP=fd00::2 is an IPv6 address'),
                ({'ROS_IP': '::1', 'ROS_IPV6': 'on', 'ROS_MASTER_URI': 'http://[::1]:11311'},
                 'walker_demo: ROS_IP=::1 is an IPv6 address'),
                ({'ROS_MASTER_URI': 'http://[::1]:11311'},
                 'walker_demo: ROS_MASTER_URI=http://[::1]:11311 is on an IPv6 address, which roslaunch cannot '
                 'serve: use an IPv4 one (http://127.0.0.1:11311)')):
            with self.subTest(env=env):
                p = self.demo(**env)
                self.assertEqual(p.returncode, 2)
                self.assertEqual(p.stdout, '')
                self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
                self.assertTrue(p.stderr.startswith(line), p.stderr)
                self.assertFalse(os.path.exists(os.path.join(self.home, 'log')), 'roslaunch started')


if __name__ == '__main__':
    rosunit.unitrun(PKG, 'demo_environment', DemoEnvironment, sys.argv)

#!/usr/bin/python3
"""Python unittest (rosunit, no master): model:= with a value that is not a walker model ends
every launch file that takes it in one line that names the argument and the allowed values, with
a non-zero exit and nothing started; robot and uniform still load."""
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import unittest

import rosunit

LAUNCH_FILES = [
    ('walker_sim', 'walker_sim.launch'),
    ('walker_control', 'common.launch'),
    ('walker_launch', 'hardware.launch'),
    ('walker_driver', 'hardware.launch'),
    ('walker_emulator', 'hardware.launch'),
    ('walker_description', 'load.launch'),
    ('walker_description', 'display.launch'),
]
EXPECTED = ('model:=nonexistent is not a walker model: use model:=robot (urdf/walker.urdf, Table 2), '
            'model:=uniform (urdf/walker_uniform.urdf, Table 1) or model:=identified '
            '(urdf/walker_identified.urdf, fitted to Section 5.3)')


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


class BadModel(unittest.TestCase):
    def setUp(self):
        self.home = tempfile.mkdtemp(prefix='walker_bad_model_')
        self.port = free_port()
        self.env = dict(os.environ, ROS_HOME=self.home, ROS_LOG_DIR=os.path.join(self.home, 'log'),
                        ROS_IP='127.0.0.1', ROS_MASTER_URI='http://127.0.0.1:%d' % self.port)
        self.env.pop('ROS_HOSTNAME', None)

    def tearDown(self):
        shutil.rmtree(self.home, ignore_errors=True)

    def roslaunch(self, *args):
        # A regression that starts the launch would run until the timeout: that fails too.
        p = subprocess.run(['roslaunch', '-p', str(self.port)] + list(args), stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, env=self.env, timeout=60, universal_newlines=True)
        return p.returncode, p.stdout

    def test_bad_model_is_one_line(self):
        for pkg, launch_file in LAUNCH_FILES:
            with self.subTest(launch=launch_file):
                code, out = self.roslaunch(pkg, launch_file, 'model:=nonexistent', 'rviz:=false')
                print('== roslaunch %s %s model:=nonexistent: exit %d\n%s' % (pkg, launch_file, code, out))
                self.assertNotEqual(code, 0, 'roslaunch %s exited 0 with model:=nonexistent' % launch_file)
                self.assertNotIn('Traceback', out, '%s: a traceback instead of one line' % launch_file)
                lines = [line for line in out.splitlines() if 'nonexistent' in line]
                self.assertEqual(len(lines), 1, '%s: not one line naming model:=nonexistent:\n%s' % (launch_file, out))
                self.assertIn(EXPECTED, lines[0])
                self.assertNotIn('auto-starting new master', out, '%s started a master' % launch_file)

    def test_every_model_loads(self):
        for pkg, launch_file in LAUNCH_FILES:
            for model in ('robot', 'uniform', 'identified'):
                with self.subTest(launch=launch_file, model=model):
                    code, out = self.roslaunch('--nodes', pkg, launch_file, 'model:=' + model)
                    self.assertEqual(code, 0, '%s model:=%s does not load:\n%s' % (launch_file, model, out))


if __name__ == '__main__':
    rosunit.unitrun('walker_launch', 'bad_model', BadModel, sys.argv)

#!/usr/bin/python3
"""check_urdf (liburdfdom-tools) accepts the three URDFs and finds the tree of docs/conventions.md."""

import os
import subprocess
import unittest

import rosunit

PKG = 'walker_description'
URDF_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'urdf')


class CheckUrdfTest(unittest.TestCase):

    def check(self, file_name, robot_name):
        path = os.path.join(URDF_DIR, file_name)
        proc = subprocess.run(['check_urdf', path], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, universal_newlines=True, timeout=60)
        print(proc.stdout)
        self.assertEqual(proc.returncode, 0, 'check_urdf %s failed:\n%s' % (path, proc.stdout))
        self.assertIn('Successfully Parsed XML', proc.stdout)
        self.assertIn('robot name is: %s' % robot_name, proc.stdout)
        self.assertIn('root Link: base_link has 3 child(ren)', proc.stdout)
        for link in ('inner_thigh', 'inner_shank', 'inner_foot',
                     'outer_left_thigh', 'outer_left_shank', 'outer_left_foot',
                     'outer_right_thigh', 'outer_right_shank', 'outer_right_foot'):
            self.assertIn('):  %s\n' % link, proc.stdout)

    def test_walker_urdf(self):
        self.check('walker.urdf', 'walker')

    def test_walker_uniform_urdf(self):
        self.check('walker_uniform.urdf', 'walker_uniform')

    def test_walker_identified_urdf(self):
        self.check('walker_identified.urdf', 'walker_identified')


if __name__ == '__main__':
    rosunit.unitrun(PKG, 'check_urdf', CheckUrdfTest)

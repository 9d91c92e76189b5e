#!/usr/bin/python3
"""The six network-namespace tests (walker_ros_utils' walker_firewall, this package's demo_netns)
where `ip netns add` is refused, as in a container or chroot whose root is not a mount point or
without CAP_SYS_ADMIN (here: an `ip` on PATH that refuses it with iproute2's message and passes
everything else to the real one): one line "needs network namespaces: ...", each test skipped
with that reason in its JUnit file, exit status 0; under CI=true they fail instead. No master:
rosunit runs it (catkin's run_tests)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

import rospkg
import rosunit

PKG = 'walker_sim'
PYTHON = '/usr/bin/python3'
REFUSAL = 'mount --make-shared /run/netns failed: Operation not permitted'
STUB_IP = r'''#!/bin/sh
if [ "$1" = netns ] && [ "$2" = add ]; then
  echo "%s" >&2
  exit 1
fi
exec %s "$@"
'''


def libexec(package, name):
    return subprocess.run(['catkin_find', '--first-only', '--libexec', package, name], stdout=subprocess.PIPE,
                          universal_newlines=True, check=True).stdout.strip()


class NetworkNamespaceSkips(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='walker_netns_skips_')
        bin_dir = os.path.join(self.dir, 'bin')
        os.mkdir(bin_dir)
        real_ip = shutil.which('ip') or '/usr/sbin/ip'
        with open(os.path.join(bin_dir, 'ip'), 'w') as f:
            f.write(STUB_IP % (REFUSAL, real_ip))
        os.chmod(os.path.join(bin_dir, 'ip'), 0o755)
        self.env = dict(os.environ, PATH=bin_dir + ':/usr/sbin:/usr/bin:' + os.environ.get('PATH', ''),
                        ROS_HOME=self.dir, ROS_LOG_DIR=os.path.join(self.dir, 'log'))
        self.env.pop('CI', None)
        rp = rospkg.RosPack()
        self.tests = {
            'walker_firewall': ([PYTHON, os.path.join(rp.get_path('walker_ros_utils'), 'test', 'walker_firewall_test.py'),
                                 '--library=' + libexec('walker_ros_utils', 'libwalker_bind.so')], 4),
            'demo_netns': ([PYTHON, os.path.join(rp.get_path(PKG), 'test', 'ros', 'test_demo_netns.py')], 2),
        }

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def run_test(self, name, **env):
        cmd, _ = self.tests[name]
        xml = os.path.join(self.dir, '%s.xml' % name)
        p = subprocess.run(cmd + ['--gtest_output=xml:' + xml], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           env=dict(self.env, **env), timeout=120, universal_newlines=True)
        print('== %s %s: exit %d\n%s%s' % (name, env, p.returncode, p.stderr, p.stdout[-1500:]))
        return p, ET.parse(xml).getroot()

    def expected_reason(self):
        if os.geteuid() != 0:
            return 'needs network namespaces: root, to make them with ip netns'
        return 'needs network namespaces: `ip netns add` failed (exit 1): ' + REFUSAL

    def test_skipped_with_one_line_where_namespaces_cannot_be_made(self):
        for name, (_, count) in self.tests.items():
            with self.subTest(test=name):
                p, suite = self.run_test(name)
                self.assertEqual(p.returncode, 0)
                lines = [line for line in p.stderr.splitlines() if 'needs network namespaces' in line]
                self.assertEqual(len(lines), 1, p.stderr)
                self.assertTrue(lines[0].startswith(self.expected_reason()), lines[0])
                self.assertNotIn('Traceback', p.stderr + p.stdout)
                self.assertEqual(suite.get('skipped'), str(count))
                cases = list(suite.iter('testcase'))
                self.assertEqual(len(cases), count)
                for case in cases:
                    skipped = case.find('skipped')
                    self.assertIsNotNone(skipped, case.get('name'))
                    self.assertEqual(skipped.get('message'), lines[0])

    def test_under_ci_they_fail_instead(self):
        for name in self.tests:
            with self.subTest(test=name):
                p, suite = self.run_test(name, CI='true')
                self.assertNotEqual(p.returncode, 0)
                self.assertEqual(suite.get('errors'), '1')
                self.assertIsNone(suite.get('skipped'))
                lines = [line for line in p.stderr.splitlines() if 'needs network namespaces' in line]
                self.assertEqual(len(lines), 1, p.stderr)
                self.assertTrue(lines[0].startswith(self.expected_reason()), lines[0])
                self.assertTrue(lines[0].endswith(' (CI=true: these tests must run here)'), lines[0])


if __name__ == '__main__':
    rosunit.unitrun(PKG, 'network_namespace_skips', NetworkNamespaceSkips, sys.argv)

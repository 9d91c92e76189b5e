#!/usr/bin/python3
"""walker_bag_report on bad input files and outputs: each is one line on stderr naming the file and
what is wrong (an unindexed bag: that `rosbag reindex` can repair it), a non-zero exit status,
nothing on stdout but, with --json, one JSON object {"error", "file"}, and no plot, temporary file
or directory left behind. The bags are made here with the rosbag API: a good one (2 s of
/joint_states and /walker/hip_torque at 1 kHz), the same cut short, an empty file, a text file, a
directory, a std_msgs/String on /joint_states, a JointState with fewer positions than names, with
a non-finite value, stamped before the one before it, whose counts claim more than its bytes (the
report's peak memory measured), and damaged copies of the good bag; an --urdf that is a FIFO, a
directory, no file or too large; --skip-steps below 0. No master, no node: rosunit runs it
(catkin's run_tests)."""

import contextlib
import errno
import importlib.machinery
import io
import json
import os
import struct
import subprocess
import sys
import types

import rosbag
import rospy
import rosunit
import bag_report_support
from bag_report_support import REPORT, BagReportTestCase, run_report, write_bag
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from walker_msgs.conventions import JOINT_NAMES
from walker_msgs.msg import HipTorque

PKG = 'walker_analysis'
# REPORT: the script under test (WALKER_BAG_REPORT: another copy, e.g. an older one, to see these
# fail; bag_report_support.py).
PYTHON = '/usr/bin/python3'
# Runs argv[1:] with its output discarded and prints its peak resident memory (KiB).
PEAK_RSS = r'''
import os, sys
pid = os.fork()
if pid == 0:
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.dup2(null, 2)
    os.execv(sys.argv[1], sys.argv[1:])
print(os.wait4(pid, 0)[2].ru_maxrss)
'''
PNGS = ('joint_angles.png', 'theta3_phase_plane.png', 'hip_torque.png', 'stick_figure.png')


def joint_state(i, positions=3, frame_id=''):
    return bag_report_support.joint_state(i, [0.1 * i, 0.2, -0.3][:positions], [1.0, 0.0, -1.0],
                                          [0.5, 0.0, 0.0], frame_id)


def good_messages(n=2000, frame_id=lambda i: ''):
    out = []
    for i in range(n):
        out.append(('/joint_states', joint_state(i, frame_id=frame_id(i))))
        cmd = HipTorque(torque_nm=0.5)
        cmd.header.stamp = rospy.Time(1, i * 1000000)
        out.append(('/walker/hip_torque', cmd))
    return out


class BagReportErrors(BagReportTestCase):
    TEMP_PREFIX = 'walker_bag_report_test_'

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.good = os.path.join(cls.dir, 'good.bag')
        write_bag(cls.good, good_messages())

    def run_report(self, *args, timeout=120):
        return run_report(args, timeout=timeout)

    def assert_fails(self, bag, *words, out_args=None, file=None):
        """The report on bag fails as one line naming file (default: bag) and each of words, both
        as text (nothing on stdout) and with --json (one JSON object on stdout); it writes nothing."""
        file = file or bag
        out = self.path('out_' + os.path.basename(bag))
        args = out_args if out_args is not None else ['--out', out]
        for as_json in (False, True):
            p = self.run_report(bag, *(args + (['--json'] if as_json else [])))
            self.assertNotEqual(p.returncode, 0)
            self.assertNotIn('Traceback', p.stderr)
            lines = p.stderr.splitlines()
            self.assertEqual(len(lines), 1, p.stderr)
            self.assertTrue(lines[0].startswith('walker_bag_report: %s: ' % file), lines[0])
            for w in words:
                self.assertIn(w, lines[0])
            if as_json:
                self.assertEqual(len(p.stdout.splitlines()), 1, p.stdout)
                obj = json.loads(p.stdout)
                self.assertEqual(obj['file'], file)
                self.assertEqual('walker_bag_report: %s: %s' % (file, obj['error']), lines[0])
            else:
                self.assertEqual(p.stdout, '')
        if out_args is None:
            self.assertFalse(os.path.exists(out), 'the report left %s' % out)
        return lines[0]

    def test_good_bag_writes_four_plots_and_no_temporary_file(self):
        out = self.path('good_report')
        p = self.run_report(self.good, '--json', '--out', out)
        self.assertEqual(p.returncode, 0, p.stderr)
        m = json.loads(p.stdout)
        self.assertEqual(m['joint_states'], 2000)
        self.assertEqual(m['commands'], 2000)
        self.assertEqual(sorted(os.listdir(out)), sorted(PNGS))
        self.assertEqual(m['plots'], sorted(os.path.join(out, f) for f in PNGS))
        for f in PNGS:
            with open(os.path.join(out, f), 'rb') as png:
                self.assertEqual(png.read(8), b'\x89PNG\r\n\x1a\n', f)

    def test_per_message_decoding_gives_the_same_metrics(self):
        # One header.frame_id that differs: the messages no longer share one layout, and the
        # report decodes them one by one instead of as one array. The metrics are the same.
        odd = self.path('odd_frame.bag')
        write_bag(odd, good_messages(frame_id=lambda i: 'base_link' if i == 1000 else ''))
        a = self.run_report(self.good, '--json', '--no-plots')
        b = self.run_report(odd, '--json', '--no-plots')
        self.assertEqual(a.returncode, 0, a.stderr)
        self.assertEqual(b.returncode, 0, b.stderr)
        ma, mb = json.loads(a.stdout), json.loads(b.stdout)
        self.assertEqual(ma.pop('provenance')['bag']['path'], self.good)  # the one difference
        self.assertEqual(mb.pop('provenance')['bag']['path'], odd)
        self.assertEqual(ma, mb)

    def test_empty_file(self):
        bag = self.path('empty.bag')
        open(bag, 'w').close()
        self.assert_fails(bag, 'empty file')

    def test_text_file(self):
        bag = self.path('notes.bag')
        with open(bag, 'w') as f:
            f.write('this is not a bag\n' * 10)
        self.assert_fails(bag, 'not a bag file')

    def test_directory(self):
        bag = self.path('dir.bag')
        os.mkdir(bag)
        self.assert_fails(bag, 'is a directory')

    def test_truncated_bag(self):
        with open(self.good, 'rb') as f:
            data = f.read()
        for name, size in (('cut_in_half.bag', len(data) // 2), ('cut_in_index.bag', len(data) - 100)):
            bag = self.path(name)
            with open(bag, 'wb') as f:
                f.write(data[:size])
            self.assert_fails(bag, 'unindexed bag', 'rosbag reindex %s' % bag)

    def test_wrong_message_type(self):
        bag = self.path('string_joint_states.bag')
        write_bag(bag, [('/joint_states', String(data='hip 0.1'))] * 3)
        line = self.assert_fails(bag, '/joint_states', 'message #1', 'bag time 1.000000 s', 'std_msgs/String',
                                 'sensor_msgs/JointState')
        self.assertNotIn('unexpected', line)

    def test_fewer_positions_than_names(self):
        bag = self.path('two_positions.bag')
        messages = good_messages(n=100)
        messages[2 * 40] = ('/joint_states', joint_state(40, positions=2))
        write_bag(bag, messages)
        # The 41st /joint_states message, written at 1 s + 80 ms.
        self.assert_fails(bag, '/joint_states', 'message #41', 'bag time 1.080000 s', '2 positions for 3 names')

    def test_non_finite_values(self):
        # Message #41 (1 s + 80 ms) with a NaN position, an infinite velocity or effort: as one
        # array (every message of one layout) and message by message (one frame_id differs).
        for field, joint, value in (('position', 0, float('nan')), ('velocity', 2, float('inf')),
                                    ('effort', 1, -float('inf'))):
            for frame_id in (lambda i: '', lambda i: 'odd' if i == 7 else ''):
                with self.subTest(field=field, layout='one' if frame_id(7) == '' else 'several'):
                    bag = self.path('non_finite_%s.bag' % field)
                    messages = good_messages(n=100, frame_id=frame_id)
                    m = messages[2 * 40][1]
                    values = list(getattr(m, field))
                    values[joint] = value
                    setattr(m, field, values)
                    write_bag(bag, messages)
                    self.assert_fails(bag, '/joint_states message #41 (bag time 1.080000 s) has a non-finite %s of %s (%r)'
                                      % (field, JOINT_NAMES[joint], value))

    def test_time_running_backwards(self):
        # Message #41 stamped 13 ms before message #40 (the bag's own times still go forward).
        bag = self.path('backwards.bag')
        messages = good_messages(n=100)
        messages[2 * 40][1].header.stamp = rospy.Time(1, 26 * 1000000)
        write_bag(bag, messages)
        self.assert_fails(bag, '/joint_states message #41 (bag time 1.080000 s) is stamped 1.026000 s, '
                          '0.013000 s before message #40: its time runs backwards')

    def test_declared_counts_beyond_the_message(self):
        # JointStates whose counts claim far more than their bytes: 125,000,000 positions in 59
        # bytes (1 GB as float64), 2^25 names in 20 bytes, 536,870,913 positions in 75 bytes
        # (8 x n is 8 in 32 bits). Each alone (one array decode) and as message #3 of good ones
        # (message by message): one line naming the message and the count, and the report's
        # peak memory stays within 16 MiB of its peak on a good bag of 2000 messages.
        names = b''.join(struct.pack('<I', len(n)) + n.encode() for n in JOINT_NAMES)
        header = struct.pack('<IIII', 7, 1, 2000000, 0)
        crafted = {
            'positions_1e9_bytes': (header + struct.pack('<I', 3) + names + struct.pack('<I', 125000000),
                                    'declares 125000000 positions, which need 1000000000 bytes, where 0 of its 59 bytes are left'),
            'names_2_25': (header + struct.pack('<I', 2 ** 25),
                           'declares 33554432 names, which need at least 134217728 bytes, where 0 of its 20 bytes are left'),
            'positions_wrapping': (header + struct.pack('<I', 3) + names + struct.pack('<Idd', 536870913, 0.1, 0.2),
                                   'declares 536870913 positions, which need 4294967304 bytes, where 16 of its 75 bytes are left'),
        }
        sizes = {'positions_1e9_bytes': 59, 'names_2_25': 20, 'positions_wrapping': 75}
        good_rss = self.peak_rss_kib(self.good)
        for name, (data, what) in crafted.items():
            self.assertEqual(len(data), sizes[name])
            for alone in (True, False):
                with self.subTest(message=name, alone=alone):
                    bag = self.path('%s_%s.bag' % (name, 'alone' if alone else 'third'))
                    good = [] if alone else good_messages(n=5)
                    with rosbag.Bag(bag, 'w') as b:
                        for k, (topic, msg) in enumerate(good[:4]):
                            b.write(topic, msg, rospy.Time(1, k * 1000000))
                        b.write('/joint_states', ('sensor_msgs/JointState', data, JointState._md5sum, JointState),
                                rospy.Time(1, 4 * 1000000), raw=True)
                        for k, (topic, msg) in enumerate(good[4:]):
                            b.write(topic, msg, rospy.Time(1, (5 + k) * 1000000))
                    number = 1 if alone else 3
                    self.assert_fails(bag, '/joint_states message #%d (bag time 1.004000 s) %s' % (number, what))
                    rss = self.peak_rss_kib(bag)
                    print('[ MEASURED ] %s: peak RSS %d KiB (a good 2000-message bag: %d KiB)' % (bag, rss, good_rss))
                    self.assertLess(rss, good_rss + 16 * 1024)

    def peak_rss_kib(self, bag):
        """The report's peak resident memory (KiB) on bag (--no-plots): its ru_maxrss (wait4),
        started by a small process of its own (a child's maxrss starts at its parent's resident
        size at the fork, which this test's process would exceed)."""
        p = subprocess.run([PYTHON, '-c', PEAK_RSS, REPORT, bag, '--no-plots'], stdout=subprocess.PIPE,
                           universal_newlines=True, timeout=120, check=True)
        return int(p.stdout)

    def test_bad_urdf(self):
        # --urdf that is a FIFO (reading it would wait for a writer for ever), a directory, no
        # file, or larger than 1 MiB: refused before the bag is read (exit 2 for no such file).
        fifo = self.path('urdf_fifo')
        os.mkfifo(fifo)
        big = self.path('big.urdf')
        with open(big, 'w') as f:
            f.write('<robot name="big">' + ' ' * (1 << 20) + '</robot>')
        for urdf, what, status in ((fifo, 'is a FIFO, not a URDF file (--urdf)', 1),
                                   (self.dir, 'is a directory, not a URDF file (--urdf)', 1),
                                   (self.path('none.urdf'), 'no such file (--urdf)', 2),
                                   (big, 'is larger than 1 MiB: not a URDF (--urdf)', 1)):
            with self.subTest(urdf=urdf):
                out = self.path('urdf_out')
                p = self.run_report(self.good, '--urdf', urdf, '--out', out, timeout=30)
                self.assertEqual(p.returncode, status)
                self.assertEqual(p.stderr, 'walker_bag_report: %s: %s\n' % (urdf, what))
                self.assertEqual(p.stdout, '')
                self.assertFalse(os.path.exists(out))

    def test_negative_skip_steps(self):
        for value, what in (('-5', '-5: the steps to skip are 0 or more'), ('x', "'x' is not a whole number of steps")):
            for as_json in (False, True):
                with self.subTest(value=value, json=as_json):
                    p = self.run_report(self.good, '--no-plots', '--skip-steps', value, *(['--json'] if as_json else []))
                    self.assertEqual(p.returncode, 2)
                    self.assertEqual(p.stderr, 'walker_bag_report: error: argument --skip-steps: %s (--help: the usage)\n'
                                     % what)
                    if as_json:
                        self.assertEqual(json.loads(p.stdout), {'error': 'argument --skip-steps: ' + what, 'file': None})
                    else:
                        self.assertEqual(p.stdout, '')

    def test_unwritable_out(self):
        # Tests run as root, whom file modes do not stop: /proc refuses a directory, and a path
        # under a regular file cannot be one.
        self.assert_fails(self.good, 'cannot make the output directory', out_args=['--out', '/proc/walker'],
                          file='/proc/walker')
        self.assertFalse(os.path.exists('/proc/walker'))
        under_file = os.path.join(self.good, 'plots')
        self.assert_fails(self.good, 'is a file, not a directory', out_args=['--out', under_file], file=under_file)

    def test_no_half_written_plots(self):
        # A plot's name taken by a directory: the report fails and leaves neither a PNG nor a
        # temporary file in --out.
        out = self.path('taken_report')
        os.makedirs(os.path.join(out, 'hip_torque.png'))
        self.assert_fails(self.good, 'is a directory', out_args=['--out', out],
                          file=os.path.join(out, 'hip_torque.png'))
        self.assertEqual(os.listdir(out), ['hip_torque.png'])

    def test_plot_failing_half_way_leaves_nothing(self):
        # The third plot cannot be written (a full disk): the two drawn before it are not left
        # behind, nor any temporary file; the plots of an earlier report stay as they were.
        loader = importlib.machinery.SourceFileLoader('walker_bag_report', REPORT)
        report = types.ModuleType(loader.name)
        loader.exec_module(report)
        draw = report.plot_hip_torque

        def full_disk(*args):
            fig = draw(*args)

            def savefig(*a, **kw):
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
            fig.savefig = savefig
            return fig
        report.plot_hip_torque = full_disk
        earlier = self.path('earlier_report')
        os.mkdir(earlier)
        with open(os.path.join(earlier, 'joint_angles.png'), 'w') as f:
            f.write('an earlier plot')
        for out, left in ((self.path('new_report'), None), (earlier, ['joint_angles.png'])):
            stdout, stderr = io.StringIO(), io.StringIO()
            with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
                status = report.main([self.good, '--out', out, '--json'])
            print(stderr.getvalue())
            self.assertEqual(status, 1)
            self.assertEqual(stderr.getvalue(), 'walker_bag_report: %s: cannot be written: %s\n' % (
                os.path.join(out, 'hip_torque.png'), os.strerror(errno.ENOSPC)))
            self.assertEqual(json.loads(stdout.getvalue())['file'], os.path.join(out, 'hip_torque.png'))
            if left is None:
                self.assertFalse(os.path.exists(out))
            else:
                self.assertEqual(os.listdir(out), left)
        with open(os.path.join(earlier, 'joint_angles.png')) as f:
            self.assertEqual(f.read(), 'an earlier plot')

    def test_damaged_bags(self):
        # Bytes overwritten in the chunk, in a record header, in the index: each is either still
        # a readable bag (the bytes were message data) or an error of one line that names it.
        with open(self.good, 'rb') as f:
            data = f.read()
        n = len(data)
        failed = 0
        for k, (pos, fill) in enumerate(((n // 2, b'\xff'), (n // 2, b'\x00'), (n - 3000, b'\xff'),
                                         (n - 400, b'\x00'), (n - 200, b'\xff'), (200, b'\x00'))):
            bag = self.path('damaged_%d.bag' % k)
            with open(bag, 'wb') as f:
                f.write(data[:pos] + fill * 8 + data[pos + 8:])
            p = self.run_report(bag, '--no-plots')
            self.assertNotIn('Traceback', p.stderr)
            if p.returncode != 0:
                failed += 1
                self.assertEqual(len(p.stderr.splitlines()), 1, p.stderr)
                self.assertTrue(p.stderr.startswith('walker_bag_report: %s: ' % bag), p.stderr)
                self.assertNotIn('unexpected', p.stderr)
        self.assertGreater(failed, 0)


if __name__ == '__main__':
    rosunit.unitrun(PKG, 'bag_report_errors', BagReportErrors, sys.argv)

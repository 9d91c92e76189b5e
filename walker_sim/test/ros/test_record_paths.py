#!/usr/bin/python3
"""Python unittest (rosunit; each launch starts a master of its own on a free port): bag:= paths
that a shell or roslaunch would split, drop or mangle.

- A space and an apostrophe (in the directory and in the name, absolute and relative to
  ROS_HOME): a 2 s lockstep walk is recorded to exactly that path, with walker_record
  (walker_sim.launch record:=true) and with rosbag record (record.launch recorder:=rosbag beside
  walker_sim.launch); the directory then holds the bag and nothing else (no .active, no probe).
- A newline (which roslaunch drops with its argument), a directory that does not exist, one that
  takes no file (/proc), a directory where the bag would be, an unfinished BAG.active, a topic
  that is not a ROS name: roslaunch stops before it starts a master or a node, exit status 1,
  one line "walker_record: bag:=VALUE: why" (or "topics:=..."), nothing written.
- walker_record started by hand: a topic that is no ROS name or a ~bag in no directory is one
  line, exit status 2, before a bag is opened; a bag that cannot grow (a full disk) is one line
  saying where the recording is, exit status 1."""
import contextlib
import os
import resource
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import xmlrpc.client

import rosbag
import rospkg
import rosunit

PKG = 'walker_sim'
LAUNCH_DIR = os.path.join(rospkg.RosPack().get_path(PKG), 'launch')
DEVEL_BIN = subprocess.run(['catkin_find', '--first-only', '--libexec', PKG, 'walker_record'], stdout=subprocess.PIPE,
                           universal_newlines=True).stdout.strip().rsplit('/', 1)[0]
WALK = ['mode:=lockstep', 'duration:=2', 'rviz:=false']
# Each launch ends by itself (duration:=); one that does not has failed.
LAUNCH_TIMEOUT_S = 120


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def printable(s):
    return s.replace('\n', '\\n')


class RecordPaths(unittest.TestCase):
    def setUp(self):
        self.home = tempfile.mkdtemp(prefix='walker_record_paths_')
        self.ros_home = os.path.join(self.home, 'ros_home')
        os.mkdir(self.ros_home)
        os.mkdir(os.path.join(self.home, 'log'))
        self.env = dict(os.environ, ROS_HOME=self.ros_home, ROS_LOG_DIR=os.path.join(self.home, 'log'),
                        ROS_IP='127.0.0.1', PATH='/usr/bin:' + os.environ.get('PATH', ''))
        for name in ('ROS_HOSTNAME', 'ROS_MASTER_URI'):
            self.env.pop(name, None)

    def tearDown(self):
        shutil.rmtree(self.home, ignore_errors=True)

    def launch(self, recorder, *args):
        """walker_sim.launch with walker_record (record:=true), or beside record.launch with
        rosbag record; exit status and output."""
        if recorder == 'walker':
            files = [os.path.join(LAUNCH_DIR, 'walker_sim.launch'), 'record:=true']
        else:  # the simulator waits for the recorder too: the controller, rsp, rosbag record
            files = [os.path.join(LAUNCH_DIR, 'walker_sim.launch'), os.path.join(LAUNCH_DIR, 'record.launch'),
                     'recorder:=rosbag', 'start_subscribers:=3']
        cmd = ['rosrun', 'walker_ros_utils', 'walker_roslaunch', '-p', str(free_port())] + files + WALK + list(args)
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=self.env,
                           timeout=LAUNCH_TIMEOUT_S, universal_newlines=True)
        print('== %s: exit %d\n%s' % (' '.join(repr(a) for a in cmd[3:]), p.returncode, p.stdout[-3000:]))
        return p.returncode, p.stdout

    def test_spaces_and_apostrophes_are_recorded_to_exactly_that_path(self):
        cases = [('a dir', 'my run.bag'), ("it's", "o'clock"), ("a b'c", "x y'z.bag")]
        for recorder in ('walker', 'rosbag'):
            for k, (directory, name) in enumerate(cases):
                with self.subTest(recorder=recorder, directory=directory, name=name):
                    d = os.path.join(self.home, '%s_%d' % (recorder, k), directory)
                    os.makedirs(d)
                    self.expect_recorded(recorder, os.path.join(d, name), d)
            with self.subTest(recorder=recorder, relative=True):  # relative to ROS_HOME
                d = os.path.join(self.ros_home, recorder + " run's")
                os.mkdir(d)
                self.expect_recorded(recorder, os.path.join(os.path.basename(d), 'a b'), d)

    def expect_recorded(self, recorder, bag, directory):
        code, out = self.launch(recorder, 'bag:=' + bag)
        self.assertEqual(code, 0, out)
        expected = os.path.basename(bag) if bag.endswith('.bag') else os.path.basename(bag) + '.bag'
        self.assertEqual(os.listdir(directory), [expected], 'not exactly %s in %s' % (expected, directory))
        with rosbag.Bag(os.path.join(directory, expected)) as b:
            self.assertGreater(b.get_message_count(topic_filters=['/joint_states']), 100)
        self.assertEqual([f for f in os.listdir(self.ros_home) if f.endswith('.bag')], [],
                         'a bag in ROS_HOME instead')

    @staticmethod
    def entries(d):
        return sorted(f for f in os.listdir(d) if not f.startswith('rospack_cache_'))  # rosrun's

    def expect_refused(self, recorder, value, words, launch_args=None):
        """roslaunch stops before a master or node starts: exit 1, one line naming the value."""
        before = {d: self.entries(d) for d in (self.home, self.ros_home)}
        code, out = self.launch(recorder, *(launch_args or ['bag:=' + value]))
        self.assertNotEqual(code, 0, out)
        self.assertNotIn('auto-starting new master', out)
        self.assertNotIn('started with pid', out)
        self.assertNotIn('Traceback', out)
        lines = [line for line in out.splitlines() if printable(value) in line]
        self.assertEqual(len(lines), 1, 'not one line naming %r:\n%s' % (value, out))
        for w in words:
            self.assertIn(w, lines[0])
        for d, entries in before.items():
            self.assertEqual(self.entries(d), entries, 'files made in %s' % d)
        self.assertFalse([f for f in os.listdir(self.ros_home) if f.endswith('.active')])

    def test_bad_paths_are_refused_before_anything_starts(self):
        taken = os.path.join(self.home, 'taken.bag')
        os.mkdir(taken)
        unfinished = os.path.join(self.home, 'unfinished.bag')
        with open(unfinished + '.active', 'w') as f:
            f.write('half a recording')
        cases = [
            (os.path.join(self.home, 'new\nline.bag'), ['control character (\\n)', 'roslaunch ignores']),
            (os.path.join(self.home, 'no such dir', 'x.bag'), ['no such directory ' + os.path.join(self.home, 'no such dir')]),
            ('/proc/walker.bag', ['cannot write into /proc']),
            (os.path.join(self.home, 'taken'), [taken + ' is a directory, not a bag file']),
            (unfinished, [unfinished + '.active exists (a recording that did not end']),
        ]
        for recorder in ('walker', 'rosbag'):
            for value, words in cases:
                with self.subTest(recorder=recorder, bag=value):
                    self.expect_refused(recorder, value, ['walker_record: bag:=' + printable(value) + ': '] + words)
        with open(unfinished + '.active') as f:
            self.assertEqual(f.read(), 'half a recording')

    @contextlib.contextmanager
    def own_master(self):
        """A master of its own on a free port; yields the environment that reaches it."""
        port = free_port()
        env = dict(self.env, ROS_MASTER_URI='http://127.0.0.1:%d' % port, ROSCONSOLE_STDOUT_LINE_BUFFERED='1')
        master = subprocess.Popen(['rosmaster', '--core', '-p', str(port)], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, env=env, start_new_session=True)
        try:
            deadline = time.monotonic() + 60
            while True:
                try:
                    with xmlrpc.client.ServerProxy(env['ROS_MASTER_URI']) as proxy:
                        proxy.getPid('/test_record_paths')
                    break
                except OSError:
                    self.assertLess(time.monotonic(), deadline, 'the master did not start')
                    time.sleep(0.1)  # polling the master's port until it answers
            yield env
        finally:
            master.terminate()
            master.wait(timeout=30)

    def walker_record(self, env, bag, topics, preexec_fn=None):
        p = subprocess.run([os.path.join(DEVEL_BIN, 'walker_record'), '_bag:=' + bag] + topics,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, timeout=120,
                           universal_newlines=True, preexec_fn=preexec_fn)
        print('== walker_record _bag:=%s %s: exit %d\n%s' % (bag, topics, p.returncode, p.stdout))
        return p

    def test_walker_record_refuses_before_it_opens_the_bag(self):
        # walker_record started by hand: a topic that is no ROS name, a ~bag that is no path.
        d = os.path.join(self.home, 'by_hand')
        os.mkdir(d)
        with self.own_master() as env:
            for bag, topics, words in ((os.path.join(d, "x y"), ['/joint_states', "/it's"], ["topic /it's: not a ROS name"]),
                                       (os.path.join(d, 'no dir', 'x'), ['/joint_states'],
                                        ['~bag "%s": no such directory %s' % (os.path.join(d, 'no dir', 'x'),
                                                                             os.path.join(d, 'no dir'))])):
                with self.subTest(bag=bag, topics=topics):
                    p = self.walker_record(env, bag, topics)
                    self.assertEqual(p.returncode, 2)
                    self.assertEqual(len(p.stdout.splitlines()), 1, p.stdout)
                    for w in words:
                        self.assertIn(w, p.stdout)
                    self.assertEqual(os.listdir(d), [])

    def test_a_full_disk_says_where_the_recording_is(self):
        # The bag's file may not grow beyond 2 MB (RLIMIT_FSIZE, SIGXFSZ ignored: writes fail
        # with EFBIG, as on a full disk) while 5 kB messages come at 200 Hz: writing and then
        # closing fail; one line says so and where the messages are, and `rosbag reindex` does
        # recover those of the finished chunks (768 kB each) of the BAG.active it names.
        d = os.path.join(self.home, 'full')
        os.mkdir(d)
        bag = os.path.join(d, 'x.bag')

        def small_files():
            resource.setrlimit(resource.RLIMIT_FSIZE, (2000000, 2000000))
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        with self.own_master() as env:
            publisher = subprocess.Popen(['rostopic', 'pub', '-r', '200', '/big', 'std_msgs/String',
                                          "data: '%s'" % ('x' * 5000)], stdout=subprocess.DEVNULL,
                                         stderr=subprocess.DEVNULL, env=env, start_new_session=True)
            try:
                p = self.walker_record(env, bag, ['/big'], preexec_fn=small_files)
            finally:
                publisher.terminate()
                publisher.wait(timeout=30)
        self.assertEqual(p.returncode, 1)
        lines = [line for line in p.stdout.splitlines() if 'recording 1 topics into' not in line]
        self.assertEqual(len(lines), 1, p.stdout)
        self.assertTrue(lines[0].startswith('walker_record: cannot close %s.active: ' % bag), lines[0])
        self.assertIn('(after: cannot write message ', lines[0])
        self.assertTrue(lines[0].endswith(' messages are left there unindexed (`rosbag reindex` recovers those of '
                                          'its finished chunks)'), lines[0])
        self.assertEqual(os.listdir(d), ['x.bag.active'])
        left = int(lines[0].split('; its ')[1].split(' messages')[0])
        self.assertGreater(left, 0)
        subprocess.run(['rosbag', 'reindex', bag + '.active'], stdout=subprocess.DEVNULL, check=True, env=env,
                       timeout=60)
        with rosbag.Bag(bag + '.active') as b:
            recovered = b.get_message_count(topic_filters=['/big'])
        print('[ MEASURED ] %d messages written before the file could not grow, %d recovered by rosbag reindex'
              % (left, recovered))
        self.assertGreater(recovered, 100)  # at least one chunk of 768 kB
        self.assertLessEqual(recovered, left)

    def test_a_topic_that_is_no_name_is_refused(self):
        bad = "/walker/it's"
        self.expect_refused('rosbag', bad, ['topics:=/joint_states ' + bad, 'not a ROS topic name'],
                            launch_args=['topics:=/joint_states ' + bad])


if __name__ == '__main__':
    rosunit.unitrun(PKG, 'record_paths', RecordPaths, sys.argv)

#!/usr/bin/python3
"""rviz on display.launch under Xvfb draws the walker in its URDF colours.

Starts its own Xvfb (on a free display, via -displayfd) and its own ROS master (on a free
port, with ROS_HOME and ROS_LOG_DIR in a temporary directory), runs
`roslaunch walker_description display.launch gui:=false|true ...`, polls screenshots
(`import -window root`) until the robot's colours appear or a deadline passes, stores the last
screenshot as a PNG artifact and kills everything it started.

The negative test runs the same detector with robot_description absent
(load_description:=false): rviz renders its empty scene, and the robot colours must not appear.

Artifacts: <dir of --gtest_output file>/screenshots/*.png, or $WALKER_SCREENSHOT_DIR.
"""

import os
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import xml.etree.ElementTree as ET

import numpy as np
import psutil
import rosunit

PKG = 'walker_description'
PKG_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCREEN_W, SCREEN_H = 1280, 1024

XVFB_START_TIMEOUT_S = 20.0
ROBOT_VISIBLE_TIMEOUT_S = 90.0   # rviz start-up with software OpenGL on a loaded machine
RVIZ_RENDER_TIMEOUT_S = 90.0
ABSENT_SETTLE_MIN_S = 10.0       # negative test: keep looking at least this long
SHUTDOWN_TIMEOUT_S = 15.0
POLL_PERIOD_S = 0.5
HARD_LIMIT_S = 480               # the whole script, whatever happens

MIN_ROBOT_PIXELS = 300           # per leg colour, to call the robot drawn
MAX_ABSENT_PIXELS = 20           # per leg colour, to call the robot absent
HUE_TOLERANCE_DEG = 12.0
MIN_SATURATION = 0.5
MIN_VALUE = 0.2
RVIZ_BACKGROUND_RGB = (48, 48, 48)
MIN_BACKGROUND_PIXELS = 50000    # the 3D view has been rendered
MIN_BACKGROUND_LINE = 40         # background pixels in a row/column of the 3D view


def artifact_dir():
    d = os.environ.get('WALKER_SCREENSHOT_DIR')
    if not d:
        for arg in sys.argv:
            if arg.startswith('--gtest_output=xml:'):
                d = os.path.join(os.path.dirname(arg[len('--gtest_output=xml:'):]), 'screenshots')
    if not d:
        d = os.path.join(tempfile.gettempdir(), 'walker_screenshots')
    os.makedirs(d, exist_ok=True)
    return d


def leg_colours():
    """The rgba of the inner and outer legs' materials, read from the URDF itself."""
    root = ET.parse(os.path.join(PKG_DIR, 'urdf', 'walker.urdf')).getroot()
    materials = {m.get('name'): [float(v) for v in m.find('color').get('rgba').split()]
                 for m in root.findall('material') if m.find('color') is not None}

    def material_of(link_name):
        link = root.find("link[@name='%s']" % link_name)
        return materials[link.find('visual/material').get('name')][:3]
    return {'inner_leg': material_of('inner_thigh'), 'outer_leg': material_of('outer_left_thigh')}


def rgb_to_hsv(img):
    """img: HxWx3 uint8 -> hue (deg), saturation, value arrays."""
    f = img.astype(np.float32) / 255.0
    r, g, b = f[..., 0], f[..., 1], f[..., 2]
    mx = f.max(axis=2)
    mn = f.min(axis=2)
    d = mx - mn
    safe = np.where(d > 0, d, 1.0)
    h = np.where(mx == r, np.mod((g - b) / safe, 6.0),
                 np.where(mx == g, (b - r) / safe + 2.0, (r - g) / safe + 4.0)) * 60.0
    h = np.where(d > 0, h, -1000.0)
    s = np.where(mx > 0, d / np.where(mx > 0, mx, 1.0), 0.0)
    return h, s, mx


def hue_of(rgb):
    h, _, _ = rgb_to_hsv(np.array([[[round(c * 255) for c in rgb]]], dtype=np.uint8))
    return float(h[0, 0])


def count_colour_pixels(img, colours):
    """Pixels per colour whose hue is near the material's (shading changes value, not hue)."""
    h, s, v = rgb_to_hsv(img)
    lit = (s >= MIN_SATURATION) & (v >= MIN_VALUE)
    counts = {}
    for name, rgb in colours.items():
        dh = np.abs(h - hue_of(rgb))
        dh = np.minimum(dh, 360.0 - dh)
        counts[name] = int(np.count_nonzero(lit & (dh <= HUE_TOLERANCE_DEG)))
    return counts


def background_mask(img):
    diff = np.abs(img.astype(np.int16) - np.array(RVIZ_BACKGROUND_RGB, dtype=np.int16))
    return diff.max(axis=2) <= 3


def render_area(img):
    """The 3D view: the bounding box of rviz's background colour (rows and columns with many
    background pixels; rviz's own widgets, e.g. coloured status icons and labels, lie outside
    it). Returns (cropped image, background pixel count); an empty crop before rviz renders."""
    mask = background_mask(img)
    rows = np.nonzero(mask.sum(axis=1) >= MIN_BACKGROUND_LINE)[0]
    cols = np.nonzero(mask.sum(axis=0) >= MIN_BACKGROUND_LINE)[0]
    if rows.size == 0 or cols.size == 0:
        return img[0:0, 0:0], 0
    crop = img[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]
    return crop, int(np.count_nonzero(mask))


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def descendants(pid):
    """All live descendants of pid (roslaunch puts its nodes into their own sessions)."""
    try:
        return [c.pid for c in psutil.Process(pid).children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def kill_tree(proc, first_signal=signal.SIGINT, timeout=SHUTDOWN_TIMEOUT_S):
    """Stop proc and everything under it: polite signal, then SIGKILL after timeout."""
    if proc is None:
        return
    tree = descendants(proc.pid)
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, first_signal)
        except OSError:
            pass
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            pass
    for pid in [proc.pid] + tree + descendants(proc.pid):
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
    try:
        proc.wait(timeout=5)
    except subprocess.TimeoutExpired:
        pass


class Session:
    """Xvfb plus a private ROS environment; one per test class."""

    def __init__(self):
        self.tmp = tempfile.mkdtemp(prefix='walker_rviz_test_')
        self.xvfb = None
        self.display = None
        self.env = None

    def start(self):
        read_fd, write_fd = os.pipe()
        self.xvfb = subprocess.Popen(
            ['Xvfb', '-displayfd', str(write_fd), '-screen', '0',
             '%dx%dx24' % (SCREEN_W, SCREEN_H), '-nolisten', 'tcp', '-noreset'],
            pass_fds=(write_fd,), stdout=open(os.path.join(self.tmp, 'xvfb.log'), 'w'),
            stderr=subprocess.STDOUT, start_new_session=True)
        os.close(write_fd)
        number = b''
        deadline = time.monotonic() + XVFB_START_TIMEOUT_S
        while not number.endswith(b'\n'):
            remaining = deadline - time.monotonic()
            if remaining <= 0 or self.xvfb.poll() is not None:
                raise RuntimeError('Xvfb did not start (see %s/xvfb.log)' % self.tmp)
            ready, _, _ = select.select([read_fd], [], [], remaining)
            if ready:
                chunk = os.read(read_fd, 64)
                if not chunk:
                    raise RuntimeError('Xvfb closed -displayfd without a display number')
                number += chunk
        os.close(read_fd)
        self.display = ':' + number.decode().strip()

        # Debian's ROS scripts run `/usr/bin/env python3`: make that the interpreter running
        # this test (Debian's), whatever python3 comes first on PATH (e.g. pyenv).
        bin_dir = os.path.join(self.tmp, 'bin')
        os.makedirs(bin_dir)
        os.symlink(sys.executable, os.path.join(bin_dir, 'python3'))
        runtime_dir = os.path.join(self.tmp, 'xdg_runtime')
        os.makedirs(runtime_dir, mode=0o700)
        env = dict(os.environ)
        env.update({
            'DISPLAY': self.display,
            'PATH': bin_dir + os.pathsep + env.get('PATH', '/usr/bin:/bin'),
            'ROS_HOME': os.path.join(self.tmp, 'ros_home'),
            'ROS_LOG_DIR': os.path.join(self.tmp, 'ros_log'),
            'ROS_IP': '127.0.0.1',
            'XDG_RUNTIME_DIR': runtime_dir,
            'LIBGL_ALWAYS_SOFTWARE': '1',
            'QT_X11_NO_MITSHM': '1',
        })
        env.pop('ROS_HOSTNAME', None)
        self.env = env

    def screenshot(self, path):
        """Screenshot of the whole screen: saves the PNG at path, returns HxWx3 uint8."""
        subprocess.run(['import', '-display', self.display, '-window', 'root', path],
                       check=True, timeout=30, env=self.env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        raw = subprocess.run(['convert', path, '-depth', '8', 'rgb:-'], check=True, timeout=30,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE).stdout
        return np.frombuffer(raw, dtype=np.uint8).reshape(SCREEN_H, SCREEN_W, 3)

    def stop(self):
        kill_tree(self.xvfb, first_signal=signal.SIGTERM, timeout=5)
        self.xvfb = None
        shutil.rmtree(self.tmp, ignore_errors=True)


class DisplayRun:
    """One `roslaunch walker_description display.launch` with its own master."""

    def __init__(self, session, name, launch_args):
        self.session = session
        self.name = name
        self.port = free_port()
        self.log_path = os.path.join(session.tmp, 'roslaunch_%s.log' % name)
        env = dict(session.env)
        env['ROS_MASTER_URI'] = 'http://127.0.0.1:%d' % self.port
        self.env = env
        self.proc = subprocess.Popen(
            ['roslaunch', '-p', str(self.port), PKG, 'display.launch'] + list(launch_args),
            env=env, stdout=open(self.log_path, 'w'), stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL, start_new_session=True)

    def alive(self):
        return self.proc.poll() is None

    def log_tail(self, lines=40):
        try:
            with open(self.log_path) as f:
                return ''.join(f.readlines()[-lines:])
        except OSError:
            return '(no log)'

    def system_state(self):
        """(publishers, subscribers) as the master lists them; empty before it is up."""
        try:
            import rosgraph
            master = rosgraph.Master('/walker_screenshot_test',
                                     master_uri=self.env['ROS_MASTER_URI'])
            publishers, subscribers, _ = master.getSystemState()
        except Exception:  # master not up yet
            return [], []
        return publishers, subscribers

    def rviz_subscribed_to_tf(self):
        _, subscribers = self.system_state()
        return any(topic == '/tf' and '/rviz' in nodes for topic, nodes in subscribers)

    def joint_states_publishers(self):
        publishers, _ = self.system_state()
        return [n for topic, nodes in publishers if topic == '/joint_states' for n in nodes]

    def stop(self):
        kill_tree(self.proc)


def poll_screen(run, colours, until, timeout_s, shot_path):
    """Take screenshots every POLL_PERIOD_S until until(counts, background) or timeout.

    Returns (condition_met, counts, background_pixels, seconds_waited)."""
    start = time.monotonic()
    counts, background = {k: 0 for k in colours}, 0
    while True:
        if not run.alive():
            raise AssertionError('roslaunch exited early (rc %s):\n%s'
                                 % (run.proc.returncode, run.log_tail()))
        view, background = render_area(run.session.screenshot(shot_path))
        counts = count_colour_pixels(view, colours)
        waited = time.monotonic() - start
        if until(counts, background):
            return True, counts, background, waited
        if waited >= timeout_s:
            return False, counts, background, waited
        time.sleep(POLL_PERIOD_S)


def robot_drawn(counts, _background=None):
    return all(c >= MIN_ROBOT_PIXELS for c in counts.values())


class RvizScreenshotTest(unittest.TestCase):
    session = None
    colours = None
    out_dir = None
    time_to_robot_s = ROBOT_VISIBLE_TIMEOUT_S

    @classmethod
    def setUpClass(cls):
        cls.colours = leg_colours()
        cls.out_dir = artifact_dir()
        cls.session = Session()
        cls.session.start()

    @classmethod
    def tearDownClass(cls):
        if cls.session:
            cls.session.stop()

    def setUp(self):
        if _expired:
            self.fail('hard time limit reached or terminated')

    def shot_path(self, name):
        return os.path.join(self.out_dir, 'display_%s.png' % name)

    def check_robot_drawn(self, name, args, joint_state_node='/joint_state_publisher'):
        run = DisplayRun(self.session, name, args)
        try:
            ok, counts, background, waited = poll_screen(
                run, self.colours, robot_drawn, ROBOT_VISIBLE_TIMEOUT_S, self.shot_path(name))
            # The robot's joints come from the expected node, which is still running.
            publishers = run.joint_states_publishers()
        finally:
            run.stop()
        print('%s: leg pixels %s, background pixels %d after %.1f s; screenshot %s'
              % (name, counts, background, waited, self.shot_path(name)))
        self.assertTrue(ok, 'robot colours %s not on screen after %.0f s (need %d each); '
                        'screenshot %s\n%s' % (counts, waited, MIN_ROBOT_PIXELS,
                                               self.shot_path(name), run.log_tail()))
        self.assertIn(joint_state_node, publishers,
                      '/joint_states publishers: %s\n%s' % (publishers, run.log_tail()))
        type(self).time_to_robot_s = min(type(self).time_to_robot_s, waited)

    def test_1_robot_model_drawn(self):
        self.check_robot_drawn('robot', ['model:=robot', 'gui:=false'])

    def test_2_uniform_model_drawn(self):
        self.check_robot_drawn('uniform', ['model:=uniform', 'gui:=false'])

    def test_3_robot_drawn_with_joint_sliders(self):
        """gui:=true: the slider window (scripts/joint_state_gui) starts and publishes."""
        self.check_robot_drawn('robot_gui', ['model:=robot', 'gui:=true'],
                               joint_state_node='/joint_state_publisher_gui')

    def test_4_no_robot_without_robot_description(self):
        """The same detector finds no robot when robot_description is absent."""
        name = 'no_robot_description'
        run = DisplayRun(self.session, name, ['load_description:=false', 'gui:=false'])
        try:
            # First: rviz is up (subscribed to /tf) and its 3D view has been rendered...
            deadline = time.monotonic() + RVIZ_RENDER_TIMEOUT_S
            while not run.rviz_subscribed_to_tf():
                self.assertTrue(run.alive(), 'roslaunch exited early:\n' + run.log_tail())
                self.assertLess(time.monotonic(), deadline, 'rviz never subscribed to /tf:\n'
                                + run.log_tail())
                time.sleep(POLL_PERIOD_S)
            rendered, counts, background, _ = poll_screen(
                run, self.colours, lambda c, bg: bg >= MIN_BACKGROUND_PIXELS,
                RVIZ_RENDER_TIMEOUT_S, self.shot_path(name))
            self.assertTrue(rendered, 'rviz never rendered its 3D view (%d background pixels)'
                            % background)
            # ...then the robot detector runs at least as long as the robot took to appear
            # in the positive tests; it must not fire.
            settle = max(ABSENT_SETTLE_MIN_S, 2.0 * self.time_to_robot_s)
            fired, counts, background, waited = poll_screen(
                run, self.colours, lambda c, bg: max(c.values()) > MAX_ABSENT_PIXELS,
                settle, self.shot_path(name))
        finally:
            run.stop()
        print('%s: leg pixels %s, background pixels %d over %.1f s; screenshot %s'
              % (name, counts, background, waited, self.shot_path(name)))
        self.assertFalse(fired, 'robot colours %s on screen without robot_description; '
                         'screenshot %s' % (counts, self.shot_path(name)))
        self.assertFalse(robot_drawn(counts))


_expired = []


def _hard_limit(signum, _frame):
    """Fail the running test (its finally blocks and tearDownClass still clean up) and every
    test after it."""
    _expired.append(signum)
    raise TimeoutError('rviz_screenshot_test: hard time limit (%d s) or signal %d'
                       % (HARD_LIMIT_S, signum))


if __name__ == '__main__':
    signal.signal(signal.SIGALRM, _hard_limit)
    signal.signal(signal.SIGTERM, _hard_limit)
    signal.alarm(HARD_LIMIT_S)
    rosunit.unitrun(PKG, 'rviz_screenshot', RvizScreenshotTest)

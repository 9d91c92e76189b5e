#!/usr/bin/python3
"""rostest node: rviz under Xvfb on the walking suite; a screenshot shows the robot away from its
start pose.

The suite starts paused (real time). This node starts its own Xvfb (a free display, -displayfd)
and rviz with the gait view (walker_description/rviz/walker_gait.rviz, the robot's too: fixed
frame odom) turned into a fixed camera (in odom, no markers, so that only the robot has the legs'
colours), waits until rviz draws the robot (the URDF's inner and outer leg colours), takes a
screenshot at the start pose, resumes the walk, and once odom -> base_link (the simulator's ground
truth; world -> odom is the identity, as the emulated robot's) says it walked ~walk_m (1.5 m) takes
another. The robot's pixels must
have moved right (the walking direction) by at least ~min_shift_px (80, about 0.7 m).
A third screenshot with the gait view itself (the camera follows the hip) is kept for people.
Screenshots: $WALKER_SCREENSHOT_DIR, or screenshots/ beside the test's result file.
"""
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import numpy as np
import rospkg
import rospy
import rostest
import tf2_ros
import yaml
from std_srvs.srv import Trigger

W, H = 1280, 1024
INNER_RGB, OUTER_RGB = (1.0, 0.35, 0.0), (0.0, 0.45, 1.0)  # walker_description's leg materials
HUE_TOLERANCE_DEG = 12.0
MIN_PIXELS = 150


def artifact_dir():
    d = os.environ.get('WALKER_SCREENSHOT_DIR')
    for arg in sys.argv:
        if not d and arg.startswith('--gtest_output=xml:'):
            d = os.path.join(os.path.dirname(arg[len('--gtest_output=xml:'):]), 'screenshots')
    d = d or os.path.join(tempfile.gettempdir(), 'walker_screenshots')
    os.makedirs(d, exist_ok=True)
    return d


def hue(rgb):
    r, g, b = rgb
    mx, mn = max(rgb), min(rgb)
    d = mx - mn
    if mx == r:
        h = ((g - b) / d) % 6.0
    elif mx == g:
        h = (b - r) / d + 2.0
    else:
        h = (r - g) / d + 4.0
    return h * 60.0


def colour_mask(img, rgb):
    f = img.astype(np.float32) / 255.0
    r, g, b = f[..., 0], f[..., 1], f[..., 2]
    mx, mn = f.max(axis=2), f.min(axis=2)
    d = mx - mn
    safe = np.where(d > 0, d, 1.0)
    h = np.where(mx == r, np.mod((g - b) / safe, 6.0), np.where(mx == g, (b - r) / safe + 2.0, (r - g) / safe + 4.0)) * 60
    s = np.where(mx > 0, d / np.where(mx > 0, mx, 1.0), 0.0)
    dh = np.abs(h - hue(rgb))
    dh = np.minimum(dh, 360.0 - dh)
    return (d > 0) & (s >= 0.5) & (mx >= 0.2) & (dh <= HUE_TOLERANCE_DEG)


def robot_pixels(img):
    """(inner count, outer count, centroid column of both) of the legs' colours."""
    inner, outer = colour_mask(img, INNER_RGB), colour_mask(img, OUTER_RGB)
    both = inner | outer
    cols = np.nonzero(both)[1]
    return int(inner.sum()), int(outer.sum()), float(cols.mean()) if cols.size else float('nan')


class Display:
    def __init__(self):
        self.tmp = tempfile.mkdtemp(prefix='walker_rviz_gait_')
        read_fd, write_fd = os.pipe()
        self.xvfb = subprocess.Popen(['Xvfb', '-displayfd', str(write_fd), '-screen', '0', '%dx%dx24' % (W, H),
                                      '-nolisten', 'tcp', '-noreset'], pass_fds=(write_fd,),
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        os.close(write_fd)
        number = b''
        deadline = time.monotonic() + 20.0
        while not number.endswith(b'\n'):
            ready, _, _ = select.select([read_fd], [], [], max(0.0, deadline - time.monotonic()))
            if not ready or self.xvfb.poll() is not None:
                raise RuntimeError('Xvfb did not start')
            number += os.read(read_fd, 64)
        os.close(read_fd)
        self.display = ':' + number.decode().strip()
        runtime = os.path.join(self.tmp, 'xdg')
        os.makedirs(runtime, mode=0o700)
        self.env = dict(os.environ, DISPLAY=self.display, XDG_RUNTIME_DIR=runtime, LIBGL_ALWAYS_SOFTWARE='1',
                        QT_X11_NO_MITSHM='1')
        self.rviz = None

    def start_rviz(self, config):
        self.stop_rviz()
        self.rviz = subprocess.Popen(['rviz', '-d', config], env=self.env, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.DEVNULL, start_new_session=True)

    def stop_rviz(self):
        if self.rviz and self.rviz.poll() is None:
            os.killpg(self.rviz.pid, signal.SIGINT)
            try:
                self.rviz.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(self.rviz.pid, signal.SIGKILL)
                self.rviz.wait(timeout=5)
        self.rviz = None

    def screenshot(self, path):
        subprocess.run(['import', '-display', self.display, '-window', 'root', path], check=True, timeout=30,
                       env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        raw = subprocess.run(['convert', path, '-depth', '8', 'rgb:-'], check=True, timeout=30,
                             stdout=subprocess.PIPE).stdout
        return np.frombuffer(raw, dtype=np.uint8).reshape(H, W, 3)

    def close(self):
        self.stop_rviz()
        if self.xvfb.poll() is None:
            os.killpg(self.xvfb.pid, signal.SIGTERM)
            self.xvfb.wait(timeout=10)
        shutil.rmtree(self.tmp, ignore_errors=True)


def fixed_view_config(gait_config, path):
    """The gait view with the camera fixed in odom and without the markers."""
    with open(gait_config) as f:
        cfg = yaml.safe_load(f)
    vm = cfg['Visualization Manager']
    vm['Displays'] = [d for d in vm['Displays'] if d['Class'] != 'rviz/MarkerArray']
    view = vm['Views']['Current']
    view.update({'Class': 'rviz/Orbit', 'Target Frame': '<Fixed Frame>', 'Distance': 5.5, 'Yaw': -1.5708,
                 'Pitch': 0.05, 'Focal Point': {'X': 1.6, 'Y': 0.0, 'Z': 0.4}})
    with open(path, 'w') as f:
        yaml.safe_dump(cfg, f)


class RvizScreenshot(unittest.TestCase):
    def test_robot_away_from_its_start_pose(self):
        walk_m = rospy.get_param('~walk_m', 1.5)
        min_shift = rospy.get_param('~min_shift_px', 80)
        out = artifact_dir()
        gait_config = os.path.join(rospkg.RosPack().get_path('walker_description'), 'rviz', 'walker_gait.rviz')
        display = Display()
        try:
            fixed = os.path.join(display.tmp, 'fixed_view.rviz')
            fixed_view_config(gait_config, fixed)
            buffer = tf2_ros.Buffer()
            tf2_ros.TransformListener(buffer)
            display.start_rviz(fixed)
            # The robot drawn: both legs' colours on the screen (rviz takes a while in software GL).
            deadline = time.monotonic() + 150.0
            while True:
                self.assertLess(time.monotonic(), deadline, 'rviz never drew the robot')
                self.assertIsNone(display.rviz.poll(), 'rviz exited')
                start_img = display.screenshot(os.path.join(out, 'gait_start.png'))
                n_in, n_out, start_x = robot_pixels(start_img)
                if n_in >= MIN_PIXELS and n_out >= MIN_PIXELS:
                    break
                time.sleep(0.5)  # polling the screen until rviz has drawn
            time.sleep(2.0)  # let rviz settle on the paused robot, then take the start pose again
            start_img = display.screenshot(os.path.join(out, 'gait_start.png'))
            n_in, n_out, start_x = robot_pixels(start_img)
            base0 = buffer.lookup_transform('odom', 'base_link', rospy.Time(0), rospy.Duration(10.0))
            # REP 105 as on the robot: world -> odom fixed, the identity.
            world_odom = buffer.lookup_transform('world', 'odom', rospy.Time(0), rospy.Duration(10.0))
            self.assertEqual(world_odom.transform.rotation.w, 1.0)
            self.assertEqual(world_odom.transform.translation.x, 0.0)
            rospy.ServiceProxy('/walker/resume', Trigger)()
            # Walk ~walk_m along x (the walking direction) as odom -> base_link says, then look.
            started = time.monotonic()
            while True:
                base = buffer.lookup_transform('odom', 'base_link', rospy.Time(0), rospy.Duration(10.0))
                if base.transform.translation.x - base0.transform.translation.x >= walk_m:
                    break
                self.assertLess(time.monotonic() - started, 60.0, 'the walker did not walk %.1f m' % walk_m)
                time.sleep(0.1)  # polling the transform while the walker walks
            walk_s = time.monotonic() - started
            time.sleep(0.5)  # rviz draws at 30 fps: let it catch up with the transform
            end_img = display.screenshot(os.path.join(out, 'gait_walked.png'))
            m_in, m_out, end_x = robot_pixels(end_img)
            base1 = buffer.lookup_transform('odom', 'base_link', rospy.Time(0), rospy.Duration(10.0))
            walked = base1.transform.translation.x - base0.transform.translation.x
            print('[ MEASURED ] start: %d/%d leg pixels at column %.1f; after %.1f s: %d/%d at column %.1f '
                  '(%.1f px right); base_link walked %.3f m' % (n_in, n_out, start_x, walk_s, m_in, m_out, end_x,
                                                             end_x - start_x, walked))
            self.assertGreater(walked, 1.0, 'the walker did not walk')
            self.assertGreaterEqual(min(m_in, m_out), MIN_PIXELS, 'the robot left the picture')
            self.assertGreater(end_x - start_x, min_shift, 'the robot did not move right on the screen')
            # For people: the gait view as shipped (its camera follows the hip).
            display.start_rviz(gait_config)
            deadline = time.monotonic() + 150.0
            while time.monotonic() < deadline:
                img = display.screenshot(os.path.join(out, 'gait_view.png'))
                if min(robot_pixels(img)[:2]) >= MIN_PIXELS:
                    break
                time.sleep(0.5)  # polling the screen until rviz has drawn
            time.sleep(3.0)
            display.screenshot(os.path.join(out, 'gait_view.png'))
        finally:
            display.close()


if __name__ == '__main__':
    rospy.init_node('test_rviz_screenshot')
    rostest.rosrun('walker_sim', 'rviz_screenshot', RvizScreenshot, sys.argv)

#!/usr/bin/python3
"""rostest node: the gait view of the emulated robot, from walker_gait_estimator alone.

hardware.launch emulated (walker_emulator's): the emulator's ground truth is world ->
base_link_ground_truth, and nothing but walker_gait_estimator places base_link (odom -> base_link,
its leg odometry) or publishes walker/markers. This node checks that on the master and on the
wire (every /tf transform odom -> base_link comes from /walker_gait_estimator; the markers' only
publisher is it, in frame odom, with footprints and paths), then starts its own Xvfb and rviz with
the gait view as shipped (walker_description/rviz/walker_gait.rviz: fixed frame odom, the camera
following base_link), the footprints' namespace hidden so that only the robot has the legs'
colours, and takes a screenshot once rviz draws the robot (both legs' colours) and the markers'
hip path (its colour; the swing foot's path's is counted too), and another once odom -> base_link says the robot walked
~walk_m (0.5 m) further: the robot is still drawn, and the picture changed (the legs, the floor and
the paths move under the camera that follows the hip) in at least ~min_changed (2 %) of its pixels.
A third screenshot, of the gait view as shipped (the footprints too), is kept for people.
No sleep synchronises anything: each wait polls the condition it waits for, with a deadline.
Screenshots: $WALKER_SCREENSHOT_DIR, or screenshots/ beside the test's result file.
"""
import os
import sys
import time
import unittest

import genpy.dynamic
import numpy as np
import rosgraph
import rospkg
import rospy
import rostest
import tf2_ros
import yaml
from tf2_msgs.msg import TFMessage

# The screen, the colour masks and Xvfb/rviz: walker_sim's screenshot test's (one implementation).
sys.path.insert(0, os.path.join(rospkg.RosPack().get_path('walker_sim'), 'test', 'ros'))
from test_rviz_screenshot import MIN_PIXELS, Display, artifact_dir, colour_mask, robot_pixels  # noqa: E402

ESTIMATOR = '/walker_gait_estimator'
HIP_PATH_RGB, TIP_PATH_RGB = (0.9, 0.9, 0.2), (0.2, 0.9, 0.3)  # walker_ros_utils/gait_markers.cpp
MIN_PATH_PIXELS = 30
POLL_S = 0.2


def gait_view_config(path):
    """The gait view as shipped, the footprints hidden (they have the legs' colours)."""
    config = os.path.join(rospkg.RosPack().get_path('walker_description'), 'rviz', 'walker_gait.rviz')
    with open(config) as f:
        cfg = yaml.safe_load(f)
    vm = cfg['Visualization Manager']
    assert vm['Global Options']['Fixed Frame'] == 'odom', 'the gait view is not in odom'
    for d in vm['Displays']:
        if d['Class'] == 'rviz/MarkerArray':
            d['Namespaces'] = {'floor': True, 'footprints': False, 'hip_path': True,
                               'swing_tip_path': True, 'text': True}
    with open(path, 'w') as f:
        yaml.safe_dump(cfg, f)
    return config


class Wire:
    """Who sends base_link's transforms and the markers (the connection header's callerid)."""

    def __init__(self):
        self.base_link_parents = {}  # (parent, callerid) -> count
        self.markers = None
        self.marker_callers = set()
        rospy.Subscriber('/tf', TFMessage, self.on_tf, queue_size=1000)
        # Debian packages visualization_msgs' Python module with neither rviz nor this suite: the
        # class from the publisher's own definition (its connection header).
        self.marker_class = None
        rospy.Subscriber('/walker/markers', rospy.AnyMsg, self.on_markers, queue_size=10)

    def on_tf(self, msg):
        caller = msg._connection_header.get('callerid', '?')
        for t in msg.transforms:
            if t.child_frame_id == 'base_link':
                key = (t.header.frame_id, caller)
                self.base_link_parents[key] = self.base_link_parents.get(key, 0) + 1

    def on_markers(self, raw):
        header = raw._connection_header
        self.marker_callers.add(header.get('callerid', '?'))
        if self.marker_class is None:
            self.marker_class = genpy.dynamic.generate_dynamic(header['type'], header['message_definition'])[
                header['type']]
        self.markers = self.marker_class().deserialize(raw._buff)


def wait_for(what, condition, timeout_s):
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline or rospy.is_shutdown():
            raise AssertionError('timed out (%.0f s) waiting for %s' % (timeout_s, what))
        time.sleep(POLL_S)  # polling the condition, not a synchronisation by time


def path_pixels(img):
    return int(colour_mask(img, HIP_PATH_RGB).sum()), int(colour_mask(img, TIP_PATH_RGB).sum())


class RvizGaitView(unittest.TestCase):
    def test_the_emulated_robot_walks_in_the_gait_view_from_the_estimator_alone(self):
        walk_m = rospy.get_param('~walk_m', 0.5)
        min_changed = rospy.get_param('~min_changed', 0.02)
        out = artifact_dir()
        wire = Wire()
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)

        # The graph: the estimator alone publishes walker/markers; it runs.
        master = rosgraph.Master('/test_rviz_gait_view')
        wait_for('walker/markers from ' + ESTIMATOR, lambda: wire.markers is not None, 60.0)
        publishers = dict(master.getSystemState()[0])
        self.assertEqual(publishers.get('/walker/markers'), [ESTIMATOR])
        self.assertEqual(wire.marker_callers, {ESTIMATOR})
        self.assertTrue(all(m.header.frame_id == 'odom' for m in wire.markers.markers))
        wait_for('a walk (odom -> base_link)', lambda: buffer.can_transform('odom', 'base_link', rospy.Time(0)), 60.0)
        # world -> odom fixed (the emulated robot's), the ground truth a frame of its own.
        world_odom = buffer.lookup_transform('world', 'odom', rospy.Time(0), rospy.Duration(10.0))
        self.assertEqual(world_odom.transform.rotation.w, 1.0)
        wait_for('the ground truth world -> base_link_ground_truth',
                 lambda: buffer.can_transform('world', 'base_link_ground_truth', rospy.Time(0)), 30.0)

        display = Display()
        try:
            config_path = os.path.join(display.tmp, 'gait_view.rviz')
            shipped = gait_view_config(config_path)
            display.start_rviz(config_path)
            shots = {}

            def drawn(name):
                def check():
                    self.assertIsNone(display.rviz.poll(), 'rviz exited')
                    img = display.screenshot(os.path.join(out, name))
                    n_in, n_out, _ = robot_pixels(img)
                    hip, tip = path_pixels(img)
                    shots[name] = (img, n_in, n_out, hip, tip)
                    return min(n_in, n_out) >= MIN_PIXELS and hip >= MIN_PATH_PIXELS
                return check

            started = time.monotonic()
            wait_for('rviz drawing the robot and its paths', drawn('emulated_gait_view_1.png'), 180.0)
            draw_s = time.monotonic() - started
            img1, in1, out1, hip1, tip1 = shots['emulated_gait_view_1.png']
            x1 = buffer.lookup_transform('odom', 'base_link', rospy.Time(0)).transform.translation.x

            started = time.monotonic()
            wait_for('the robot walking %.1f m further' % walk_m,
                     lambda: buffer.lookup_transform('odom', 'base_link', rospy.Time(0)).transform.translation.x
                     - x1 >= walk_m, 60.0)
            walk_s = time.monotonic() - started
            # Drawn again, with the robot where it walked to: polled until the picture changed.
            changed = [0.0]

            def moved():
                if not drawn('emulated_gait_view_2.png')():
                    return False
                img2 = shots['emulated_gait_view_2.png'][0]
                changed[0] = float(np.any(img2 != img1, axis=2).mean())
                return changed[0] >= min_changed
            wait_for('the picture changing', moved, 30.0)
            img2, in2, out2, hip2, tip2 = shots['emulated_gait_view_2.png']
            x2 = buffer.lookup_transform('odom', 'base_link', rospy.Time(0)).transform.translation.x
            # For people: the gait view as shipped (the footprints too), once it draws the robot.
            display.start_rviz(shipped)
            wait_for('rviz drawing the gait view as shipped', drawn('emulated_gait_view.png'), 180.0)
        finally:
            display.close()

        print('[ MEASURED ] rviz drew the robot after %.1f s: %d/%d leg pixels, %d/%d path pixels; '
              'walked %.2f m (odom) in %.1f s: %d/%d leg pixels, %d/%d path pixels, %.1f %% of the pixels '
              'changed; base_link\'s parents on /tf: %s'
              % (draw_s, in1, out1, hip1, tip1, x2 - x1, walk_s, in2, out2, hip2, tip2, 100.0 * changed[0],
                 wire.base_link_parents))
        self.assertGreaterEqual(x2 - x1, walk_m)
        self.assertGreaterEqual(min(in2, out2), MIN_PIXELS, 'the robot left the picture')
        self.assertGreaterEqual(changed[0], min_changed)
        # base_link placed by the estimator alone: every odom -> base_link, and nothing else.
        self.assertTrue(wire.base_link_parents, 'no transform to base_link seen')
        self.assertEqual(set(wire.base_link_parents), {('odom', ESTIMATOR)})


if __name__ == '__main__':
    rospy.init_node('test_rviz_gait_view')
    rostest.rosrun('walker_emulator', 'hil_rviz_gait_view', RvizGaitView, sys.argv)

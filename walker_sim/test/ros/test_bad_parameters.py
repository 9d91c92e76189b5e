#!/usr/bin/python3
"""rostest node: the nodes check their parameters at start. A bad one stops the node (exit code
1, within seconds, no hang) with an error that names the resolved parameter and what is allowed;
a bad robot_description names the parameter and the missing joint (or the XML limit it breaks)."""
import os
import subprocess
import sys
import unittest

import rospy
import rostest

START_TIMEOUT_S = 30.0


def run(node, name, *params):
    """Runs `rosrun walker_x node __name:=name params...`; returns (exit code, output)."""
    pkg = 'walker_sim' if node == 'walker_sim_node' else 'walker_control'
    cmd = ['rosrun', pkg, node, '__name:=' + name] + list(params)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=START_TIMEOUT_S,
                       env=dict(os.environ, ROSCONSOLE_FORMAT='[${severity}] ${message}'))
    return p.returncode, p.stdout.decode(errors='replace')


class BadParameters(unittest.TestCase):
    def expect_refusal(self, node, name, params, *texts):
        code, out = run(node, name, *params)
        self.assertEqual(code, 1, '%s %s should have refused to start (exit %s):\n%s' % (node, params, code, out))
        for t in texts:
            self.assertIn(t, out, '%s %s: "%s" not in the error:\n%s' % (node, params, t, out))
        return out

    def expect_one_fatal_line(self, node, description, *texts):
        """The node refuses robot_description `description` in exactly one FATAL line that holds
        every one of `texts`."""
        out = self.expect_refusal(node, description + '_' + node.split('_')[1], ['_robot_description_param:=' + description])
        fatal = [line for line in out.splitlines() if 'FATAL' in line]
        self.assertEqual(len(fatal), 1, '%s %s: not one FATAL line:\n%s' % (node, description, out))
        for t in texts:
            self.assertIn(t, fatal[0], '%s %s: "%s" not in the FATAL line:\n%s' % (node, description, t, out))

    def test_sim_publish_rate(self):
        self.expect_refusal('walker_sim_node', 'bad_rate', ['_publish_rate:=0'],
                            'parameter /bad_rate/publish_rate = 0 is out of range', '[1, 10000] Hz')

    def test_sim_mode(self):
        self.expect_refusal('walker_sim_node', 'bad_mode', ['_mode:=fast'],
                            "/bad_mode/mode = 'fast' is not allowed", 'realtime|lockstep')

    def test_sim_integration_step(self):
        self.expect_refusal('walker_sim_node', 'bad_step', ['_integration_step:=0.0003'],
                            '/bad_step/integration_step', 'must divide')

    def test_sim_reports_every_bad_parameter(self):
        self.expect_refusal('walker_sim_node', 'bad_many', ['_slope_deg:=45', '_command_timeout:=-1', '_auto_reset:=7'],
                            '/bad_many/slope_deg = 45 is out of range: allowed [-15, 15] deg',
                            '/bad_many/command_timeout = -1 is out of range: allowed (0, 10] s',
                            '/bad_many/auto_reset must be true or false')

    def test_sim_missing_description(self):
        self.expect_refusal('walker_sim_node', 'no_urdf', ['_robot_description_param:=no_such_description'],
                            '/no_such_description', 'not set')

    def test_sim_broken_description(self):
        self.expect_refusal('walker_sim_node', 'bad_urdf', ['_robot_description_param:=broken_description'],
                            '/broken_description', 'inner_knee')

    def test_sim_deep_description(self):
        # Before the XML limits: killed by SIGSEGV (exit -11) in urdfdom's recursive parser.
        self.expect_refusal('walker_sim_node', 'deep_urdf', ['_robot_description_param:=deep_description'],
                            '/deep_description', 'XML nested 100001 deep (at most 64 allowed')

    # Hostile numbers: the old walker_sim_node exited 1 and printed nothing at all on the inertia
    # and the thigh (the reason was thrown after the start had failed, and roscpp had shut down
    # with the nodelet's NodeHandles).
    def test_sim_hostile_inertia(self):
        self.expect_one_fatal_line('walker_sim_node', 'hostile_inertia_description',
                                   '/hostile_inertia_description', "link 'inner_thigh'",
                                   'inertia ixx 1e+300 kg m^2 is out of range: allowed [-100000, 100000] kg m^2')

    def test_sim_hostile_thigh(self):
        self.expect_one_fatal_line('walker_sim_node', 'hostile_thigh_description',
                                   '/hostile_thigh_description', "link 'inner_thigh'",
                                   'length 1e+200 m is out of range: allowed [0.0001, 10] m')

    def test_sim_hostile_mass(self):
        self.expect_one_fatal_line('walker_sim_node', 'hostile_mass_description',
                                   '/hostile_mass_description',
                                   "link 'inner_thigh': <mass value=\"nan\">: 'nan' is not a decimal number")

    def test_sim_hostile_stopper(self):
        self.expect_one_fatal_line('walker_sim_node', 'hostile_stopper_description',
                                   '/hostile_stopper_description', "joint 'inner_knee'",
                                   '-0.49 rad is out of range: allowed [-0.349066, 0.349066] rad')

    def test_controller_hostile_stopper(self):
        self.expect_one_fatal_line('walker_control_node', 'hostile_stopper_description',
                                   '/hostile_stopper_description', "joint 'inner_knee' has lower limit -0.49 rad",
                                   '[-0.349066, 0] rad')

    def test_controller_hostile_mass(self):
        self.expect_one_fatal_line('walker_control_node', 'hostile_mass_description',
                                   '/hostile_mass_description',
                                   "link 'inner_thigh': <mass value=\"nan\">: 'nan' is not a decimal number")

    def test_controller_gain(self):
        self.expect_refusal('walker_control_node', 'bad_k', ['_k:=50'],
                            'parameter /bad_k/k = 50 is out of range', '[0, 15] N m/rad')

    def test_controller_theta3_source(self):
        self.expect_refusal('walker_control_node', 'bad_source', ['_theta3_source:=magic'],
                            "/bad_source/theta3_source = 'magic' is not allowed", 'estimate|ground_truth')

    def test_controller_hysteresis(self):
        self.expect_refusal('walker_control_node', 'bad_hysteresis', ['_knee_free_above:=0.01', '_knee_locked_below:=0.02'],
                            '/bad_hysteresis/knee_locked_below', 'must be below')

    def test_controller_broken_description(self):
        self.expect_refusal('walker_control_node', 'bad_ctrl_urdf', ['_robot_description_param:=broken_description'],
                            '/broken_description', 'inner_knee')

    def test_controller_deep_description(self):
        self.expect_refusal('walker_control_node', 'deep_ctrl_urdf', ['_robot_description_param:=deep_description'],
                            '/deep_description', 'XML nested 100001 deep (at most 64 allowed')


if __name__ == '__main__':
    rospy.init_node('test_bad_parameters')
    rostest.rosrun('walker_sim', 'bad_parameters', BadParameters, sys.argv)

#!/usr/bin/python3
"""walker_bag_report's stick figure reads each leg's link lengths and knee offset from the URDF
through walker_analysis's `model` command (the model block, no gait computed: it used to run
limit-cycle and solve a gait for nothing): the one call of it for the stick figure, with --urdf
and --json (a walker_analysis wrapper logs the calls; the bag, without gait events, has its steps
from `bag-steps` too), the values it gets for walker.urdf and walker_uniform.urdf, and
a URDF the C++ reader refuses (no stick figure, one line naming why, the rest of the report as
it is). The bag is made here with the rosbag API (1 s of /joint_states at 1 kHz). No master, no
node: rosunit runs it (catkin's run_tests)."""

import importlib.machinery
import json
import math
import os
import stat
import types

import rosunit
from bag_report_support import REPORT, BagReportTestCase, joint_state, run_report, write_bag

PNGS = ['hip_torque.png', 'joint_angles.png', 'stick_figure.png', 'theta3_phase_plane.png']


def load_report():
    """The script as a module (its functions without a run)."""
    loader = importlib.machinery.SourceFileLoader('walker_bag_report', REPORT)
    report = types.ModuleType(loader.name)
    loader.exec_module(report)
    return report


class BagReportGeometry(BagReportTestCase):
    TEMP_PREFIX = 'walker_bag_report_geometry_'

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.report = load_report()
        saved = os.environ.pop('WALKER_ANALYSIS', None)
        try:
            cls.analysis = cls.report.find_analysis()
        finally:
            if saved is not None:
                os.environ['WALKER_ANALYSIS'] = saved
        cls.bag = os.path.join(cls.dir, 'walk.bag')
        write_bag(cls.bag, [('/joint_states', joint_state(i, [0.1, 0.0, 0.2], [0.0] * 3, [0.5, 0.0, 0.0]))
                            for i in range(1000)])
        # walker_analysis, each call's arguments logged (one line each).
        cls.log = os.path.join(cls.dir, 'calls.log')
        cls.wrapper = os.path.join(cls.dir, 'walker_analysis')
        with open(cls.wrapper, 'w') as f:
            f.write('#!/bin/sh\nprintf "%%s\\n" "$*" >> "%s"\nexec "%s" "$@"\n' % (cls.log, cls.analysis))
        os.chmod(cls.wrapper, stat.S_IRWXU)

    def setUp(self):
        self.assertIsNotNone(self.analysis, 'walker_analysis not found (build walker_analysis)')
        if os.path.exists(self.log):
            os.remove(self.log)

    def bag_steps(self, model):
        """The call of `walker_analysis bag-steps` for this bag (no gait events in it)."""
        return 'bag-steps --bag %s --steps-from joint_states --skip-steps 10 --json %s' % (self.bag, model)

    def calls(self):
        with open(self.log) as f:
            return f.read().splitlines()

    def run_with_wrapper(self, *args):
        env = dict(os.environ, WALKER_ANALYSIS=self.wrapper)
        return run_report(list(args), env=env)

    def test_the_report_asks_walker_analysis_for_the_model_block_alone(self):
        urdf = self.report.find_urdf('robot')
        out = self.path('robot_report')
        p = self.run_with_wrapper(self.bag, '--model', 'robot', '--out', out, '--json')
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stderr, '')
        self.assertEqual(sorted(os.listdir(out)), PNGS)
        self.assertEqual(json.loads(p.stdout)['plots'], [os.path.join(out, f) for f in PNGS])
        # A bag without gait events: its steps from /joint_states (bag-steps), then the model block,
        # and for the JSON's provenance walker_analysis's version.
        self.assertEqual(self.calls(),
                         [self.bag_steps('--model robot'), 'model --urdf %s --json' % urdf, '--version'])

    def test_the_link_lengths_and_knee_offsets_of_the_urdfs(self):
        for model, offset_deg in (('robot', 2.0), ('uniform', 0.0)):
            with self.subTest(model=model):
                legs = self.report.leg_geometry(self.report.find_urdf(model))
                self.assertEqual(sorted(legs), ['inner', 'outer'])
                for leg in legs.values():
                    self.assertEqual(leg['thigh'], 0.4)
                    self.assertEqual(leg['shank'], 0.4)
                    self.assertAlmostEqual(leg['phi_off'], math.radians(offset_deg), places=9)

    def test_a_urdf_the_reader_refuses_leaves_out_the_stick_figure(self):
        deep = self.path('deep.urdf')
        with open(deep, 'w') as f:
            f.write('<robot name="w">' + '<a>' * 100 + '</a>' * 100 + '</robot>')
        out = self.path('deep_report')
        p = self.run_with_wrapper(self.bag, '--urdf', deep, '--out', out)
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stderr.splitlines()
        self.assertEqual(len(lines), 1, p.stderr)
        self.assertTrue(lines[0].startswith('walker_bag_report: no stick figure: walker_analysis: --urdf %s: XML nested'
                                            % deep), lines[0])
        self.assertEqual(sorted(os.listdir(out)), PNGS)  # the stick figure's panel says why it is empty
        self.assertEqual(self.calls(), [self.bag_steps('--urdf ' + deep), 'model --urdf %s --json' % deep])


if __name__ == '__main__':
    rosunit.unitrun('walker_analysis', 'bag_report_geometry', BagReportGeometry)

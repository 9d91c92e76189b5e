#!/usr/bin/python3
"""walker_bag_report's figures: --format pdf and svg write the four plots as what they claim (a
"%PDF-" header, an <svg> element with the axis labels as text), and what two of them are made
of, drawn from a made-up gait (the script's plotting functions imported, the matplotlib figure
inspected): the theta3 phase plane has one line per legend entry, the outer leg's shank left out
(and the title saying so) when its curve is the inner's, drawn when it is not; the stick figure's
postures stand side by side (the hips drawn left to right, further apart than the walker moves).
No master, no node: rosunit runs it (catkin's run_tests)."""

import importlib.machinery
import json
import math
import os
import types

import numpy as np
import rosunit
from bag_report_support import REPORT, BagReportTestCase, joint_state, run_report, write_bag
from walker_msgs.msg import GaitEvent

STEP_S = 0.65  # the made-up gait's step
RATE_HZ = 1000


def load_report():
    """The script as a module (its functions without a run)."""
    loader = importlib.machinery.SourceFileLoader('walker_bag_report', REPORT)
    report = types.ModuleType(loader.name)
    loader.exec_module(report)
    return report


def made_up_gait(outer_swing_scale=1.0, steps=4):
    """The report's data of a walk of `steps` steps of STEP_S s, the inner leg standing first: per
    step the stance shank (theta1 - pi) from -0.1 to 0.1 rad, the swing shank theta3 along an
    ellipse (times outer_swing_scale while the outer leg swings), the hip 0.8 m up, advancing at
    0.23 m/s. Heel strikes at the start of each step and at the end."""
    t = np.arange(0, steps * STEP_S, 1.0 / RATE_HZ)
    step = np.minimum((t / STEP_S).astype(int), steps - 1)
    u = t / STEP_S - step  # the phase in the step, 0..1
    stance = step % 2  # 0: inner (LEG_INNER), 1: outer
    scale = np.where(stance == 0, outer_swing_scale, 1.0)  # the outer leg swings while the inner stands
    theta1 = math.pi - 0.1 + 0.2 * u
    theta3 = scale * 0.2 * np.sin(2 * math.pi * u)
    omega3 = scale * 0.2 * 2 * math.pi / STEP_S * np.cos(2 * math.pi * u)
    n = len(t)
    ws = {'t': t, 'phase': np.ones(n, dtype=int), 'stance': stance, 'step': step,
          'theta': np.stack([theta1, 0.5 * theta3, theta3], axis=1),
          'omega': np.stack([np.full(n, 0.2 / STEP_S), 0.5 * omega3, omega3], axis=1),
          'hip': np.stack([0.23 * t, np.full(n, 0.8)], axis=1),
          'torque': np.zeros(n), 'p_paper': np.zeros(n), 'p_mech': np.zeros(n), 'slope': np.zeros(n)}
    events = [(k * STEP_S, GaitEvent.HEEL_STRIKE, k % 2, k, 0.15, STEP_S, '') for k in range(steps + 1)]
    return {'events': events, 'ws': ws}


LEGS = {leg: {'thigh': 0.4, 'shank': 0.4, 'phi_off': 0.0} for leg in ('inner', 'outer')}


class BagReportFigures(BagReportTestCase):
    TEMP_PREFIX = 'walker_bag_report_figures_'

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.report = load_report()
        cls.bag = os.path.join(cls.dir, 'walk.bag')
        write_bag(cls.bag, [('/joint_states', joint_state(i, [0.1, 0.0, 0.2], [0.0] * 3, [0.5, 0.0, 0.0]))
                            for i in range(1000)])

    def figure(self, draw, *args):
        fig = draw(*args)
        self.addCleanup(self.report.pyplot().close, fig)
        return fig

    def test_format_pdf_and_svg_write_what_they_claim(self):
        names = ['hip_torque', 'joint_angles', 'stick_figure', 'theta3_phase_plane']
        for fmt, header in (('pdf', b'%PDF-'), ('svg', b'<svg')):
            with self.subTest(format=fmt):
                out = self.path('report_' + fmt)
                p = run_report([self.bag, '--out', out, '--format', fmt, '--json'])
                self.assertEqual(p.returncode, 0, p.stderr)
                files = [n + '.' + fmt for n in names]
                self.assertEqual(sorted(os.listdir(out)), files)
                self.assertEqual(json.loads(p.stdout)['plots'], [os.path.join(out, f) for f in files])
                for f in files:
                    with open(os.path.join(out, f), 'rb') as stream:
                        content = stream.read()
                    if fmt == 'pdf':
                        self.assertTrue(content.startswith(header), (f, content[:20]))
                    else:
                        self.assertIn(header, content[:2000], f)
                if fmt == 'svg':
                    with open(os.path.join(out, 'hip_torque.svg'), 'rb') as stream:
                        content = stream.read()
                    for label in (b'hip torque (N m)', b'time (s)'):
                        self.assertIn(label, content)  # text kept as text

    def test_an_unknown_format_is_a_usage_error(self):
        p = run_report([self.bag, '--out', self.path('report_gif'), '--format', 'gif'])
        self.assertEqual(p.returncode, 2)
        self.assertIn("--format: invalid choice: 'gif'", p.stderr)
        self.assertFalse(os.path.exists(self.path('report_gif')))

    def legend_and_lines(self, ax):
        legend = ax.get_legend()
        entries = [t.get_text() for t in legend.get_texts()] if legend else []
        labelled = [line for line in ax.lines if not line.get_label().startswith('_')]
        return entries, labelled

    def test_the_phase_plane_draws_one_shank_when_both_legs_trace_one_curve(self):
        ax = self.figure(self.report.plot_phase_plane, made_up_gait(), {}).axes[0]
        entries, labelled = self.legend_and_lines(ax)
        self.assertEqual(entries, ['inner leg standing: theta1 - pi', 'inner leg swinging: theta3'])
        self.assertEqual([line.get_label() for line in labelled], entries)  # one line per entry
        self.assertIn("the outer leg's shank: the same curve", ax.get_title())

    def test_the_phase_plane_draws_both_shanks_when_they_differ(self):
        ax = self.figure(self.report.plot_phase_plane, made_up_gait(outer_swing_scale=1.5), {}).axes[0]
        entries, labelled = self.legend_and_lines(ax)
        self.assertEqual(len(entries), 4, entries)
        self.assertEqual([line.get_label() for line in labelled], entries)  # one line per entry
        self.assertEqual(len(set(entries)), 4)
        self.assertNotIn('the same curve', ax.get_title())

    def test_the_stick_figures_postures_stand_side_by_side(self):
        ax = self.figure(self.report.plot_stick_figure, made_up_gait(), {}, LEGS).axes[0]
        hips = [line.get_xdata()[0] for line in ax.lines if line.get_marker() == 'o']
        self.assertEqual(len(hips), 10)  # every 0.136 s over the last period (1.3 s)
        gaps = [b - a for a, b in zip(hips, hips[1:])]
        self.assertGreater(min(gaps), 0.1, hips)  # the walker itself moves 0.03 m in 0.136 s
        self.assertTrue(ax.get_xlabel() and ax.get_ylabel())


if __name__ == '__main__':
    rosunit.unitrun('walker_analysis', 'bag_report_figures', BagReportFigures)

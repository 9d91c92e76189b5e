#!/usr/bin/python3
"""walker_plots: its --help's own example `--only fig08,fig09` runs, --only's unknown names are
refused naming the known ones, --format pdf and svg write what they claim (a "%PDF-" header, an
<svg> element whose text holds the axis labels), and what the figures are made of (the script's
plotting functions imported, the figures they save kept and inspected): the stick figures' postures
stand side by side (the hips drawn left to right), every panel has axis labels (a panel sharing
its x axis with one below it has that one's), and Fig. 8 leaves out a fixed point where the gait
vanishes and says so. No master, no node: rosunit runs it (catkin's run_tests).

WALKER_PLOTS: another copy of the script to test (e.g. an older one, to see the tests fail);
WALKER_ANALYSIS: the walker_analysis it runs (default: lib/walker_analysis/ of CMAKE_PREFIX_PATH).
"""

import importlib.machinery
import os
import shutil
import subprocess
import tempfile
import types
import unittest

import rosunit

HERE = os.path.dirname(os.path.abspath(__file__))
PLOTS = os.environ.get('WALKER_PLOTS', os.path.join(HERE, '..', '..', 'scripts', 'walker_plots'))


def find_analysis():
    candidates = [os.environ.get('WALKER_ANALYSIS')]
    for prefix in os.environ.get('CMAKE_PREFIX_PATH', '').split(os.pathsep):
        if prefix:
            candidates.append(os.path.join(prefix, 'lib', 'walker_analysis', 'walker_analysis'))
    for c in candidates:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


def load_plots():
    """The script as a module (its functions without a run)."""
    loader = importlib.machinery.SourceFileLoader('walker_plots', PLOTS)
    module = types.ModuleType(loader.name)
    loader.exec_module(module)
    return module


def run_plots(args, timeout=240):
    p = subprocess.run([PLOTS] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, timeout=timeout)
    print('$ walker_plots %s -> %d\n%s%s' % (' '.join(args), p.returncode, p.stderr, p.stdout[-2000:]))
    return p


class FakeData:
    """Data's csv with the rows given per name, no walker_analysis run."""

    def __init__(self, tables):
        self.tables = tables

    def csv(self, name, args):
        return self.tables[name]


def sweep_row(k, step, efficiency):
    """A row of `sweep --param k --csv` with what Fig. 8 draws."""
    return {'k': str(k), 'found': 'true', 'stable': 'true', 'period_s': '1.3', 'velocity_mps': str(step / 0.65),
            'step_length_m': str(step), 'efficiency_paper': str(efficiency), 'multiplier_1': '0.9'}


class Plots(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix='walker_plots_test_')
        cls.tool = find_analysis()
        cls.plots = load_plots()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def setUp(self):
        self.assertIsNotNone(self.tool, 'walker_analysis not found (build walker_analysis)')

    def saved_figures(self, draw, *args):
        """The figures draw(*args) saves, by name (save replaced: nothing written), left open."""
        saved = {}
        original = self.plots.save
        self.plots.save = lambda fig, out, name: saved.__setitem__(name, fig)
        try:
            draw(*args)
        finally:
            self.plots.save = original
        for fig in saved.values():
            self.addCleanup(self.plots.plt.close, fig)
        return saved

    def data(self, name):
        return self.plots.Data(self.tool, os.path.join(self.dir, name), 1)

    def test_the_help_example_only_fig08_fig09_runs(self):
        self.assertIn('--only fig08,fig09', run_plots(['--help']).stdout)
        out = os.path.join(self.dir, 'only')
        p = run_plots(['--tool', self.tool, '--out', out, '--quick', '--threads', '2', '--only', 'fig08,fig09'])
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(sorted(f for f in os.listdir(out) if f != 'data'), ['fig08_gain.png', 'fig09_clearance_k.png'])

    def test_an_unknown_name_in_only_is_refused_with_the_known_ones(self):
        p = run_plots(['--tool', self.tool, '--out', os.path.join(self.dir, 'unknown'), '--only', 'fig08,fig99'])
        self.assertEqual(p.returncode, 1)
        self.assertIn('unknown group or figure in --only: fig99', p.stderr)
        self.assertIn('fig09', p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.dir, 'unknown')))

    def test_format_pdf_and_svg_write_what_they_claim(self):
        for fmt in ('pdf', 'svg'):
            with self.subTest(format=fmt):
                out = os.path.join(self.dir, 'format_' + fmt)
                p = run_plots(['--tool', self.tool, '--out', out, '--format', fmt, '--only', 'fig07'])
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertEqual(sorted(f for f in os.listdir(out) if f != 'data'), ['fig07_knee_torque.' + fmt])
                with open(os.path.join(out, 'fig07_knee_torque.' + fmt), 'rb') as f:
                    content = f.read()
                if fmt == 'pdf':
                    self.assertTrue(content.startswith(b'%PDF-'), content[:20])
                else:
                    self.assertIn(b'<svg', content[:2000])
                    for label in (b'knee torque [N m]', b'angle [rad]', b't [s]'):
                        self.assertIn(label, content)  # text kept as text

    def assert_every_panel_labelled(self, fig, name):
        drawn = [ax for ax in fig.axes if ax.lines or ax.collections or ax.images]
        self.assertTrue(drawn, name)
        for ax in drawn:
            self.assertTrue(ax.get_ylabel(), '%s: a panel without a y label' % name)
            self.assertTrue(ax.get_xlabel() or any(other.get_xlabel() for other in fig.axes if other is not ax
                                                   and ax.get_shared_x_axes().joined(ax, other)),
                            '%s: a panel without an x label' % name)
            self.assertGreaterEqual(ax.yaxis.label.get_size(), 10, name)  # points
            for axis in (ax.xaxis, ax.yaxis):
                self.assertGreaterEqual(axis.get_major_ticks()[0].label1.get_size(), 10, name)

    def hips_drawn(self, ax):
        """The x of the hip markers (the black dots) of a stick figure's panel, in drawing order."""
        return [line.get_xdata()[0] for line in ax.lines if line.get_marker() == 'o']

    def test_the_stick_figures_postures_stand_side_by_side(self):
        figs = self.saved_figures(self.plots.fig_gait, self.data('fig06'), self.dir)
        ax = figs['fig06a_stick_figure'].axes[0]
        hips = self.hips_drawn(ax)
        self.assertEqual(len(hips), 10)  # every 0.136 s over two steps (1.31 s)
        gaps = [b - a for a, b in zip(hips, hips[1:])]
        self.assertGreater(min(gaps), 0.1, hips)  # each further than the last by more than a leg's swing
        for name, fig in figs.items():
            self.assert_every_panel_labelled(fig, name)

    def test_fig13_panels_are_labelled_and_spread(self):
        figs = self.saved_figures(self.plots.fig_shank, self.data('fig12'), self.dir, True)
        fig = figs['fig13_stick_shank_ratio']
        for ax in fig.axes:
            hips = self.hips_drawn(ax)
            self.assertGreaterEqual(len(hips), 12, ax.get_title())
            self.assertGreater(min(b - a for a, b in zip(hips, hips[1:])), 0.05, ax.get_title())
        for name, fig in figs.items():
            self.assert_every_panel_labelled(fig, name)

    def test_every_panel_of_every_figure_has_axis_labels(self):
        d = self.data('all')
        figs = {}
        for group, make in self.plots.FIGURES:
            if group not in ('fig06', 'fig12'):  # drawn by the tests above
                figs.update(self.saved_figures(make, d, self.dir, True))
        self.assertEqual(len(figs), 12, sorted(figs))
        for name, fig in figs.items():
            self.assert_every_panel_labelled(fig, name)

    def test_fig8_leaves_out_where_the_gait_vanishes_and_says_so(self):
        sweep = [sweep_row(2.6, 1.6e-7, 1.4e6)] + [sweep_row(k / 10, 0.02 + k / 1000, 100.0 / k) for k in range(27, 60)]
        clearance = [{'value': '6', 't_s': str(t / 100), 'tip_height_m': '0.01', 'k': '6'} for t in range(10)]
        figs = self.saved_figures(self.plots.fig_gain, FakeData({'sweep_k': sweep, 'clearance_k': clearance}),
                                  self.dir, True)
        fig = figs['fig08_gain']
        efficiency = next(ax for ax in fig.axes if ax.get_ylabel().startswith('efficiency'))
        curve = efficiency.lines[0]  # the data (the lines after it: the paper's k range)
        self.assertLess(max(curve.get_ydata()), 100, curve.get_ydata())
        self.assertLess(efficiency.get_ylim()[1], 100)
        self.assertEqual(min(curve.get_xdata()), 2.7)
        self.assertIn('not drawn: k = 2.6, where the gait vanishes', fig.axes[0].get_title())
        for name, fig in figs.items():
            self.assert_every_panel_labelled(fig, name)


if __name__ == '__main__':
    rosunit.unitrun('walker_analysis', 'plots', Plots)

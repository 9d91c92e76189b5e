#!/usr/bin/python3
"""walker_bag_report counts and names every gait event type and lists every failure as a fall:
a bag made here with the rosbag API (1 s of /joint_states at 1 kHz, two heel strikes, then one
GaitEvent of each of GaitEvent's constants, an INTEGRATION_FAILED among them), its report with
--json and as text. The names and the failure set are walker_msgs.conventions'. No master, no node:
rosunit runs it (catkin's run_tests). WALKER_BAG_REPORT: another copy of the script to test (an
older one, to see this fail: before walker_msgs.conventions the report named an integration
failure "type 11" and did not list it as a fall)."""

import hashlib
import json
import os

import rosunit
from bag_report_support import BagReportTestCase, joint_state, run_report, stamp, write_bag
from walker_msgs import conventions
from walker_msgs.msg import GaitEvent


def event(ms, event_type, description):
    e = GaitEvent(type=event_type, step_index=2, description=description)
    e.header.stamp = stamp(ms)
    e.header.frame_id = 'world'
    if event_type == GaitEvent.HEEL_STRIKE:
        e.step_length_m, e.step_duration_s = 0.2, 0.4
    return e


class BagReportEvents(BagReportTestCase):
    TEMP_PREFIX = 'walker_bag_report_events_'

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.bag = os.path.join(cls.dir, 'events.bag')
        # One event of each type, 10 ms apart after two heel strikes, in the order of the values.
        cls.constants = sorted(conventions.gait_event_constants().items(), key=lambda kv: kv[1])
        events = [(100, GaitEvent.HEEL_STRIKE, 'heel strike 0'), (500, GaitEvent.HEEL_STRIKE, 'heel strike 1')]
        events += [(600 + 10 * k, value, 'a %s here' % name) for k, (name, value) in enumerate(cls.constants)]
        cls.events = events
        # 1 s of /joint_states at 1 kHz, each event after the joint state of its millisecond.
        messages, times = [], []
        for i in range(1000):
            messages.append(('/joint_states', joint_state(i, [0.1, 0.0, 0.2], [0.0, 0.0, 0.0], [0.5, 0.0, 0.0])))
            times.append(stamp(i))
            for ms, event_type, description in events:
                if ms == i:
                    messages.append(('/walker/gait_event', event(ms, event_type, description)))
                    times.append(stamp(i))
        write_bag(cls.bag, messages, times)
        # 300 states, 5 of them sent twice (as the simulator resends in lockstep when no answer
        # comes): the same stamp under a new header.seq, since roscpp numbers every publish.
        cls.resend_bag = os.path.join(cls.dir, 'resends.bag')
        messages, times, seq = [], [], 0
        for i in range(300):
            for _ in range(2 if i % 60 == 30 else 1):
                m = joint_state(i, [0.1, 0.0, 0.2], [0.0, 0.0, 0.0], [0.5, 0.0, 0.0])
                m.header.seq = seq
                seq += 1
                messages.append(('/joint_states', m))
                times.append(stamp(i))
        write_bag(cls.resend_bag, messages, times)

    def run_report(self, *args):
        p = run_report([self.bag, '--no-plots', '--skip-steps', '0'] + list(args), shown=None)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p.stdout

    def test_json_names_every_event_and_lists_every_failure(self):
        m = json.loads(self.run_report('--json'))
        expected = {}
        for _, event_type, _ in self.events:
            name = conventions.EVENT_NAMES[event_type]
            expected[name] = expected.get(name, 0) + 1
        self.assertEqual(m['events'], expected)
        self.assertEqual(m['events']['integration failed'], 1)
        self.assertEqual(m['steps'], 3)
        falls = [(ms / 1000.0 + 1.0, conventions.EVENT_NAMES[t], d) for ms, t, d in self.events
                 if t in conventions.FAILURES]
        self.assertEqual(len(falls), len(conventions.FAILURES))
        self.assertEqual([(f['time_s'], f['type'], f['description']) for f in m['falls']], falls)
        self.assertIn((1.0 + (600 + 10 * GaitEvent.INTEGRATION_FAILED) / 1000.0, 'integration failed',
                       'a INTEGRATION_FAILED here'), [(f['time_s'], f['type'], f['description']) for f in m['falls']])

    def test_json_says_what_made_it(self):
        # Provenance as walker_analysis's JSON has it: program, version, commit, command line, the
        # URDF read (its SHA-256) and the bag; --model identified reads walker_identified.urdf.
        p = run_report([self.bag, '--no-plots', '--json', '--model', 'identified'], shown=None)
        self.assertEqual(p.returncode, 0, p.stderr)
        prov = json.loads(p.stdout)['provenance']
        self.assertEqual(prov['program'], 'walker_bag_report')
        self.assertNotEqual(prov['version'], 'unknown')
        self.assertNotEqual(prov['git_commit'], 'unknown')
        self.assertEqual(prov['command_line'][1:], [self.bag, '--no-plots', '--json', '--model', 'identified'])
        self.assertEqual(len(prov['urdfs']), 1)
        urdf = prov['urdfs'][0]['path']
        self.assertEqual(os.path.basename(urdf), 'walker_identified.urdf')
        with open(urdf, 'rb') as f:
            self.assertEqual(prov['urdfs'][0]['sha256'], hashlib.sha256(f.read()).hexdigest())
        self.assertEqual(prov['bag'], {'path': os.path.abspath(self.bag), 'bytes': os.path.getsize(self.bag)})

    def test_a_resent_state_is_a_duplicate_not_a_state(self):
        # Found by its stamp (before, by its seq: a bag with resends had more states than the
        # simulator published, and bag_record failed so under load).
        p = run_report([self.resend_bag, '--no-plots', '--json'], shown=None)
        self.assertEqual(p.returncode, 0, p.stderr)
        m = json.loads(p.stdout)
        self.assertEqual(m['joint_states'], 305)
        self.assertEqual(m['joint_state_duplicates'], 5)
        self.assertEqual(m['joint_state_seq_gaps'], 0)

    def test_text_lists_the_integration_failure_as_a_fall(self):
        text = self.run_report()
        self.assertNotIn('type 11', text)
        self.assertIn('integration failed 1', text)
        t = 1.0 + (600 + 10 * GaitEvent.INTEGRATION_FAILED) / 1000.0
        self.assertIn('  FALL           t = %.3f s: a INTEGRATION_FAILED here' % t, text.splitlines())
        self.assertEqual(sum(1 for line in text.splitlines() if line.startswith('  FALL ')),
                         len(conventions.FAILURES))


if __name__ == '__main__':
    rosunit.unitrun('walker_analysis', 'bag_report_events', BagReportEvents)

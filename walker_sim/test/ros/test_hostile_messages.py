#!/usr/bin/python3
"""rostest node: messages whose declared counts exceed their bytes, and one far over its topic's
limit, are refused unread by the running suite (real time), counted, with no command timeout and
the controller's memory bounded.

roscpp's deserialiser resizes a vector to the count on the wire before it checks the bytes: a
59-byte JointState claiming 125,000,000 positions made the controller allocate and zero 1 GB, a
20-byte one claiming 2^25 names 1.2 GB, a 75-byte one whose 536,870,913 positions wrap 8 x n to 8
in 32 bits a 4.3 GB vector, and a 100 MB valid JointState stalled it 0.5 s. Here the controller's
and the simulator's subscriptions are open to every publisher (state_source, command_source: "")
so that these messages reach the bounds check at all (by default this node would not even be
connected: test_second_publisher)."""
import io
import os
import struct
import sys
import time
import unittest
import xmlrpc.client

import genpy
import rosgraph
import rospy
import rostest
from sensor_msgs.msg import JointState
from walker_msgs.msg import HipTorque

from suite_probe import SuiteProbe

SMALL_GROWTH_BOUND_KB = 8 * 1024   # the three small messages: at most 8 MB more peak memory
LARGE_GROWTH_BOUND_KB = 160 * 1024  # the 100 MB one: its bytes once, not a deserialised copy
LARGE_BYTES = 100 * 1000 * 1000


def raw_class(real):
    """A message class that publishes given bytes as `real`'s type (md5sum, definition)."""
    class Raw(genpy.Message):
        __slots__ = ['data']
        _slot_types = ['uint8[]']
        _type = real._type
        _md5sum = real._md5sum
        _full_text = real._full_text
        _has_header = False

        def __init__(self, data=b''):
            self.data = data

        def serialize(self, buff):
            buff.write(self.data)
    return Raw


def header(seq=1, stamp_s=0, frame_id=b''):
    return struct.pack('<III', seq, stamp_s, 0) + struct.pack('<I', len(frame_id)) + frame_id


def joint_state_59_bytes():
    m = header() + struct.pack('<I', 1) + struct.pack('<I', 3) + b'hip' + struct.pack('<I', 125000000)
    return m + b'\0' * (59 - len(m))


def joint_state_20_bytes():
    return header() + struct.pack('<I', 1 << 25)


def joint_state_75_bytes():
    m = header() + struct.pack('<I', 0) + struct.pack('<I', 536870913) + b'\0' * 8 + struct.pack('<II', 0, 0)
    return m + b'\0' * (75 - len(m))


def joint_state_100_mb():
    """A well-formed JointState of 100 MB (its positions), far over the topic's limit."""
    names = b''.join(struct.pack('<I', len(n)) + n for n in (b'hip', b'inner_knee', b'outer_knee'))
    head = header() + struct.pack('<I', 3) + names
    count = (LARGE_BYTES - len(head) - 12) // 8
    buf = io.BytesIO()
    buf.write(head + struct.pack('<I', count))
    buf.write(bytes(8 * count))
    buf.write(struct.pack('<II', 0, 0))
    return buf.getvalue()


def hip_torque_20_bytes():
    """A HipTorque whose header claims a 4 GB frame_id in 20 bytes."""
    return struct.pack('<III', 1, 0, 0) + struct.pack('<I', 0xFFFFFFF0) + b'\0' * 4


def peak_rss_kb(node):
    """VmHWM of a node's process (its pid from its own slave API)."""
    uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid(rospy.get_name())
    assert code == 1, 'getPid of %s failed' % node
    with open('/proc/%d/status' % pid) as f:
        for line in f:
            if line.startswith('VmHWM:'):
                return int(line.split()[1])
    raise AssertionError('no VmHWM for %s' % node)


class HostileMessages(unittest.TestCase):
    def test_refused_unread_counted_and_walking_on(self):
        probe = SuiteProbe(self, watch_joint_states=False)  # this node would decode the 100 MB too
        RawJointState, RawHipTorque = raw_class(JointState), raw_class(HipTorque)
        js_pub = rospy.Publisher('/joint_states', RawJointState, queue_size=10, tcp_nodelay=True)
        cmd_pub = rospy.Publisher('/walker/hip_torque', RawHipTorque, queue_size=10, tcp_nodelay=True)
        probe.wait('two heel strikes', lambda: probe.heel_strikes >= 2, 60.0)
        probe.wait_connected(js_pub)
        probe.wait_connected(cmd_pub)
        timeouts = probe.counter('walker_sim', 'command timeouts')
        before_kb = peak_rss_kb('/walker_control')
        tf_before_kb = peak_rss_kb('/walker_state_publisher')

        for data in (joint_state_59_bytes(), joint_state_20_bytes(), joint_state_75_bytes()):
            js_pub.publish(RawJointState(data))
        for _ in range(3):
            cmd_pub.publish(RawHipTorque(hip_torque_20_bytes()))
        probe.wait('the controller to count the three small JointStates',
                   lambda: probe.counter('walker_control', 'rejected: counts beyond the bytes') >= 3, 15.0)
        probe.wait('the simulator to count the three HipTorques',
                   lambda: probe.counter('walker_sim', 'commands rejected: counts beyond the bytes') >= 3, 15.0)
        small_kb = peak_rss_kb('/walker_control')
        self.assertLess(small_kb - before_kb, SMALL_GROWTH_BOUND_KB,
                        'the controller\'s peak memory grew by %d kB on three messages of 20-75 bytes' % (
                            small_kb - before_kb))

        large = joint_state_100_mb()
        self.assertGreater(len(large), LARGE_BYTES - 8)
        js_pub.publish(RawJointState(large))
        del large
        probe.wait('the controller to count the 100 MB JointState as too large',
                   lambda: probe.counter('walker_control', 'rejected: message too large') >= 1, 60.0)
        large_kb = peak_rss_kb('/walker_control')
        # Two more diagnostics of the simulator (1 Hz): its counts include the whole exchange.
        seen = probe.diagnostics_received('walker_sim')
        probe.wait('two more diagnostics', lambda: probe.diagnostics_received('walker_sim') >= seen + 2, 10.0)
        during = probe.counter('walker_sim', 'command timeouts') - timeouts
        self.assertLess(large_kb - before_kb, LARGE_GROWTH_BOUND_KB,
                        'the controller\'s peak memory grew by %d kB on a 100 MB message' % (large_kb - before_kb))

        self.assertEqual(during, 0, 'commands timed out while the messages came')
        tf_growth_kb = peak_rss_kb('/walker_state_publisher') - tf_before_kb
        self.assertLess(tf_growth_kb, SMALL_GROWTH_BOUND_KB,
                        'walker_state_publisher (gated: not connected to this node) grew by %d kB' % tf_growth_kb)
        probe.walking_on()
        self.assertEqual(probe.counter('walker_control', 'rejected: counts beyond the bytes'), 3)
        self.assertEqual(probe.counter('walker_control', 'rejected: message too large'), 1)
        self.assertEqual(probe.counter('walker_sim', 'commands rejected: counts beyond the bytes'), 3)
        refused = probe.value('walker_control', 'last message refused unread', '')
        self.assertIn(rospy.get_name(), refused)
        print('[ MEASURED ] refused unread: 3 small JointStates and 3 HipTorques (counts beyond their bytes), '
              'a 100 MB JointState (too large); the controller\'s peak memory %d kB before, +%d kB after the small '
              'ones, +%d kB after the 100 MB one; walker_state_publisher +%d kB; no command timeout; last refusal: %s' % (
                  before_kb, small_kb - before_kb, large_kb - before_kb, tf_growth_kb, refused))


if __name__ == '__main__':
    rospy.init_node('test_hostile_messages')
    rostest.rosrun('walker_sim', 'hostile_messages', HostileMessages, sys.argv)

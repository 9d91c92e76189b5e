#!/usr/bin/python3
"""rostest node: what another host on the robot's link can reach of walker_demo.

Two network namespaces made for the test, joined by a veth pair: "robot" (198.18.0.1/30, the
RFC 2544 benchmarking range, which exists only inside these namespaces) runs walker_demo with a
master of its own; "peer" (198.18.0.2/30) is the other host on the link. No address is added to
the machine's own network; both namespaces are deleted at the end. Needs root and namespaces
that can be made (walker_ros_utils' test/network_namespaces.py): skipped with one line "needs
network namespaces: ..." otherwise, failed under CI=true.

- Defaults (loopback): from the peer, a connection to the robot's address on any port the demo
  listens on is refused (without the bind library the roscpp nodes' XML-RPC ports took it,
  and with it publisherUpdate and shutdown calls); a listener of the test's own on 0.0.0.0 in the
  robot's namespace is reached, so the path is there.
- ROS_IP=198.18.0.1 (the robot's network, as with walker_bound on the robot): every socket of the
  demo listens on 198.18.0.1 only; the peer reaches those ports (what remains exposed on the
  link); a second address of the robot (198.18.1.1, routed by the peer through the link) and the
  robot's loopback are refused."""
import json
import os
import subprocess
import sys
import unittest

import rospkg
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(rospkg.RosPack().get_path('walker_ros_utils'), 'test'))
import demo_sockets  # noqa: E402
from network_namespaces import NetworkNamespaces  # noqa: E402

ROBOT, PEER, ROBOT_OTHER = '198.18.0.1', '198.18.0.2', '198.18.1.1'
PYTHON = '/usr/bin/python3'
HERE = os.path.dirname(os.path.abspath(__file__))
SERVE_TIMEOUT_S = 150.0
NAMESPACES = NetworkNamespaces(tools=('ip',))

# Connects to each (address, port) of argv[1] (JSON) from where it runs; prints {"addr:port": errno
# name or "connected"}.
PROBE = r'''
import errno, json, socket, sys
out = {}
for address, port in json.loads(sys.argv[1]):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.settimeout(5)
    try:
        s.connect((address, port))
        out['%s:%d' % (address, port)] = 'connected'
    except OSError as e:
        out['%s:%d' % (address, port)] = errno.errorcode.get(e.errno, str(e))
    finally:
        s.close()
print(json.dumps(out))
'''

# A listener on the wildcard address (no bind library): prints its port, serves until stdin closes.
CONTROL = r'''
import socket, sys, threading
s = socket.socket()
s.bind(('0.0.0.0', 0))
s.listen(8)
print(s.getsockname()[1], flush=True)
def accept():
    while True:
        c, _ = s.accept()
        c.close()
threading.Thread(target=accept, daemon=True).start()
sys.stdin.read()
'''


def run(*cmd, **kw):
    return subprocess.run(list(cmd), check=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          timeout=30, **kw).stdout.decode()


class Namespaces:
    def __init__(self):
        tag = os.getpid() % 100000
        self.robot, self.peer = 'walker_robot_%d' % tag, 'walker_peer_%d' % tag
        self.veth_robot, self.veth_peer = 'wkr%d' % tag, 'wkp%d' % tag

    def __enter__(self):
        try:
            run('ip', 'netns', 'add', self.robot)
            run('ip', 'netns', 'add', self.peer)
            run('ip', '-n', self.robot, 'link', 'add', self.veth_robot, 'type', 'veth', 'peer', 'name', self.veth_peer,
                'netns', self.peer)
            run('ip', '-n', self.robot, 'addr', 'add', ROBOT + '/30', 'dev', self.veth_robot)
            run('ip', '-n', self.robot, 'addr', 'add', ROBOT_OTHER + '/32', 'dev', 'lo')
            run('ip', '-n', self.peer, 'addr', 'add', PEER + '/30', 'dev', self.veth_peer)
            for ns, dev in ((self.robot, self.veth_robot), (self.peer, self.veth_peer)):
                run('ip', '-n', ns, 'link', 'set', 'lo', 'up')
                run('ip', '-n', ns, 'link', 'set', dev, 'up')
            run('ip', '-n', self.peer, 'route', 'add', ROBOT_OTHER + '/32', 'via', ROBOT)
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc):
        for ns in (self.robot, self.peer):
            subprocess.run(['ip', 'netns', 'del', ns], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def probe(self, targets, ns=None):
        return json.loads(run('ip', 'netns', 'exec', ns or self.peer, PYTHON, '-c', PROBE, json.dumps(targets)))


class DemoFromTheLink(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        NAMESPACES.check()

    def setUp(self):
        NAMESPACES.skip_unless_available(self)

    def serve(self, ns, env_extra):
        """walker_demo in the robot's namespace (demo_sockets.py serve); returns (process, report)."""
        env = dict(os.environ, **env_extra)
        for name in ('ROS_HOSTNAME', 'LD_PRELOAD', 'WALKER_BIND_ADDRESS'):
            env.pop(name, None)
        if 'ROS_IP' not in env_extra:
            env.pop('ROS_IP', None)
        port = 11311  # inside the robot's own namespace: no other master there
        proc = subprocess.Popen(['ip', 'netns', 'exec', ns.robot, PYTHON, os.path.join(HERE, 'demo_sockets.py'), 'serve',
                                 str(port), 'mode:=realtime', 'duration:=300', 'rviz:=false'],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env, start_new_session=True)
        line = proc.stdout.readline()
        if not line:
            proc.wait(timeout=SERVE_TIMEOUT_S)
            proc.stdin.close()
            proc.stdout.close()
            self.fail('demo_sockets.py serve ended (%s) before it reported (its error above)' % proc.returncode)
        return proc, json.loads(line)

    def finish(self, proc):
        out, _ = proc.communicate(b'stop\n', timeout=SERVE_TIMEOUT_S)
        end = json.loads(out.decode().strip().splitlines()[-1])
        self.assertEqual(end['left'], [], 'processes left after Ctrl-C: %s' % end['left'])
        self.assertEqual(end['exit_code'], 0, 'walker_demo ended with %s:\n%s' % (end['exit_code'], end['log']))

    def control_listener(self, ns):
        proc = subprocess.Popen(['ip', 'netns', 'exec', ns.robot, PYTHON, '-c', CONTROL], stdin=subprocess.PIPE,
                                stdout=subprocess.PIPE)
        return proc, int(proc.stdout.readline())

    def test_loopback_demo_is_unreachable_from_the_link(self):
        with Namespaces() as ns:
            control, control_port = self.control_listener(ns)
            try:
                proc, report = self.serve(ns, {})
            except BaseException:
                control.kill()
                control.wait(timeout=10)
                raise
            try:
                sockets = report['sockets']
                ports = sorted(set(s['port'] for s in sockets if s['proto'].startswith('tcp')))
                print('robot: walker_demo listens on\n%s' % demo_sockets.describe(sockets))
                self.assertTrue(report['joint_states_connected'], 'the demo\'s nodes did not connect')
                self.assertGreaterEqual(len(ports), 10, 'too few listening ports found: %s' % ports)
                result = ns.probe([[ROBOT, p] for p in ports] + [[ROBOT, control_port]])
                print('peer %s -> robot %s: %s' % (PEER, ROBOT, result))
                self.assertEqual(result.pop('%s:%d' % (ROBOT, control_port)), 'connected',
                                 'the peer cannot reach even a 0.0.0.0 listener: the test set-up is broken')
                reached = sorted(k for k, v in result.items() if v != 'ECONNREFUSED')
                self.assertEqual(reached, [], 'from the link, the demo\'s ports %s answer (or time out): %s'
                                 % (reached, result))
            finally:
                control.stdin.close()
                control.wait(timeout=10)
                self.finish(proc)

    def test_demo_bound_to_the_link_address(self):
        with Namespaces() as ns:
            proc, report = self.serve(ns, {'ROS_IP': ROBOT})
            try:
                sockets = report['sockets']
                print('robot: walker_demo (ROS_IP=%s) listens on\n%s' % (ROBOT, demo_sockets.describe(sockets)))
                self.assertTrue(report['joint_states_connected'], 'the demo\'s nodes did not connect over %s' % ROBOT)
                elsewhere = [s for s in sockets if s['address'] != ROBOT]
                if elsewhere:
                    self.fail('sockets not on %s:\n%s' % (ROBOT, demo_sockets.describe(elsewhere)))
                ports = sorted(set(s['port'] for s in sockets if s['proto'].startswith('tcp')))
                self.assertGreaterEqual(len(ports), 10, 'too few listening ports found: %s' % ports)
                result = ns.probe([[a, p] for a in (ROBOT, ROBOT_OTHER) for p in ports])
                print('peer %s -> robot: %s' % (PEER, result))
                on_link = {k: v for k, v in result.items() if k.startswith(ROBOT + ':')}
                self.assertEqual(sorted(set(on_link.values())), ['connected'],
                                 'the link address: every port reachable (what remains exposed): %s' % on_link)
                other = {k: v for k, v in result.items() if k.startswith(ROBOT_OTHER + ':')}
                self.assertEqual(sorted(set(other.values())), ['ECONNREFUSED'],
                                 'another address of the robot: every port refused: %s' % other)
                local = ns.probe([['127.0.0.1', p] for p in ports], ns=ns.robot)
                print('robot -> its own 127.0.0.1: %s' % local)
                self.assertEqual(sorted(set(local.values())), ['ECONNREFUSED'],
                                 'the robot\'s loopback: every port refused: %s' % local)
            finally:
                self.finish(proc)


if __name__ == '__main__':
    try:
        rostest.rosrun('walker_sim', 'demo_netns', DemoFromTheLink, sys.argv)
    finally:
        NAMESPACES.mark_skips_in_junit(sys.argv)

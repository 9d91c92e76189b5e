#!/usr/bin/python3
"""walker_firewall on a robot made of network namespaces of the test's own (root, ip and nft
needed, and namespaces that can be made: skipped with one line "needs network namespaces: ..."
otherwise, failed under CI=true; network_namespaces.py). Nothing is added to the machine's own
network.

  robot (ns)  wkl 198.18.0.1/29 -- veth -- link (ns) 198.18.0.2 (the listed peer), 198.18.0.3 (not)
              wko 198.18.0.9/30 -- veth -- other (ns) 198.18.0.10, routed to 198.18.0.0/29 via .9

(198.18.0.0/15: RFC 2544's benchmarking range, here only inside these namespaces.) On the robot
a "node" listens under walker_bound --address 198.18.0.1 (its wildcard bind goes to the link
address, as every ROS socket does) and a control listens on 0.0.0.0 without it.

  walker_firewall_test.py --library=PATH/libwalker_bind.so [--gtest_output=xml:FILE]"""
import json
import os
import subprocess
import sys
import unittest

import rosunit
from library_argument import library_argument
from network_namespaces import NetworkNamespaces

PKG = 'walker_ros_utils'
HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(os.path.dirname(HERE), 'scripts')
PYTHON = '/usr/bin/python3'
ROBOT, PEER, STRANGER = '198.18.0.1', '198.18.0.2', '198.18.0.3'
ROBOT_OTHER, OTHER = '198.18.0.9', '198.18.0.10'
LIBRARY = None
NAMESPACES = NetworkNamespaces(tools=('ip', 'nft'))

# Listens on argv[1] (TCP and UDP, port 0); prints [tcp port, udp port]; answers UDP datagrams;
# serves until stdin closes.
LISTENER = r'''
import socket, sys, threading
t = socket.socket(); t.bind((sys.argv[1], 0)); t.listen(16)
u = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); u.bind((sys.argv[1], 0))
print('%s %d %d' % (t.getsockname()[0], t.getsockname()[1], u.getsockname()[1]), flush=True)
def tcp():
    while True:
        c, _ = t.accept(); c.close()
def udp():
    while True:
        data, peer = u.recvfrom(100); u.sendto(data, peer)
threading.Thread(target=tcp, daemon=True).start()
threading.Thread(target=udp, daemon=True).start()
sys.stdin.read()
'''

# argv[1]: JSON [[source, address, tcp port, udp port], ...]: connects / sends a datagram from
# source to each (in parallel, 2 s timeout); prints {"src>addr:port/proto": "connected" | "answered" | errno}.
PROBE = r'''
import errno, json, socket, sys, threading
out = {}
def tcp(src, addr, port):
    s = socket.socket(); s.settimeout(2)
    try:
        s.bind((src, 0)); s.connect((addr, port)); r = 'connected'
    except OSError as e:
        r = 'timeout' if isinstance(e, socket.timeout) else errno.errorcode.get(e.errno, str(e))
    s.close(); out['%s>%s:%d/tcp' % (src, addr, port)] = r
def udp(src, addr, port):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.settimeout(2)
    try:
        s.bind((src, 0)); s.sendto(b'ping', (addr, port)); s.recvfrom(100); r = 'answered'
    except OSError as e:
        r = 'timeout' if isinstance(e, socket.timeout) else errno.errorcode.get(e.errno, str(e))
    s.close(); out['%s>%s:%d/udp' % (src, addr, port)] = r
threads = []
for src, addr, tport, uport in json.loads(sys.argv[1]):
    threads.append(threading.Thread(target=tcp, args=(src, addr, tport)))
    if uport:
        threads.append(threading.Thread(target=udp, args=(src, addr, uport)))
for t in threads: t.start()
for t in threads: t.join()
print(json.dumps(out))
'''


def run(*cmd, check=True):
    p = subprocess.run(list(cmd), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60)
    if check and p.returncode != 0:
        raise AssertionError('%s: exit %d: %s' % (' '.join(cmd), p.returncode, p.stdout.decode()))
    return p


class WalkerFirewall(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        NAMESPACES.check()

    def setUp(self):
        NAMESPACES.skip_unless_available(self)
        tag = os.getpid() % 100000
        self.robot, self.link, self.other = ('walker_fw_%s_%d' % (n, tag) for n in ('robot', 'link', 'other'))
        self.listeners = []
        try:
            for ns in (self.robot, self.link, self.other):
                run('ip', 'netns', 'add', ns)
                run('ip', '-n', ns, 'link', 'set', 'lo', 'up')
            run('ip', '-n', self.robot, 'link', 'add', 'wkl', 'type', 'veth', 'peer', 'name', 'wkl', 'netns', self.link)
            run('ip', '-n', self.robot, 'link', 'add', 'wko', 'type', 'veth', 'peer', 'name', 'wko', 'netns', self.other)
            for ns, dev, addresses in ((self.robot, 'wkl', [ROBOT + '/29']), (self.link, 'wkl', [PEER + '/29', STRANGER + '/29']),
                                       (self.robot, 'wko', [ROBOT_OTHER + '/30']), (self.other, 'wko', [OTHER + '/30'])):
                for a in addresses:
                    run('ip', '-n', ns, 'addr', 'add', a, 'dev', dev)
                run('ip', '-n', ns, 'link', 'set', dev, 'up')
            run('ip', '-n', self.other, 'route', 'add', '198.18.0.0/29', 'via', ROBOT_OTHER)
            # The "node": a wildcard bind under walker_bound; the control: 0.0.0.0, no library.
            self.node = self.listen([os.path.join(SCRIPTS, 'walker_bound'), '--address', ROBOT], '0.0.0.0')
            self.control = self.listen([], '0.0.0.0')
        except BaseException:
            self.tearDown()
            raise

    def tearDown(self):
        for proc in self.listeners:
            proc.kill()
            proc.wait(timeout=10)
            proc.stdin.close()
            proc.stdout.close()
        for ns in (self.robot, self.link, self.other):
            subprocess.run(['ip', 'netns', 'del', ns], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def listen(self, prefix, address):
        env = dict(os.environ, CMAKE_PREFIX_PATH=os.path.dirname(os.path.dirname(os.path.dirname(LIBRARY))))
        for name in ('LD_PRELOAD', 'WALKER_BIND_ADDRESS', 'ROS_IP', 'ROS_HOSTNAME'):
            env.pop(name, None)
        proc = subprocess.Popen(['ip', 'netns', 'exec', self.robot] + prefix + [PYTHON, '-c', LISTENER, address],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env)
        self.listeners.append(proc)
        bound, tcp, udp = proc.stdout.readline().decode().split()
        return bound, int(tcp), int(udp)

    def probe(self, ns, targets):
        return json.loads(run('ip', 'netns', 'exec', ns, PYTHON, '-c', PROBE, json.dumps(targets)).stdout)

    def firewall(self, *args, check=True):
        return run('ip', 'netns', 'exec', self.robot, os.path.join(SCRIPTS, 'walker_firewall'), *args, check=check)

    def reach(self):
        """What each source reaches: the node and the control on the link address, the control on
        the other interface's address."""
        _, node_tcp, node_udp = self.node
        _, control_tcp, control_udp = self.control
        link = self.probe(self.link, [[src, ROBOT, node_tcp, node_udp] for src in (PEER, STRANGER)]
                          + [[src, ROBOT, control_tcp, control_udp] for src in (PEER, STRANGER)])
        other = self.probe(self.other, [[OTHER, ROBOT, node_tcp, node_udp], [OTHER, ROBOT_OTHER, control_tcp, 0]])
        link.update(other)
        return link

    def expect(self, result, expected):
        self.assertEqual({k: result[k] for k in expected}, expected, json.dumps(result, indent=1))

    def test_walker_bound_binds_the_link_address(self):
        self.assertEqual(self.node[0], ROBOT)
        self.assertEqual(self.control[0], '0.0.0.0')

    def test_without_firewall_everyone_reaches_the_node(self):
        # The weak host model: from another network, through another interface, too.
        r = self.reach()
        _, nt, nu = self.node
        self.expect(r, {'%s>%s:%d/tcp' % (PEER, ROBOT, nt): 'connected', '%s>%s:%d/tcp' % (STRANGER, ROBOT, nt): 'connected',
                        '%s>%s:%d/udp' % (STRANGER, ROBOT, nu): 'answered',
                        '%s>%s:%d/tcp' % (OTHER, ROBOT, nt): 'connected'})

    def test_firewall_admits_only_the_listed_peers_through_the_link(self):
        print(self.firewall('apply', '--interface', 'wkl', '--address', ROBOT, '--allow', PEER).stdout.decode())
        r = self.reach()
        print(json.dumps(r, indent=1))
        _, nt, nu = self.node
        _, ct, cu = self.control
        self.expect(r, {
            # the listed peer: everything, TCP and UDP
            '%s>%s:%d/tcp' % (PEER, ROBOT, nt): 'connected', '%s>%s:%d/udp' % (PEER, ROBOT, nu): 'answered',
            '%s>%s:%d/tcp' % (PEER, ROBOT, ct): 'connected',
            # anyone else on the link: nothing, on any port
            '%s>%s:%d/tcp' % (STRANGER, ROBOT, nt): 'timeout', '%s>%s:%d/udp' % (STRANGER, ROBOT, nu): 'timeout',
            '%s>%s:%d/tcp' % (STRANGER, ROBOT, ct): 'timeout', '%s>%s:%d/udp' % (STRANGER, ROBOT, cu): 'timeout',
            # the link address from another interface: dropped; that interface itself: untouched
            '%s>%s:%d/tcp' % (OTHER, ROBOT, nt): 'timeout', '%s>%s:%d/tcp' % (OTHER, ROBOT_OTHER, ct): 'connected'})
        # apply again replaces the table (one table, the new peer list); remove restores everything
        self.firewall('apply', '--interface', 'wkl', '--address', ROBOT, '--allow', STRANGER + ',' + PEER)
        tables = run('ip', 'netns', 'exec', self.robot, 'nft', 'list', 'tables').stdout.decode().split('\n')
        self.assertEqual([t for t in tables if 'walker_ros' in t], ['table inet walker_ros'])
        self.expect(self.reach(), {'%s>%s:%d/tcp' % (STRANGER, ROBOT, nt): 'connected',
                                   '%s>%s:%d/tcp' % (OTHER, ROBOT, nt): 'timeout'})
        self.firewall('remove')
        self.assertNotIn('walker_ros', run('ip', 'netns', 'exec', self.robot, 'nft', 'list', 'tables').stdout.decode())
        self.expect(self.reach(), {'%s>%s:%d/tcp' % (OTHER, ROBOT, nt): 'connected'})

    def test_firewall_refuses_bad_arguments(self):
        for args, why in ((['apply', '--allow', PEER], b'--interface IF is required'),
                          (['apply', '--interface', 'wkl'], b'no --allow PEER'),
                          (['apply', '--interface', 'wkl', '--allow', 'robot.local'], b'not an IPv4 or IPv6'),
                          (['apply', '--interface', 'lo', '--allow', PEER], b'not an interface name')):
            p = self.firewall(*args, check=False)
            self.assertEqual(p.returncode, 2, (args, p.stdout))
            self.assertIn(why, p.stdout)
        self.assertNotIn('walker_ros', run('ip', 'netns', 'exec', self.robot, 'nft', 'list', 'tables').stdout.decode())


if __name__ == '__main__':
    LIBRARY = library_argument('walker_firewall_test.py')
    try:
        rosunit.unitrun(PKG, 'walker_firewall', WalkerFirewall)
    finally:
        NAMESPACES.mark_skips_in_junit(sys.argv)

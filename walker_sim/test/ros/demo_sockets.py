#!/usr/bin/python3
"""Helpers of the network tests (test_demo_loopback.py, test_demo_netns.py): start walker_demo with
a master of its own, wait until every node of its launch is registered and answering, list the
listening sockets of the demo's whole process tree, stop it.

Run as a script inside a network namespace (test_demo_netns.py does, through `ip netns exec`):
  demo_sockets.py serve PORT [LAUNCH_ARG...]
starts walker_demo there (ROS_MASTER_URI=http://$ROS_IP:PORT, or 127.0.0.1), prints one JSON line
{"sockets": [...], "nodes": {...}, "joint_states_connected": bool}, waits for a line on stdin, stops the
demo and prints {"exit_code": N, "left": [pids still alive]}."""
import ipaddress
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from xmlrpc.client import ServerProxy

import psutil

START_TIMEOUT_S = 90.0
STOP_TIMEOUT_S = 30.0
TCP_LISTEN = '0A'
TCP_STATES = {'01': 'ESTABLISHED', '07': 'CLOSE', '0A': 'LISTEN'}


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def demo_env(home, port, host='127.0.0.1', **extra):
    """walker_demo's default environment: no ROS_IP, ROS_HOSTNAME or preload of the caller's."""
    env = dict(os.environ, ROS_HOME=home, ROS_LOG_DIR=os.path.join(home, 'log'),
               ROS_MASTER_URI='http://%s:%d' % (host, port))
    for name in ('ROS_IP', 'ROS_HOSTNAME', 'WALKER_BIND_ADDRESS', 'LD_PRELOAD', 'ROS_IPV6'):
        env.pop(name, None)
    env.update(extra)
    return env


def launch_nodes(args, env):
    """The node names walker_sim.launch starts with these arguments (roslaunch --nodes), + rosout."""
    out = subprocess.run(['roslaunch', '--nodes', 'walker_sim', 'walker_sim.launch'] + list(args),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env, check=True,
                         timeout=60).stdout.decode()
    return sorted(set(line.strip() for line in out.splitlines() if line.startswith('/')) | {'/rosout'})


def start_demo(args, env, log_path):
    with open(log_path, 'wb') as log:
        return subprocess.Popen(['rosrun', 'walker_sim', 'walker_demo'] + list(args), stdout=log,
                                stderr=subprocess.STDOUT, env=env, start_new_session=True)


def call(uri, method, *args):
    """One XML-RPC call of the ROS API (caller id /demo_sockets), its connection closed after."""
    with ServerProxy(uri) as proxy:
        return getattr(proxy, method)('/demo_sockets', *args)


def wait_for_nodes(master_uri, names, proc, timeout=START_TIMEOUT_S):
    """{name: (xmlrpc uri, pid)} once every node is registered and answers getPid; raises on a
    timeout or when the launch ends first."""
    deadline = time.monotonic() + timeout
    found = {}
    last_error = None
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError('walker_demo ended (%s) before its nodes were up; missing %s'
                               % (proc.returncode, sorted(set(names) - set(found))))
        for name in names:
            if name in found:
                continue
            try:
                code, _, uri = call(master_uri, 'lookupNode', name)
                if code == 1:
                    code, _, pid = call(uri, 'getPid')
                    if code == 1:
                        found[name] = (uri, pid)
            except (OSError, ValueError) as e:  # master or node not listening yet
                last_error = e
        if len(found) == len(names):
            return found
        time.sleep(0.1)
    raise RuntimeError('nodes not up within %g s: missing %s (last error: %s)'
                       % (timeout, sorted(set(names) - set(found)), last_error))


def wait_for_outbound(node_uri, topic, subscriber, timeout=START_TIMEOUT_S):
    """True once the node (a publisher of topic) has a connected outbound connection on topic to
    subscriber. (The suite's subscribers read over connections of their own, which roscpp's
    getBusInfo does not list on their side: walker_ros_utils/guarded_subscriber.h.)"""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        code, _, info = call(node_uri, 'getBusInfo')
        if code == 1 and any(c[1] == subscriber and c[2] == 'o' and c[4] == topic and (len(c) < 6 or c[5])
                             for c in info):
            return True
        time.sleep(0.1)
    return False


def process_tree(root):
    """root and every process descended from it."""
    try:
        children = [c.pid for c in psutil.Process(root).children(recursive=True)]
    except psutil.NoSuchProcess:
        children = []
    return sorted([root] + children)


def _address(hex_address, v6):
    if not v6:
        return str(ipaddress.IPv4Address(bytes.fromhex(hex_address)[::-1]))
    raw = bytes.fromhex(hex_address)
    return str(ipaddress.IPv6Address(b''.join(raw[i:i + 4][::-1] for i in range(0, 16, 4))))


def listening_sockets(pids):
    """Every listening TCP socket and every UDP socket of these processes:
    [{'pid', 'comm', 'proto', 'address', 'port'}], from /proc/PID/net/* matched to /proc/PID/fd."""
    result = []
    for pid in pids:
        try:
            inodes = set()
            for fd in os.listdir('/proc/%d/fd' % pid):
                try:
                    target = os.readlink('/proc/%d/fd/%s' % (pid, fd))
                except OSError:
                    continue
                if target.startswith('socket:['):
                    inodes.add(target[8:-1])
            with open('/proc/%d/comm' % pid) as f:
                comm = f.read().strip()
            for proto in ('tcp', 'tcp6', 'udp', 'udp6'):
                with open('/proc/%d/net/%s' % (pid, proto)) as f:
                    next(f)
                    for line in f:
                        fields = line.split()
                        local, state, inode = fields[1], fields[3], fields[9]
                        if inode not in inodes or (proto.startswith('tcp') and state != TCP_LISTEN):
                            continue
                        hex_address, hex_port = local.split(':')
                        result.append({'pid': pid, 'comm': comm, 'proto': proto,
                                       'address': _address(hex_address, proto.endswith('6')),
                                       'port': int(hex_port, 16)})
        except OSError:  # the process ended meanwhile
            continue
    return result


def is_loopback(address):
    a = ipaddress.ip_address(address)
    if isinstance(a, ipaddress.IPv6Address) and a.ipv4_mapped is not None:
        a = a.ipv4_mapped
    return a.is_loopback


def describe(sockets):
    return '\n'.join('  %(comm)s[%(pid)d] %(proto)s %(address)s:%(port)d' % s for s in sockets)


def stop_demo(proc):
    """SIGINT to the launch (as Ctrl-C); SIGKILL to its session after STOP_TIMEOUT_S. Returns the
    exit code (None if it had to be killed)."""
    if proc.poll() is None:
        try:
            os.killpg(proc.pid, signal.SIGINT)
        except ProcessLookupError:
            pass
    try:
        return proc.wait(timeout=STOP_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        return None


def alive(pids):
    left = []
    for pid in pids:
        try:
            with open('/proc/%d/stat' % pid) as f:
                if f.read().rsplit(')', 1)[1].split()[0] != 'Z':
                    left.append(pid)
        except OSError:
            pass
    return left


class Demo:
    """walker_demo with a master of its own: `with Demo(args) as d:` d.nodes, d.tree, d.sockets."""

    def __init__(self, args, host='127.0.0.1', port=None, **env):
        self.args = list(args)
        self.home = tempfile.mkdtemp(prefix='walker_demo_net_')
        self.port = port or free_port()
        self.env = demo_env(self.home, self.port, host, **env)
        self.master_uri = self.env['ROS_MASTER_URI']
        self.log_path = os.path.join(self.home, 'walker_demo.log')
        self.proc = None

    def __enter__(self):
        names = launch_nodes(self.args, self.env)
        self.proc = start_demo(self.args, self.env, self.log_path)
        try:
            self.nodes = wait_for_nodes(self.master_uri, names, self.proc)
            self.tree = process_tree(self.proc.pid)
            self.sockets = listening_sockets(self.tree)
        except RuntimeError as e:
            stop_demo(self.proc)
            raise RuntimeError('%s; walker_demo\'s output ends:\n%s' % (e, self.log())) from None
        except BaseException:
            stop_demo(self.proc)
            raise
        return self

    def log(self, tail=3000):
        try:
            with open(self.log_path, 'rb') as f:
                return f.read().decode(errors='replace')[-tail:]
        except OSError:
            return ''

    def stop(self):
        """(exit code, pids of the tree still alive)."""
        tree = process_tree(self.proc.pid) if self.proc.poll() is None else self.tree
        code = stop_demo(self.proc)
        return code, alive(tree)

    def __exit__(self, *exc):
        if self.proc is not None and self.proc.poll() is None:
            stop_demo(self.proc)


def serve(argv):
    port, args = int(argv[0]), argv[1:]
    host = os.environ.get('ROS_IP', '127.0.0.1')
    extra = {'ROS_IP': host} if 'ROS_IP' in os.environ else {}
    demo = Demo(args, host=host, port=port, **extra)
    with demo:
        connected = wait_for_outbound(demo.nodes['/walker_sim'][0], '/joint_states', '/walker_state_publisher')
        print(json.dumps({'sockets': demo.sockets, 'nodes': demo.nodes, 'tree': demo.tree,
                          'joint_states_connected': connected}), flush=True)
        sys.stdin.readline()
        code, left = demo.stop()
        print(json.dumps({'exit_code': code, 'left': left, 'log': demo.log()}), flush=True)
    if code == 0:
        shutil.rmtree(demo.home, ignore_errors=True)


if __name__ == '__main__':
    if len(sys.argv) >= 3 and sys.argv[1] == 'serve':
        serve(sys.argv[2:])
    else:
        sys.stderr.write(__doc__)
        sys.exit(2)

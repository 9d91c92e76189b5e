#!/usr/bin/python3
"""libwalker_bind.so and walker_bound: wildcard binds go to the configured address, nothing else
changes, and with no usable address a wildcard bind fails instead of listening everywhere.

  walker_bind_test.py --library=PATH/libwalker_bind.so [--gtest_output=xml:FILE]

Each case runs a small Python program (Python's socket module calls libc's bind() and listen(),
as roscpp and rospy do) with the library preloaded and prints what the kernel bound."""
import json
import os
import subprocess
import sys
import unittest

import rosunit
from library_argument import library_argument

PKG = 'walker_ros_utils'
HERE = os.path.dirname(os.path.abspath(__file__))
WALKER_BOUND = os.path.join(os.path.dirname(HERE), 'scripts', 'walker_bound')
PYTHON = '/usr/bin/python3'
LIBRARY = None

# Binds the sockets of argv[1] (JSON [[family, type, address], ...]; "listen" as the address: a TCP
# socket that listens unbound) and prints [[address, port] or "errno NAME"].
BINDER = r'''
import errno, json, socket, sys
out = []
for family, kind, address in json.loads(sys.argv[1]):
    fam = socket.AF_INET6 if family == 6 else socket.AF_INET
    s = socket.socket(fam, socket.SOCK_DGRAM if kind == 'udp' else socket.SOCK_STREAM)
    try:
        if address == 'listen':
            s.listen(1)
        else:
            s.bind((address, 0))
            if kind == 'tcp':
                s.listen(1)
        out.append(list(s.getsockname()[:2]))
    except OSError as e:
        out.append('errno ' + errno.errorcode.get(e.errno, str(e.errno)))
    finally:
        s.close()
print(json.dumps(out))
'''


def clean_env(**extra):
    env = dict(os.environ)
    for name in ('LD_PRELOAD', 'WALKER_BIND_ADDRESS', 'ROS_IP', 'ROS_HOSTNAME'):
        env.pop(name, None)
    env.update(extra)
    return env


def bind_under(cases, preload=True, command=None, **env):
    """(what each case bound, stderr) with the library preloaded (or under `command`)."""
    environment = clean_env(**env)
    if preload:
        environment['LD_PRELOAD'] = LIBRARY
    argv = (command or []) + [PYTHON, '-c', BINDER, json.dumps(cases)]
    proc = subprocess.run(argv, env=environment, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30)
    if proc.returncode != 0:
        raise AssertionError('%s exited %d: %s' % (argv[0], proc.returncode, proc.stderr.decode()))
    return json.loads(proc.stdout), proc.stderr.decode()


def bound(cmd_args, **env):
    environment = clean_env(**env)
    return subprocess.run([WALKER_BOUND] + cmd_args, env=environment, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, timeout=30)


class WalkerBind(unittest.TestCase):
    def test_without_the_library_wildcards_stay(self):
        # The control: what the ROS processes do on their own.
        out, _ = bind_under([[4, 'tcp', '0.0.0.0'], [6, 'tcp', '::']], preload=False)
        self.assertEqual([a for a, _ in out], ['0.0.0.0', '::'])

    def test_ipv4_wildcards_go_to_the_address(self):
        out, err = bind_under([[4, 'tcp', '0.0.0.0'], [4, 'tcp', ''], [4, 'udp', '0.0.0.0'], [4, 'tcp', 'listen']],
                              WALKER_BIND_ADDRESS='127.0.0.1')
        self.assertEqual([a for a, _ in out], ['127.0.0.1'] * 4, out)
        self.assertTrue(all(p > 0 for _, p in out), out)
        self.assertEqual(err, '')

    def test_ipv6_wildcard(self):
        out, _ = bind_under([[6, 'tcp', '::'], [6, 'udp', '::']], WALKER_BIND_ADDRESS='127.0.0.1')
        self.assertEqual([a for a, _ in out], ['::ffff:127.0.0.1'] * 2, 'an IPv4 address: IPv4 only')
        out, _ = bind_under([[6, 'tcp', '::'], [6, 'tcp', 'listen']], WALKER_BIND_ADDRESS='::1')
        self.assertEqual([a for a, _ in out], ['::1', '::1'])

    def test_specific_addresses_are_left_alone(self):
        out, _ = bind_under([[4, 'tcp', '127.0.0.2'], [6, 'tcp', '::1']], WALKER_BIND_ADDRESS='127.0.0.1')
        self.assertEqual([a for a, _ in out], ['127.0.0.2', '::1'])

    def test_ros_ip_is_the_default(self):
        out, _ = bind_under([[4, 'tcp', '0.0.0.0']], ROS_IP='127.0.0.3')
        self.assertEqual(out[0][0], '127.0.0.3')
        out, _ = bind_under([[4, 'tcp', '0.0.0.0']], ROS_IP='127.0.0.3', WALKER_BIND_ADDRESS='127.0.0.4')
        self.assertEqual(out[0][0], '127.0.0.4')

    def test_fails_closed(self):
        for env, why in (({}, 'neither WALKER_BIND_ADDRESS nor ROS_IP is set'),
                         ({'WALKER_BIND_ADDRESS': 'robot.local'}, 'is not an IP address'),
                         ({'WALKER_BIND_ADDRESS': '::1'}, 'has no IPv4 form')):
            out, err = bind_under([[4, 'tcp', '0.0.0.0'], [4, 'udp', ''], [4, 'tcp', 'listen']], **env)
            self.assertEqual(out, ['errno EADDRNOTAVAIL'] * 3, env)
            self.assertIn(why, err)
            self.assertEqual(err.count('libwalker_bind:'), 1, 'one line per process: %r' % err)
        # A specific address still binds.
        out, _ = bind_under([[4, 'tcp', '127.0.0.1']])
        self.assertEqual(out[0][0], '127.0.0.1')

    def test_walker_bound_preloads_into_the_whole_tree(self):
        # bash -c: a grandchild of walker_bound, as the nodes are of roslaunch.
        out, _ = bind_under([[4, 'tcp', '0.0.0.0'], [6, 'udp', '::']], preload=False,
                            command=[WALKER_BOUND, '--address', '127.0.0.5', 'bash', '-c', '"$@"', 'bash'])
        self.assertEqual([a for a, _ in out], ['127.0.0.5', '::ffff:127.0.0.5'])

    def test_walker_bound_environment(self):
        p = bound(['env'], ROS_IP='127.0.0.1', ROS_HOSTNAME='walker-host')
        self.assertEqual(p.returncode, 0, p.stderr)
        env = dict(line.split('=', 1) for line in p.stdout.decode().splitlines() if '=' in line)
        self.assertEqual(env['WALKER_BIND_ADDRESS'], '127.0.0.1')
        self.assertEqual(env['ROS_IP'], '127.0.0.1')
        self.assertNotIn('ROS_HOSTNAME', env)
        self.assertTrue(env['LD_PRELOAD'].split(':')[0].endswith('/libwalker_bind.so'), env['LD_PRELOAD'])
        self.assertIn(b'unsetting ROS_HOSTNAME', p.stderr)

    def test_walker_bound_refuses(self):
        for args, env, why in (
                (['true'], {}, b'no address'),
                (['--address', 'robot.local', 'true'], {}, b'not an IPv4 or IPv6 address'),
                (['--address', '127.0.0.1', 'true'], {'ROS_IP': '127.0.0.2'}, b'would advertise one'),
                (['--address', '198.18.255.254', 'true'], {}, b'not an address of this machine')):
            p = bound(args, **env)
            self.assertEqual(p.returncode, 2, (args, env, p.stderr))
            self.assertIn(why, p.stderr)


if __name__ == '__main__':
    LIBRARY = library_argument('walker_bind_test.py')
    os.environ['CMAKE_PREFIX_PATH'] = os.path.dirname(os.path.dirname(os.path.dirname(LIBRARY))) + ':' + \
        os.environ.get('CMAKE_PREFIX_PATH', '')
    rosunit.unitrun(PKG, 'walker_bind', WalkerBind)

#!/usr/bin/python3
"""Every documented command runs as written.

  tools/check-doc-commands.py [--list] [--long | --long-only] [--only REGEX] [--docs-root DIR]

Reads every shell block (```bash, ```sh, ```console, ```shell) of README.md, docs/*.md and each
package's README.md, joins a line continued with a backslash, and checks each command the way
docs/doc-commands.yaml says: the first entry whose `match` (a Python regex, searched) fits the
command decides. Kinds:
  run           run it with bash from the current directory's environment (a sourced devel or
                install space): exit status `exit` (default 0) within `timeout` s (default 60),
                and the output (stdout and stderr) matching `expect` if given;
  launch        a roslaunch command (`roslaunch PKG FILE ARGS`, also through walker_roslaunch or
                walker_bound): every NAME:= is an argument the file declares (roslaunch
                --ros-args), and `roslaunch --nodes PKG FILE ARGS` resolves the file with them
                (no master is started);
  long          like run, but only with --long or --long-only (`make bench` runs them):
                minutes of work;
  skip          not run, with the reason (`why`: needs the robot, a running walker, a display,
                root, or it is the set-up this check runs inside).
A documented command no entry matches fails the check: a new command in the docs needs a line in
docs/doc-commands.yaml saying how it is checked. An entry no command matches fails too (a stale
entry). Prints one line per command; exit 1 if anything failed.
"""
import argparse
import glob
import os
import re
import shlex
import subprocess
import sys
import time

import yaml

FENCE = re.compile(r'^```(bash|sh|console|shell)\s*$')


def documented_commands(root):
    """(file, line, command) for every command of every shell block, in file order."""
    files = [os.path.join(root, 'README.md')] + sorted(glob.glob(os.path.join(root, 'docs', '*.md'))) + sorted(
        glob.glob(os.path.join(root, '*', 'README.md')))
    found = []
    for path in files:
        with open(path, encoding='utf-8') as f:
            lines = f.read().split('\n')
        in_block = False
        pending, pending_line = '', 0
        for number, line in enumerate(lines, 1):
            if not in_block:
                in_block = bool(FENCE.match(line))
                continue
            if line.strip() == '```':
                in_block = False
                continue
            text = strip_comment(line).rstrip()
            if pending:
                text = pending + ' ' + text.strip()
            else:
                pending_line = number
            if text.endswith('\\'):
                pending = text[:-1].rstrip()
                continue
            pending = ''
            if text.strip():
                found.append((os.path.relpath(path, root), pending_line, ' '.join(text.split())))
    return found


def strip_comment(line):
    """The line without a trailing # comment (a # inside quotes, or inside a word, stays)."""
    quote = None
    for i, c in enumerate(line):
        if quote:
            if c == quote:
                quote = None
        elif c in '"\'':
            quote = c
        elif c == '#' and (i == 0 or line[i - 1].isspace()):
            return line[:i]
    return line


def launch_words(command):
    """PKG FILE ARGS of a documented roslaunch command (also through walker_roslaunch), or None."""
    words = shlex.split(command)
    for i, w in enumerate(words):
        if w in ('roslaunch', 'walker_roslaunch'):
            return [x for x in words[i + 1:] if not x.startswith('-')]
    return None


def declared_arguments(pkg_file, timeout, seen=None):
    """(the argument names a launch file declares, None) or (None, why not): its own
    (`roslaunch --ros-args`) and those of each file it includes with pass_all_args, which takes
    every argument of the command line on."""
    seen = set() if seen is None else seen
    code, out, _ = run(' '.join(shlex.quote(w) for w in ['roslaunch', '--ros-args'] + pkg_file), timeout)
    if code != 0:
        return None, out
    names = set(re.findall(r'^\s+([A-Za-z0-9_]+)(?: \(default|:)', out, flags=re.M))
    path = pkg_file[0] if len(pkg_file) == 1 else None
    if path is None:
        code, where, _ = run('rospack find %s' % shlex.quote(pkg_file[0]), timeout)
        if code != 0:
            return None, where
        found = glob.glob(os.path.join(where.strip(), '**', pkg_file[1]), recursive=True)
        path = found[0] if found else None
    if path is None or path in seen:
        return names, None
    seen.add(path)
    with open(path, encoding='utf-8') as f:
        text = f.read()
    for include in re.findall(r'<include\b[^>]*>', text):
        if 'pass_all_args="true"' not in include:
            continue
        m = re.search(r'file="\$\(find ([^)]+)\)/([^"]+)"', include)
        if not m:
            continue
        code, where, _ = run('rospack find %s' % shlex.quote(m.group(1)), timeout)
        if code != 0:
            return None, where
        more, error = declared_arguments([os.path.join(where.strip(), m.group(2))], timeout, seen)
        if error is not None:
            return None, error
        names |= more
    return names, None


def check_launch(command, timeout):
    """(exit status or None, output): every name:= of the command is an argument the launch file
    declares (`roslaunch --ros-args`; roslaunch itself ignores an unknown one), and the file
    resolves with them (`roslaunch --nodes`: substitutions and evals, no master)."""
    words = launch_words(command)
    pkg_file = [w for w in words if ':=' not in w]
    names, error = declared_arguments(pkg_file, timeout)
    if error is not None:
        return 1, error
    unknown = [w.split(':=')[0] for w in words if ':=' in w and w.split(':=')[0] not in names]
    if unknown:
        return 1, 'not an argument of %s: %s (it has: %s)' % (' '.join(pkg_file), ', '.join(unknown),
                                                              ', '.join(sorted(names)))
    code, out, _ = run(' '.join(shlex.quote(w) for w in ['roslaunch', '--nodes'] + words), timeout)
    return code, out


def run(command, timeout, env=None):
    start = time.monotonic()
    try:
        p = subprocess.run(['bash', '-c', command], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=timeout, env=env, stdin=subprocess.DEVNULL)
        return p.returncode, p.stdout.decode('utf-8', 'replace'), time.monotonic() - start
    except subprocess.TimeoutExpired as e:
        out = (e.stdout or b'').decode('utf-8', 'replace')
        return None, out, time.monotonic() - start


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--docs-root', default=os.path.dirname(here), help='the repository (default: this one)')
    ap.add_argument('--list', action='store_true', help='print each command and its entry, run nothing')
    ap.add_argument('--long', action='store_true', help='run the long commands too')
    ap.add_argument('--long-only', action='store_true', help='run the long commands alone (make bench)')
    ap.add_argument('--only', help='check only the commands this regex finds')
    args = ap.parse_args()

    with open(os.path.join(args.docs_root, 'docs', 'doc-commands.yaml'), encoding='utf-8') as f:
        entries = yaml.safe_load(f)
    for e in entries:
        e['regex'] = re.compile(e['match'])
        e['used'] = 0
        if e.get('check') not in ('run', 'launch', 'long', 'skip'):
            sys.exit('docs/doc-commands.yaml: %r: check must be run, launch, long or skip' % e['match'])
        if e['check'] == 'skip' and not e.get('why'):
            sys.exit('docs/doc-commands.yaml: %r: a skip says why' % e['match'])

    problems = 0
    counts = {'run': 0, 'launch': 0, 'long': 0, 'skip': 0}
    for path, line, command in documented_commands(args.docs_root):
        where = '%s:%d' % (path, line)
        entry = next((e for e in entries if e['regex'].search(command)), None)
        if entry is None:
            print('FAIL %s: `%s`: no entry of docs/doc-commands.yaml says how to check it' % (where, command))
            problems += 1
            continue
        entry['used'] += 1
        if args.only and not re.search(args.only, command):
            continue
        kind = entry['check']
        if args.long_only and kind != 'long':
            continue
        if args.list:
            print('%-6s %s: %s' % (kind, where, command))
            continue
        if kind == 'skip':
            counts['skip'] += 1
            print('skip %s: `%s` (%s)' % (where, command, entry['why']))
            continue
        if kind == 'long' and not (args.long or args.long_only):
            counts['long'] += 1
            print('long %s: `%s` (not run: --long, make bench)' % (where, command))
            continue
        timeout = float(entry.get('timeout', 60))
        if kind == 'launch':
            if launch_words(command) is None:
                print('FAIL %s: `%s`: a launch entry, but no roslaunch in it' % (where, command))
                problems += 1
                continue
            start = time.monotonic()
            code, out = check_launch(command, timeout)
            elapsed = time.monotonic() - start
            expected = 0
        else:
            code, out, elapsed = run(command, timeout)
            expected = int(entry.get('exit', 0))
        counts[kind] += 1
        why = None
        if code is None:
            why = 'did not end within %g s' % timeout
        elif code != expected:
            why = 'exit %d (expected %d)' % (code, expected)
        elif entry.get('expect') and not re.search(entry['expect'], out):
            why = 'its output has no match for %r' % entry['expect']
        if why:
            problems += 1
            print('FAIL %s: `%s`: %s; its output ends:' % (where, command, why))
            for l in out.strip().split('\n')[-15:]:
                print('    ' + l)
        else:
            print('ok   %s: `%s` (%s, %.1f s)' % (where, command, kind, elapsed))
    if not args.only:
        for e in entries:
            if e['used'] == 0:
                print('FAIL docs/doc-commands.yaml: entry %r matches no documented command (stale)' % e['match'])
                problems += 1
    if not args.list:
        print('%d run, %d launch files resolved, %d long (%s), %d skipped; %d problems' % (
            counts['run'], counts['launch'], counts['long'], 'run' if args.long or args.long_only else 'not run',
            counts['skip'],
            problems))
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main())

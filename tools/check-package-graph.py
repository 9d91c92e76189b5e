#!/usr/bin/python3
"""The workspace's package graph has no cycle, and every launch file is roslaunch-checked.

  tools/check-package-graph.py [ROOT]     (default: the repository root)

Edges: every dependency one of the workspace's packages declares on another (build, buildtool,
build_export, exec and test depends): a cycle through any of them, at build, run or test time,
is an error. Some packages must not reach others at all (NOT_REACHING: walker_driver, which runs
on the robot, depends on no simulator: no walker_sim, walker_emulator or walker_analysis by any
path of those edges; walker_sim, below the analysis, depends on no walker_analysis). Every *.launch file outside a test/ directory must be under a directory that
its package's CMake files give to roslaunch_add_file_check (or be given by name). Prints each
problem on a line of its own and exits 1 if there is one."""
import os
import re
import sys

from catkin_pkg.packages import find_packages

DEPENDS = ('build_depends', 'buildtool_depends', 'build_export_depends', 'exec_depends', 'test_depends')
# package -> the packages it must not depend on, directly or through others (issue 17).
NOT_REACHING = {
    'walker_driver': ('walker_sim', 'walker_emulator', 'walker_analysis'),
    'walker_sim': ('walker_analysis',),
}


def dependency_graph(packages):
    """{name: {dependency: [kinds]}} over the workspace's own packages."""
    names = {p.name for p in packages.values()}
    graph = {}
    for pkg in packages.values():
        edges = graph.setdefault(pkg.name, {})
        for kind in DEPENDS:
            for dep in getattr(pkg, kind):
                if dep.name in names:
                    edges.setdefault(dep.name, []).append(kind[:-1])
    return graph


def find_cycle(graph):
    """One cycle as a list of names (first == last), or None. Depth-first, names sorted."""
    state = {}  # name -> 'open' while on the path, 'done' after
    path = []

    def visit(name):
        state[name] = 'open'
        path.append(name)
        for dep in sorted(graph[name]):
            if state.get(dep) == 'open':
                return path[path.index(dep):] + [dep]
            if dep not in state:
                found = visit(dep)
                if found:
                    return found
        path.pop()
        state[name] = 'done'
        return None

    for name in sorted(graph):
        if name not in state:
            found = visit(name)
            if found:
                return found
    return None


def forbidden_paths(graph):
    """One line per package of NOT_REACHING that reaches a package it must not: the path."""
    problems = []
    for name, forbidden in sorted(NOT_REACHING.items()):
        if name not in graph:
            continue
        came_from = {name: None}
        queue = [name]
        while queue:  # breadth first: the shortest path to each package
            here = queue.pop(0)
            for dep in sorted(graph[here]):
                if dep not in came_from:
                    came_from[dep] = here
                    queue.append(dep)
        for target in forbidden:
            if target not in came_from:
                continue
            path = [target]
            while came_from[path[-1]] is not None:
                path.append(came_from[path[-1]])
            path.reverse()
            steps = ['%s -(%s)-> %s' % (a, '/'.join(graph[a][b]), b) for a, b in zip(path, path[1:])]
            problems.append('%s must not depend on %s: %s' % (name, target, ', '.join(steps)))
    return problems


def unchecked_launch_files(root, packages):
    problems = []
    for rel, pkg in sorted(packages.items()):
        pkg_dir = os.path.join(root, rel)
        cmake_text = ''
        for dirpath, _, files in os.walk(pkg_dir):
            for f in files:
                if f == 'CMakeLists.txt' or f.endswith('.cmake'):
                    with open(os.path.join(dirpath, f)) as fh:
                        cmake_text += fh.read()
        checked = [os.path.normpath(a.split()[0]) for a in
                   re.findall(r'roslaunch_add_file_check\(\s*([^)]*)\)', cmake_text)]
        for dirpath, dirs, files in os.walk(pkg_dir):
            dirs[:] = [d for d in dirs if d != 'test']
            for f in sorted(files):
                if not f.endswith('.launch'):
                    continue
                launch = os.path.relpath(os.path.join(dirpath, f), pkg_dir)
                if not any(launch == c or launch.startswith(c + os.sep) for c in checked):
                    problems.append('%s/%s: not roslaunch-checked (no roslaunch_add_file_check of it or its '
                                    'directory in %s\'s CMake files)' % (rel, launch, pkg.name))
    return problems


def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), '..'))
    packages = {rel: pkg for rel, pkg in find_packages(root).items() if not rel.startswith('build')}
    graph = dependency_graph(packages)
    problems = []
    cycle = find_cycle(graph)
    if cycle:
        steps = ['%s -(%s)-> %s' % (a, '/'.join(graph[a][b]), b) for a, b in zip(cycle, cycle[1:])]
        problems.append('dependency cycle: ' + ', '.join(steps))
    problems += forbidden_paths(graph)
    problems += unchecked_launch_files(root, packages)
    for p in problems:
        print(p)
    if not problems:
        print('%d packages, no dependency cycle (build, buildtool, build_export, exec, test); %s; every '
              'launch file roslaunch-checked' % (len(packages), '; '.join(
                  '%s reaches none of %s' % (n, ', '.join(f)) for n, f in sorted(NOT_REACHING.items()))))
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))

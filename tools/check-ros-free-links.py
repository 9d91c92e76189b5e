#!/usr/bin/python3
"""The ROS-free libraries link no ROS: in their binaries and in the link interface they give.

  tools/check-ros-free-links.py [BUILD_DIR]     (default: build; a configured and built tree)

For each library of LIBRARIES (a Makefile-generated catkin build tree):
  1. binary: the NEEDED entries of devel/lib/lib<name>.so (readelf -d);
  2. in-workspace link interface: the libraries CMake puts on the library's own link line
     (<build>/<package>/CMakeFiles/<name>.dir/link.txt). That line is the transitive closure of
     the target's link libraries, which is what a target linking it by name gets too (the
     libraries are linked with target_link_libraries' plain signature); a library the linker
     drops there (--as-needed) is still on every consumer's line;
  3. exported link interface: a throwaway CMake project that does
     find_package(catkin REQUIRED COMPONENTS <package>) against the devel space, as a consumer
     of the exported config does, and prints <package>_LIBRARIES. catkin exports per package,
     not per library: a package whose exported libraries are all in LIBRARIES (walker_control)
     must export none of the forbidden libraries; one that also exports a ROS library
     (walker_sim's walker_sim_ros_messages, walker_ros_utils's walker_ros_utils) carries ROS in
     its package variable by design, and only its libraries' parts 1 and 2 are checked.
Forbidden: roscpp, nodelet, rosbag, tf2 (their lib*.so, e.g. libroscpp_serialization,
librosbag_storage, libtf2_ros), and for the simulation's core, URDF, closed-loop and gait
libraries, walker_analysis's studies library (walker_analysis_studies: the tool without `fit`)
and the emulated robot (walker_emulator_robot) Ceres too; walker_analysis_fitting (the fit, Ceres)
is held to no ROS; the emulated device (walker_emulator_device, the firmware's side of the
protocol) to no ROS, no Ceres and no walker_sim. The simulation nodelet (a ROS library) is held to
no Ceres and no library of walker_analysis.

Then, for each binary of LOADED (the driver node, the simulation nodelet), every shared library
the loader maps for it (ldd: the indirect ones too) against its forbidden names: the driver node
needs no simulator (no libwalker_sim*, nothing of walker_emulator or walker_analysis) and no
Ceres (nor glog, SuiteSparse, BLAS, which Ceres brings); the simulation nodelet no Ceres either,
and nothing of walker_analysis.
Prints one line per problem, naming the library, where it was found and the offending
dependency, and exits 1 if there is one."""
import os
import re
import subprocess
import sys
import tempfile

ROS = ('roscpp', 'nodelet', 'rosbag', 'tf2')
NO_ROS_NO_CERES = ROS + ('ceres',)
# library -> (package, forbidden library name prefixes)
LIBRARIES = {
    'walker_sim_core': ('walker_sim', NO_ROS_NO_CERES),
    'walker_sim_urdf': ('walker_sim', NO_ROS_NO_CERES),
    'walker_sim_closed_loop': ('walker_sim', NO_ROS_NO_CERES),
    'walker_sim_gait': ('walker_sim', NO_ROS_NO_CERES),
    'walker_analysis_studies': ('walker_analysis', NO_ROS_NO_CERES),
    'walker_analysis_fitting': ('walker_analysis', ROS),
    'walker_control_law': ('walker_control', ROS),
    'walker_control_urdf': ('walker_control', ROS),
    'walker_control_gait': ('walker_control', ROS),
    'walker_message_bounds': ('walker_ros_utils', ROS),
    # The simulator plugin: ROS, but no Ceres and not the analysis (issue 17).
    'walker_sim_nodelet': ('walker_sim', ('ceres', 'walker_analysis')),
    # The emulated robot (issue 17): the device on the protocol alone, the robot on walker_sim's
    # core.
    'walker_emulator_device': ('walker_emulator', NO_ROS_NO_CERES + ('walker_sim',)),
    'walker_emulator_robot': ('walker_emulator', NO_ROS_NO_CERES),
}
CERES = ('ceres', 'glog', 'cholmod', 'suitesparse', 'blas', 'cblas')
# binary (relative to <build>/devel/lib) -> forbidden library name prefixes anywhere in its ldd
LOADED = {
    # The robot's PC runs the driver: no simulator, no Ceres (issue 17).
    'walker_driver/walker_driver_node': ('walker_sim', 'walker_emulator', 'walker_analysis') + CERES,
    'libwalker_sim_nodelet.so': ('walker_analysis',) + CERES,
}


def offending(names, forbidden):
    """The entries of names (library file names or -l names) that start with a forbidden name."""
    out = []
    for name in names:
        base = os.path.basename(name)
        base = base[2:] if base.startswith('-l') else base
        base = base[3:] if base.startswith('lib') else base
        if any(base.startswith(f) for f in forbidden):
            out.append(os.path.basename(name))
    return out


def needed(path):
    out = subprocess.run(['readelf', '-d', path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, check=True).stdout
    return re.findall(r'\(NEEDED\)\s+Shared library: \[([^\]]+)\]', out)


def loaded(path):
    """Every shared library ldd lists for path (the file names before ' => ')."""
    out = subprocess.run(['ldd', path], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, check=True).stdout
    return [line.split()[0] for line in out.splitlines() if line.strip()]


def link_line_libraries(link_txt):
    """The libraries on a link command: *.so / *.a paths and -l names (not the objects)."""
    with open(link_txt) as f:
        tokens = f.read().split()
    libs = []
    for t in tokens:
        for part in t.split(','):  # -Wl,-rpath,... holds directories, not libraries
            if part.startswith('-l') or re.search(r'\.(so(\.[0-9.]+)?|a)$', part):
                libs.append(part)
    return [t for t in libs if not t.startswith('-Wl')]


def exported_libraries(build_dir, packages):
    """{package: [libraries]} as find_package(catkin COMPONENTS ...) gives them from devel."""
    devel = os.path.join(build_dir, 'devel')
    with tempfile.TemporaryDirectory(prefix='walker_ros_free_links.') as tmp:
        src = os.path.join(tmp, 'src')
        os.mkdir(src)
        with open(os.path.join(src, 'CMakeLists.txt'), 'w') as f:
            f.write('cmake_minimum_required(VERSION 3.10)\nproject(consumer CXX)\n'
                    'find_package(catkin REQUIRED COMPONENTS %s)\n' % ' '.join(packages))
            for p in packages:
                f.write('message(STATUS "EXPORT %s=${%s_LIBRARIES}")\n' % (p, p))
        env = dict(os.environ)
        env['CMAKE_PREFIX_PATH'] = ':'.join(
            [devel] + [p for p in env.get('CMAKE_PREFIX_PATH', '').split(':') if p])
        proc = subprocess.run(['cmake', '-S', src, '-B', os.path.join(tmp, 'build'),
                               '-DPYTHON_EXECUTABLE=/usr/bin/python3'],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              universal_newlines=True, env=env)
        if proc.returncode != 0:
            raise RuntimeError('the consumer project did not configure:\n' + proc.stdout)
        found = dict(re.findall(r'^-- EXPORT ([A-Za-z0-9_]+)=(.*)$', proc.stdout, re.M))
    return {p: [x for x in found.get(p, '').split(';') if x] for p in packages}


def own_libraries(build_dir, package):
    """The package's own libraries (catkin_package's LIBRARIES): the names in its devel-space
    Config.cmake's `set(libraries ...)` line, without the flags and paths of its DEPENDS."""
    config = os.path.join(build_dir, 'devel', 'share', package, 'cmake', package + 'Config.cmake')
    with open(config) as f:
        m = re.search(r'^set\(libraries "([^"]*)"\)', f.read(), re.M)
    if not m:
        raise RuntimeError('%s: no set(libraries ...) line' % config)
    return [x for x in m.group(1).split(';') if x and not x.startswith('-') and not os.path.isabs(x)]


def main(argv):
    build_dir = os.path.abspath(argv[0] if argv else 'build')
    problems = []
    checked = 0
    for lib, (package, forbidden) in sorted(LIBRARIES.items()):
        so = os.path.join(build_dir, 'devel', 'lib', 'lib%s.so' % lib)
        if not os.path.exists(so):
            problems.append('%s: %s not built' % (lib, so))
            continue
        for dep in offending(needed(so), forbidden):
            problems.append('%s: binary lib%s.so needs %s (readelf -d NEEDED)' % (lib, lib, dep))
        link_txt = os.path.join(build_dir, package, 'CMakeFiles', lib + '.dir', 'link.txt')
        if not os.path.exists(link_txt):
            problems.append('%s: no link line %s (not a Makefile build tree?)' % (lib, link_txt))
            continue
        for dep in sorted(set(offending(link_line_libraries(link_txt), forbidden))):
            problems.append('%s: link interface carries %s (on its link line, %s)'
                            % (lib, dep, os.path.relpath(link_txt, build_dir)))
        checked += 1

    for binary, forbidden in sorted(LOADED.items()):
        path = os.path.join(build_dir, 'devel', 'lib', binary)
        if not os.path.exists(path):
            problems.append('%s: %s not built' % (binary, path))
            continue
        libs = loaded(path)
        found = offending(libs, forbidden)
        for dep in found:
            problems.append('%s: loads %s (ldd: %d shared libraries)' % (binary, dep, len(libs)))
        if not found:
            print('%s: %d shared libraries (ldd), none of %s' % (binary, len(libs), ', '.join(forbidden)))
        checked += 1

    packages = sorted({p for p, _ in LIBRARIES.values()})
    try:
        exported = exported_libraries(build_dir, packages)
    except RuntimeError as e:
        problems.append(str(e))
        exported = {}
    for package, libs in sorted(exported.items()):
        own = own_libraries(build_dir, package)
        others = [x for x in own if x not in LIBRARIES or LIBRARIES[x][0] != package]
        if others:
            print('%s: exports %s beside its ROS-free libraries: its package variable carries ROS '
                  'by design, not checked' % (package, ', '.join(others)))
            continue
        forbidden = set()
        for lib in own:
            forbidden.update(LIBRARIES[lib][1])
        for dep in offending(libs, sorted(forbidden)):
            problems.append('%s (%s): exported config gives %s (%s_LIBRARIES of '
                            'find_package(catkin COMPONENTS %s))'
                            % (', '.join(own), package, dep, package, package))
    for p in problems:
        print(p)
    print('%d libraries and binaries checked, %d problems' % (checked, len(problems)))
    return 1 if problems else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

"""What the network-namespace tests need (walker_firewall here, walker_sim's demo_netns), found
out once per test class by trying it: root, the tools, and `ip netns add` itself, which a
container or chroot whose root is not a mount point, or a process without CAP_SYS_ADMIN, refuses
("mount --make-shared /run/netns failed: ..."). Where something is missing, the class prints one
line, "needs network namespaces: WHY", each test is skipped with that reason, and the JUnit file
marks them skipped (rosunit's runner would count them as passed). Under CI=true they must run:
the class fails with that line instead.

    NAMESPACES = NetworkNamespaces(tools=('ip', 'nft'))
    class T(unittest.TestCase):
        @classmethod
        def setUpClass(cls): NAMESPACES.check()
        def setUp(self): NAMESPACES.skip_unless_available(self)
    ...
    try:
        rosunit.unitrun(...)   # or rostest.rosrun
    finally:
        NAMESPACES.mark_skips_in_junit(sys.argv)
"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

XML_OUTPUT_FLAG = '--gtest_output=xml:'


def why_unavailable(tools):
    """Why this process cannot make network namespaces with tools, or None."""
    if os.geteuid() != 0:
        return 'root, to make them with ip netns (this is uid %d)' % os.geteuid()
    for tool in tools:
        if not shutil.which(tool):
            return 'the %s tool, which is not on PATH' % tool
    probe = 'walker_netns_probe_%d' % os.getpid()
    try:
        p = subprocess.run(['ip', 'netns', 'add', probe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=30)
    except (OSError, subprocess.TimeoutExpired) as e:
        return '`ip netns add`: %s' % e
    if p.returncode != 0:
        return '`ip netns add` failed (exit %d): %s' % (
            p.returncode, ' '.join(p.stdout.decode('utf-8', 'replace').split()))
    subprocess.run(['ip', 'netns', 'del', probe], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=30)
    return None


class NetworkNamespaces:
    def __init__(self, tools=('ip',)):
        self.tools = tools
        self.reason = None
        self.skipped = []  # the ids of the tests skipped

    def check(self):
        """From setUpClass: finds out whether the namespaces can be made."""
        self.reason = why_unavailable(self.tools)
        if self.reason is None:
            return
        line = 'needs network namespaces: ' + self.reason
        if os.environ.get('CI') == 'true':
            line += ' (CI=true: these tests must run here)'
        print(line, file=sys.__stderr__, flush=True)  # past the runner's capture of the output
        if os.environ.get('CI') == 'true':
            raise AssertionError(line)

    def skip_unless_available(self, test):
        """From setUp."""
        if self.reason is not None:
            self.skipped.append(test.id())
            test.skipTest('needs network namespaces: ' + self.reason)

    def mark_skips_in_junit(self, argv):
        """Marks the skipped tests <skipped> in the JUnit file named by --gtest_output=xml:FILE."""
        path = next((a[len(XML_OUTPUT_FLAG):] for a in argv if a.startswith(XML_OUTPUT_FLAG)), None)
        if not self.skipped or path is None or not os.path.exists(path):
            return
        tree = ET.parse(path)
        suite = tree.getroot()
        marked = 0
        for case in suite.iter('testcase'):
            if '%s.%s' % (case.get('classname'), case.get('name')) in self.skipped:
                ET.SubElement(case, 'skipped', message='needs network namespaces: ' + self.reason)
                marked += 1
        suite.set('skipped', str(marked))
        tree.write(path, encoding='utf-8', xml_declaration=True)

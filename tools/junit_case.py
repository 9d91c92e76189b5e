#!/usr/bin/python3
"""Runs one check command and records it as a JUnit test case that catkin_test_results reads.

  tools/junit_case.py OUT.xml SUITE NAME -- COMMAND [ARG...]

The command's output is echoed and stored in the XML (system-out); its exit status decides
pass (0) or failure (non-zero). Exits with the command's status.
"""

import os
import re
import subprocess
import sys
import time
from xml.sax.saxutils import escape, quoteattr

# Characters XML 1.0 cannot hold (e.g. the ESC of terminal colours).
_INVALID_XML = re.compile('[^\u0009\u000a\u000d\u0020-\ud7ff\ue000-\ufffd]')


def main(argv):
    if len(argv) < 5 or argv[3] != '--':
        sys.stderr.write(__doc__)
        return 2
    out_path, suite, name, command = argv[0], argv[1], argv[2], argv[4:]
    start = time.monotonic()
    try:
        proc = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        output = proc.stdout.decode('utf-8', 'replace')
        rc = proc.returncode
    except OSError as e:
        output, rc = 'cannot run %s: %s\n' % (command[0], e), 127
    elapsed = time.monotonic() - start
    sys.stdout.write(output)
    text = escape(_INVALID_XML.sub('?', output))
    failure = ''
    if rc != 0:
        failure = '<failure message=%s type="failure">%s</failure>' % (
            quoteattr('%s exited with status %d' % (' '.join(command), rc)), text)
    xml = ('<?xml version="1.0" encoding="utf-8"?>\n'
           '<testsuite name=%s tests="1" errors="0" failures="%d" time="%.3f">\n'
           '  <testcase classname=%s name=%s time="%.3f">%s</testcase>\n'
           '  <system-out>%s</system-out>\n'
           '</testsuite>\n') % (quoteattr(suite), 1 if rc else 0, elapsed, quoteattr(suite),
                                quoteattr(name), elapsed, failure, text)
    os.makedirs(os.path.dirname(os.path.abspath(out_path)), exist_ok=True)
    with open(out_path, 'w', encoding='utf-8') as f:
        f.write(xml)
    return rc


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

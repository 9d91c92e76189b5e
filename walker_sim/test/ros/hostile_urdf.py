#!/usr/bin/python3
"""Prints URDF (a walker URDF file) with one hostile number. KIND: inertia (the inner thigh's ixx
1e300 kg m^2), thigh (the inner thigh 1e200 m long), mass_nan (its mass "nan"), mass_tiny (1e-300
kg) or stopper (the inner knee's lower limit -0.49 rad). The nodes must refuse each in one line
naming the link or joint and the value."""
import re
import sys

EDITS = {
    # kind: (where the element starts, the first attribute after it, its new value)
    'inertia': ('<link name="inner_thigh">', 'ixx', '1e300'),
    'thigh': ('<joint name="inner_knee"', 'xyz', '0 0 -1e200'),
    'mass_nan': ('<link name="inner_thigh">', 'value', 'nan'),
    'mass_tiny': ('<link name="inner_thigh">', 'value', '1e-300'),
    'stopper': ('<joint name="inner_knee"', 'lower', '-0.49'),
}

path, kind = sys.argv[1], sys.argv[2]
anchor, attribute, value = EDITS[kind]
with open(path) as f:
    text = f.read()
match = re.compile(r'\b%s="[^"]*"' % attribute).search(text, text.index(anchor))
sys.stdout.write(text[:match.start()] + '%s="%s"' % (attribute, value) + text[match.end():])

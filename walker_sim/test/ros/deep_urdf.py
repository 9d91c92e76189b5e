#!/usr/bin/python3
"""Prints a URDF whose XML nests DEPTH (default 100000) elements inside <robot>: urdfdom's parser
recurses once per level and overflowed the stack on it; the nodes must refuse it in one line."""
import sys

depth = int(sys.argv[1]) if len(sys.argv) > 1 else 100000
sys.stdout.write('<robot name="deep">' + '<a>' * depth + '</a>' * depth + '</robot>\n')

"""The --library=PATH argument the tests of libwalker_bind.so take (from CMake)."""
import os
import sys


def library_argument(test_name):
    """The path given by --library=PATH (removed from sys.argv); exits if it names no file."""
    library = None
    for arg in list(sys.argv[1:]):
        if arg.startswith('--library='):
            library = arg.split('=', 1)[1]
            sys.argv.remove(arg)
    if not library or not os.path.isfile(library):
        sys.exit('%s: give --library=PATH of a built libwalker_bind.so (got %r)' % (test_name, library))
    return library

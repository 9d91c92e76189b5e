# The walker_msgs Python package beside the generated walker_msgs.msg / walker_msgs.srv: the
# suite's conventions (walker_msgs.conventions). For catkin_python_setup() only; do not run it.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=['walker_msgs'], package_dir={'': 'src'}))

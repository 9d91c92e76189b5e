"""The walker suite's conventions that cross a package or language boundary, for Python: the one
list that scripts and tests import instead of writing their own.

  EVENT_NAMES   GaitEvent type -> name ('knee strike', ..., 'integration failed'): the names the
                C++ core gives (walker_sim::eventName, walker_sim/event_type.h)
  FAILURES      the GaitEvent types that stop the walker until reset (a fall): the core's
                walker_sim::isFailure
  NON_FAILURES  the others (impacts and monitors)
  JOINT_NAMES   the joints /joint_states carries, in the order the suite publishes them
  event_name(type), is_failure(type)

Every set is written in terms of walker_msgs/GaitEvent's constants; test/test_conventions.py fails
when GaitEvent.msg gains a constant that is not named and classified here (the C++ side:
walker_sim/ros/gait_event.h static_asserts the core's EventType against the same constants), and
walker_sim's test/ros/test_conventions_match.py when these lists differ from the C++ ones.
"""

from walker_msgs.msg import GaitEvent as _E

EVENT_NAMES = {
    _E.KNEE_STRIKE: 'knee strike',
    _E.HEEL_STRIKE: 'heel strike',
    _E.SCUFF: 'scuff',
    _E.FALL_FORWARD: 'fall forward',
    _E.FALL_BACKWARD: 'fall backward',
    _E.STANCE_KNEE_UNLOAD: 'stance knee unload',
    _E.STANCE_KNEE_RELOAD: 'stance knee reload',
    _E.SWING_KNEE_UNLOAD: 'swing knee unload',
    _E.FOOT_DID_NOT_LIFT: 'foot did not lift',
    _E.STEP_TIMEOUT: 'step timeout',
    _E.SWING_KNEE_RELOAD: 'swing knee reload',
    _E.INTEGRATION_FAILED: 'integration failed',
}

FAILURES = frozenset({_E.SCUFF, _E.FALL_FORWARD, _E.FALL_BACKWARD, _E.FOOT_DID_NOT_LIFT,
                      _E.STEP_TIMEOUT, _E.INTEGRATION_FAILED})
NON_FAILURES = frozenset({_E.KNEE_STRIKE, _E.HEEL_STRIKE, _E.STANCE_KNEE_UNLOAD,
                          _E.STANCE_KNEE_RELOAD, _E.SWING_KNEE_UNLOAD, _E.SWING_KNEE_RELOAD})

# sensor_msgs/JointState.name as walker_sim, walker_driver and the emulator publish it (the URDF's
# joint names; docs/conventions.md).
JOINT_NAMES = ('hip', 'inner_knee', 'outer_knee')


def event_name(event_type):
    """The name of a GaitEvent type; 'type N' for a value that is none of GaitEvent's constants."""
    return EVENT_NAMES.get(event_type, 'type %d' % event_type)


def is_failure(event_type):
    """Whether a GaitEvent of this type stops the walker until reset (a fall)."""
    return event_type in FAILURES


def gait_event_constants():
    """GaitEvent's constants as {name: value}: its upper-case int class attributes."""
    return {k: v for k, v in vars(_E).items() if k.isupper() and isinstance(v, int)}

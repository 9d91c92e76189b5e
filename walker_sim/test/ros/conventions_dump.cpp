// walker_test_conventions_dump: the C++ side of the suite's conventions, for
// test_conventions_match.py to hold walker_msgs.conventions (Python) to. One line each,
// tab-separated:
//   joint <TAB> NAME                              walker_control::kWalkerJointNames, in order
//   event <TAB> VALUE <TAB> failure|other <TAB> NAME   every EventType (0..kEventTypeCount-1): its
//                                                 GaitEvent value, isFailure(), eventName()
// The values are GaitEvent's constants: gait_event.h static_asserts the core's EventType against
// them. Test support only: neither installed nor run by anything but that test.
#include <walker_control/joint_names.h>

#include <cstdio>

#include "walker_sim/event_type.h"
#include "walker_sim/ros/gait_event.h"

int main() {
  for (const char* name : walker_control::kWalkerJointNames) std::printf("joint\t%s\n", name);
  for (int value = 0; value < walker_sim::kEventTypeCount; ++value) {
    const auto type = static_cast<walker_sim::EventType>(value);
    std::printf("event\t%d\t%s\t%s\n", static_cast<int>(walker_sim::toGaitEventType(type)),
                walker_sim::isFailure(type) ? "failure" : "other", walker_sim::eventName(type));
  }
  return 0;
}

// walker_msgs/GaitEvent and the core's EventType (walker_sim/event_type.h): the core's values are
// GaitEvent's constants, checked here at compile time, so a message's type converts both ways by
// a cast, and ROS-side code asks the core's isFailure() whether an event is a fall. Header-only:
// it needs walker_sim's include directories, not its libraries.
#pragma once

#include <walker_msgs/GaitEvent.h>

#include <cstdint>

#include "walker_sim/event_type.h"

namespace walker_sim {
namespace gait_event_check {
using M = walker_msgs::GaitEvent;
constexpr bool same(EventType t, int constant) { return static_cast<int>(t) == constant; }
static_assert(same(EventType::kKneeStrike, M::KNEE_STRIKE), "EventType != GaitEvent");
static_assert(same(EventType::kHeelStrike, M::HEEL_STRIKE), "EventType != GaitEvent");
static_assert(same(EventType::kScuff, M::SCUFF), "EventType != GaitEvent");
static_assert(same(EventType::kFallForward, M::FALL_FORWARD), "EventType != GaitEvent");
static_assert(same(EventType::kFallBackward, M::FALL_BACKWARD), "EventType != GaitEvent");
static_assert(same(EventType::kStanceKneeUnload, M::STANCE_KNEE_UNLOAD), "EventType != GaitEvent");
static_assert(same(EventType::kStanceKneeReload, M::STANCE_KNEE_RELOAD), "EventType != GaitEvent");
static_assert(same(EventType::kSwingKneeUnload, M::SWING_KNEE_UNLOAD), "EventType != GaitEvent");
static_assert(same(EventType::kFootDidNotLift, M::FOOT_DID_NOT_LIFT), "EventType != GaitEvent");
static_assert(same(EventType::kStepTimeout, M::STEP_TIMEOUT), "EventType != GaitEvent");
static_assert(same(EventType::kSwingKneeReload, M::SWING_KNEE_RELOAD), "EventType != GaitEvent");
static_assert(same(EventType::kIntegrationFailed, M::INTEGRATION_FAILED), "EventType != GaitEvent");
// GaitEvent's last constant is the core's last type (a constant added to GaitEvent.msg after
// INTEGRATION_FAILED is not caught here: walker_msgs' Python test, test_conventions.py, names
// every constant the message has, and walker_sim's test_conventions_match.py holds the core's
// types, names and failures to those Python lists).
static_assert(kEventTypeCount == M::INTEGRATION_FAILED + 1, "EventType != GaitEvent");
}  // namespace gait_event_check

// The message's type of a core event, and the core's type of a message (any value: one that is
// no EventType is no failure and is named "unknown").
constexpr std::uint8_t toGaitEventType(EventType type) { return static_cast<std::uint8_t>(type); }
constexpr EventType toEventType(std::uint8_t gait_event_type) {
  return static_cast<EventType>(gait_event_type);
}

// Whether the event stops the walker until reset (a fall): EventType's isFailure().
constexpr bool isFailure(std::uint8_t gait_event_type) {
  return isFailure(toEventType(gait_event_type));
}
inline bool isFailure(const walker_msgs::GaitEvent& event) { return isFailure(event.type); }
}  // namespace walker_sim

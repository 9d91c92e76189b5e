// The walker's event types: the core's mirror of walker_msgs/GaitEvent's constants (the one
// source; walker_sim/ros/gait_event.h static_asserts that every value here equals its constant),
// and which of them are failures: the walker stops until reset. Python has the same sets,
// defined on GaitEvent's constants, in walker_msgs.conventions (test/ros/test_conventions_match.py
// fails when the two differ).
#pragma once

namespace walker_sim {
enum class EventType : int {
  kKneeStrike = 0,
  kHeelStrike = 1,
  kScuff = 2,
  kFallForward = 3,
  kFallBackward = 4,
  kStanceKneeUnload = 5,
  kStanceKneeReload = 6,
  kSwingKneeUnload = 7,
  kFootDidNotLift = 8,
  kStepTimeout = 9,
  kSwingKneeReload = 10,
  // Not a guard of the simulator: the session's integrability check (SimulationSession).
  kIntegrationFailed = 11,
};
// One past the last type (walker_msgs/GaitEvent has exactly these constants).
constexpr int kEventTypeCount = 12;

// "knee strike", "heel strike", ..., "integration failed"; "unknown" for another value.
const char* eventName(EventType type);

// Scuff, falls, a foot that does not lift, a stall and an integration failure stop the walker
// until reset: each is a fall (the one failure set of the suite, C++ side).
constexpr bool isFailure(EventType type) {
  return type == EventType::kScuff || type == EventType::kFallForward ||
         type == EventType::kFallBackward || type == EventType::kFootDidNotLift ||
         type == EventType::kStepTimeout || type == EventType::kIntegrationFailed;
}
}  // namespace walker_sim

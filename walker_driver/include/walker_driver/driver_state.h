// The driver's safety state machine, without ROS and without the wire: what the host knows of
// the link and what it wants of the amplifier, the events that change them, and one transition
// function (event x state -> state, with the reason). DriverCore holds a SafetyState and changes
// it only through transition(); the state a user sees (DriverState: disconnected, connected and
// disabled, enabled, fault, e-stop) is driverStateOf() that state and the device's latest report.
// Tested transition by transition in test/test_driver_state_machine.cpp.
//
// The state has two parts that change independently: the link (a reconnection keeps an e-stop
// latched) and the arming (the host's intent for the amplifier).
//
// Link:
//   port closed      --PortOpened-->     awaiting device  (port opened: waiting for a State frame)
//   awaiting device  --StateFrame-->     answering        (the device answers)
//   answering        --DeviceTimeout-->  awaiting device  (no State frame for device_timeout)
//   any              --PortClosed-->     port closed
//   PortOpened from any state starts over at awaiting device; a StateFrame with the port closed
//   is ignored; PortOpened, PortClosed and DeviceTimeout also drop the torque (on -> off).
//
// Arming:
//   off              --EnableAccepted--> on               (the device's Ack, or its State)
//   on               --EnableRefused, DeviceFault, AmplifierOff, link lost--> off
//   on until enable  --EnableRefused, DeviceFault, link lost--> off until enable
//   all but e-stop latched --DisableRequested--> off until enable (the operator's ~disable)
//   off, on          --DeviceEstop-->    off / on until enable (the device's e-stop circuit)
//   all but e-stop latched --ImplausibleReading--> fault latched (a State frame the joints or the
//                                         amplifier cannot produce: DriverCore's plausibility
//                                         checks; the e-stop latched stays)
//   fault latched    --EnableRequested--> off             (the operator's ~enable clears it;
//                                         DriverCore refuses it while the readings are still
//                                         implausible)
//   any              --Estop-->          e-stop latched   (the host's ~estop)
//   e-stop latched   --EstopReset-->     off until enable (~reset_estop: torque needs ~enable)
//   off/on until enable --EnableRequested--> off / on    (the operator's ~enable; refused while
//                                         the e-stop is latched or the device does not answer)
//   fault latched    --DisableRequested, link lost, device events--> fault latched
//   off until enable --EnableAccepted--> ignored (an Enable sent before the e-stop or ~disable:
//                                         torque needs a new ~enable; DriverCore also ends a
//                                         pending Enable when the device's e-stop opens, and
//                                         disables an amplifier it does not want enabled)
//   Every other (event, state) pair leaves the state as it is. transition() says why, with
//   accepted = false for the refused and the ignored ones (an enable while the e-stop is
//   latched or without a device, a reset without an e-stop, an EnableAccepted while the e-stop
//   or the fault is latched or while off until enable, AmplifierOff while an enable is required,
//   a device timeout or a State frame the link does not expect).
#pragma once

#include <cstdint>

#include "walker_driver/protocol.h"

namespace walker_driver {

// What the user sees (stateName(), the diagnostics, the node's log).
enum class DriverState : std::uint8_t {
  kDisconnected,       // port closed, or no valid State frame within the device timeout
  kConnectedDisabled,  // device answers; amplifier off (torque zero)
  kEnabled,            // device enabled on the host's request; commands applied
  kFault,              // the device reports a latched fault, or the host latched one on an
                       // implausible reading (torque zero until an Enable)
  kEstop,              // host e-stop latched (reset_estop) or the device's e-stop circuit open
};
const char* stateName(DriverState state);

enum class Link : std::uint8_t {
  kPortClosed,      // no port: nothing is sent
  kAwaitingDevice,  // port open, no valid State frame within the device timeout
  kAnswering,       // the device sends State frames
};

enum class Arming : std::uint8_t {
  kOff,             // no torque wanted; auto_enable may send Enable
  kOn,              // the device accepted the host's Enable: commands are applied
  kOffUntilEnable,  // after ~disable or an e-stop: torque only after the operator's ~enable
  kOnUntilEnable,   // on, and still marked "enable required" (see the table above)
  kEstopLatched,    // the host's ~estop: Enable refused until ~reset_estop
  kFaultLatched,    // an implausible reading (a broken encoder or amplifier): off until ~enable
};

struct SafetyState {
  Link link = Link::kPortClosed;
  Arming arming = Arming::kOff;
};
bool operator==(const SafetyState& a, const SafetyState& b);
bool operator!=(const SafetyState& a, const SafetyState& b);

enum class SafetyEvent : std::uint8_t {
  kPortOpened,
  kPortClosed,
  kStateFrame,        // a valid State frame arrived
  kDeviceTimeout,     // no valid State frame for device_timeout
  kEnableRequested,   // the operator's ~enable (requestEnable)
  kEnableAccepted,    // the device's Ack accepted Enable, or its State shows it enabled
  kEnableRefused,     // the device's Ack refused Enable
  kDisableRequested,  // the operator's ~disable (requestDisable; also part of estop())
  kEstop,             // the host's ~estop
  kEstopReset,        // ~reset_estop
  kDeviceFault,       // the State reports a fault or the e-stop, and no request is pending
  kDeviceEstop,       // the State reports the device's e-stop circuit open
  kAmplifierOff,      // the State shows the amplifier off after one showing it on
  // A State frame's counts or currents the robot cannot produce (DriverCore's plausibility).
  kImplausibleReading,
};
constexpr int kSafetyEventCount = static_cast<int>(SafetyEvent::kImplausibleReading) + 1;

struct SafetyTransition {
  SafetyState next;
  bool accepted = true;     // false: refused or ignored (next is the state unchanged)
  const char* reason = "";  // why (for a refused ~enable, the service's answer)
};

// The one transition function. Pure: the same (state, event) always gives the same answer.
SafetyTransition transition(const SafetyState& state, SafetyEvent event);

// Commands are applied (when the device also shows itself enabled).
inline bool torqueWanted(Arming arming) {
  return arming == Arming::kOn || arming == Arming::kOnUntilEnable;
}
// Only an explicit ~enable restores torque: auto_enable waits (the diagnostics' "enable
// required").
inline bool enableRequired(Arming arming) {
  return arming == Arming::kOffUntilEnable || arming == Arming::kOnUntilEnable ||
         arming == Arming::kEstopLatched || arming == Arming::kFaultLatched;
}
// The state the user sees: the host's state and the device's latest report (protocol.h's
// status and fault bits). Inline: poll() asks it every cycle.
inline DriverState driverStateOf(const SafetyState& state, std::uint16_t device_status,
                                 std::uint16_t device_faults) {
  namespace status = protocol::status;
  if (state.link != Link::kAnswering) {
    return DriverState::kDisconnected;
  }
  if (state.arming == Arming::kEstopLatched || (device_status & status::kEstop)) {
    return DriverState::kEstop;
  }
  if (state.arming == Arming::kFaultLatched || device_faults != 0 ||
      (device_status & status::kFault)) {
    return DriverState::kFault;
  }
  if ((device_status & status::kEnabled) && torqueWanted(state.arming)) {
    return DriverState::kEnabled;
  }
  return DriverState::kConnectedDisabled;
}

const char* linkName(Link link);
const char* armingName(Arming arming);
const char* eventName(SafetyEvent event);

}  // namespace walker_driver

#include "walker_driver/driver_state.h"

#include <cstddef>

namespace walker_driver {

namespace {

SafetyTransition to(Link link, Arming arming, const char* reason) {
  return {SafetyState{link, arming}, true, reason};
}

SafetyTransition ignored(const SafetyState& state, const char* reason) {
  return {state, false, reason};
}

// The arming once the torque is dropped: an "until enable" or a latched e-stop stays.
Arming withoutTorque(Arming arming) {
  switch (arming) {
    case Arming::kOn:
      return Arming::kOff;
    case Arming::kOnUntilEnable:
      return Arming::kOffUntilEnable;
    default:
      return arming;
  }
}

SafetyTransition linkTransition(const SafetyState& s, SafetyEvent event) {
  const Arming off = withoutTorque(s.arming);
  switch (event) {
    case SafetyEvent::kPortOpened:
      return to(Link::kAwaitingDevice, off, "port opened: waiting for a State frame");
    case SafetyEvent::kPortClosed:
      return to(Link::kPortClosed, off, "port closed: torque zero");
    case SafetyEvent::kStateFrame:
      if (s.link == Link::kPortClosed) {
        return ignored(s, "a State frame with the port closed");
      }
      return to(Link::kAnswering, s.arming, "the device answers");
    default:  // kDeviceTimeout
      if (s.link != Link::kAnswering) {
        return ignored(s, "the device was not answering");
      }
      return to(Link::kAwaitingDevice, off, "no State frame within device_timeout: torque zero");
  }
}

SafetyTransition operatorTransition(const SafetyState& s, SafetyEvent event) {
  const bool latched = s.arming == Arming::kEstopLatched;
  switch (event) {
    case SafetyEvent::kEnableRequested:
      if (latched) {
        return ignored(s, "the host e-stop is latched: call reset_estop first");
      }
      if (s.link != Link::kAnswering) {
        return ignored(s, "the device is not connected (no State frames)");
      }
      if (s.arming == Arming::kFaultLatched) {
        return to(s.link, Arming::kOff,
                  "the operator's enable clears the implausible reading's fault");
      }
      return to(s.link, torqueWanted(s.arming) ? Arming::kOn : Arming::kOff,
                "the operator's enable");
    case SafetyEvent::kDisableRequested:
      if (latched) {
        return to(s.link, s.arming, "the host e-stop stays latched");
      }
      if (s.arming == Arming::kFaultLatched) {
        return to(s.link, s.arming, "the implausible reading's fault stays latched: call enable");
      }
      return to(s.link, Arming::kOffUntilEnable, "the operator's disable: torque zero");
    case SafetyEvent::kEstop:
      return to(s.link, Arming::kEstopLatched, "host e-stop latched: torque zero");
    default:  // kEstopReset
      if (!latched) {
        return ignored(s, "no host e-stop was latched");
      }
      return to(s.link, Arming::kOffUntilEnable, "host e-stop reset; call enable to enable");
  }
}

SafetyTransition deviceTransition(const SafetyState& s, SafetyEvent event) {
  switch (event) {
    case SafetyEvent::kEnableAccepted:
      if (s.arming == Arming::kEstopLatched) {
        return ignored(s, "the host e-stop is latched");
      }
      if (s.link != Link::kAnswering) {
        return ignored(s, "the device does not answer");
      }
      if (s.arming == Arming::kOffUntilEnable) {
        return ignored(s, "an Enable sent before the e-stop or ~disable: call enable");
      }
      if (s.arming == Arming::kFaultLatched) {
        return ignored(s, "an Enable sent before the implausible reading: call enable");
      }
      return to(s.link, s.arming == Arming::kOnUntilEnable ? Arming::kOnUntilEnable : Arming::kOn,
                "the device enabled the amplifier");
    case SafetyEvent::kEnableRefused:
      return to(s.link, withoutTorque(s.arming), "the device refused Enable");
    case SafetyEvent::kDeviceFault:
      return to(s.link, withoutTorque(s.arming), "the device reports a fault or its e-stop");
    case SafetyEvent::kDeviceEstop:
      return to(s.link,
                s.arming == Arming::kOff  ? Arming::kOffUntilEnable
                : s.arming == Arming::kOn ? Arming::kOnUntilEnable
                                          : s.arming,
                "the device's e-stop circuit is open: torque only after an enable");
    case SafetyEvent::kImplausibleReading:
      if (s.arming == Arming::kEstopLatched) {
        return to(s.link, s.arming, "an implausible reading; the host e-stop stays latched");
      }
      return to(s.link, Arming::kFaultLatched,
                "an implausible reading (a broken encoder or amplifier): torque zero until enable");
    default:  // kAmplifierOff
      if (enableRequired(s.arming)) {
        return ignored(s, "the amplifier is off and waits for an enable");
      }
      return to(s.link, Arming::kOff, "the amplifier went off by itself");
  }
}

}  // namespace

bool operator==(const SafetyState& a, const SafetyState& b) {
  return a.link == b.link && a.arming == b.arming;
}

bool operator!=(const SafetyState& a, const SafetyState& b) { return !(a == b); }

SafetyTransition transition(const SafetyState& state, SafetyEvent event) {
  switch (event) {
    case SafetyEvent::kPortOpened:
    case SafetyEvent::kPortClosed:
    case SafetyEvent::kStateFrame:
    case SafetyEvent::kDeviceTimeout:
      return linkTransition(state, event);
    case SafetyEvent::kEnableRequested:
    case SafetyEvent::kDisableRequested:
    case SafetyEvent::kEstop:
    case SafetyEvent::kEstopReset:
      return operatorTransition(state, event);
    default:
      return deviceTransition(state, event);
  }
}

const char* stateName(DriverState state) {
  switch (state) {
    case DriverState::kDisconnected:
      return "disconnected";
    case DriverState::kConnectedDisabled:
      return "connected, disabled";
    case DriverState::kEnabled:
      return "enabled";
    case DriverState::kFault:
      return "fault";
    case DriverState::kEstop:
      return "e-stop";
  }
  return "?";
}

const char* linkName(Link link) {
  static const char* const kNames[] = {"port closed", "awaiting device", "answering"};
  const auto i = static_cast<std::size_t>(link);
  return i < sizeof(kNames) / sizeof(kNames[0]) ? kNames[i] : "?";
}

const char* armingName(Arming arming) {
  static const char* const kNames[] = {
      "off", "on", "off until enable", "on until enable", "e-stop latched", "fault latched"};
  const auto i = static_cast<std::size_t>(arming);
  return i < sizeof(kNames) / sizeof(kNames[0]) ? kNames[i] : "?";
}

const char* eventName(SafetyEvent event) {
  static const char* const kNames[] = {"port opened",    "port closed",        "state frame",
                                       "device timeout", "enable requested",   "enable accepted",
                                       "enable refused", "disable requested",  "estop",
                                       "estop reset",    "device fault",       "device estop",
                                       "amplifier off",  "implausible reading"};
  static_assert(sizeof(kNames) / sizeof(kNames[0]) == kSafetyEventCount, "a name per event");
  const auto i = static_cast<std::size_t>(event);
  return i < sizeof(kNames) / sizeof(kNames[0]) ? kNames[i] : "?";
}

}  // namespace walker_driver

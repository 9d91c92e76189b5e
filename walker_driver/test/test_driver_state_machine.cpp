// The driver's safety state machine (driver_state.h) transition by transition, the state the
// user sees, DriverCore driving the machine (on the harness of driver_core_harness.h), and the
// diagnostics' summaries as pure functions (driver_diagnostics.h). One TEST per behaviour.
#include <gtest/gtest.h>

#include <deque>
#include <set>
#include <string>
#include <vector>

#include "driver_core_harness.h"
#include "walker_driver/driver_diagnostics.h"
#include "walker_driver/driver_state.h"

namespace walker_driver {
namespace {

namespace status = protocol::status;
namespace fault = protocol::fault;
using test::Harness;

constexpr Link kLinks[] = {Link::kPortClosed, Link::kAwaitingDevice, Link::kAnswering};
constexpr Arming kArmings[] = {
    Arming::kOff,           Arming::kOn,           Arming::kOffUntilEnable,
    Arming::kOnUntilEnable, Arming::kEstopLatched, Arming::kFaultLatched};

SafetyState at(Link link, Arming arming) { return SafetyState{link, arming}; }

std::vector<SafetyEvent> allEvents() {
  std::vector<SafetyEvent> events;
  for (int e = 0; e < kSafetyEventCount; ++e) {
    events.push_back(static_cast<SafetyEvent>(e));
  }
  return events;
}

// The next state, checking that an accepted event says why.
SafetyState after(const SafetyState& s, SafetyEvent e) {
  const SafetyTransition t = transition(s, e);
  EXPECT_NE(std::string(t.reason), "")
      << eventName(e) << " in " << linkName(s.link) << ", " << armingName(s.arming);
  return t.next;
}

::testing::AssertionResult refused(const SafetyState& s, SafetyEvent e, const std::string& why) {
  const SafetyTransition t = transition(s, e);
  if (t.accepted || t.next != s) {
    return ::testing::AssertionFailure() << eventName(e) << " was not refused";
  }
  if (std::string(t.reason).find(why) == std::string::npos) {
    return ::testing::AssertionFailure() << "reason '" << t.reason << "' lacks '" << why << "'";
  }
  return ::testing::AssertionSuccess();
}

// Every state the machine reaches from its start (port closed, off) by any events.
std::vector<SafetyState> reachableStates() {
  std::vector<SafetyState> seen{SafetyState{}};
  std::deque<SafetyState> todo{SafetyState{}};
  while (!todo.empty()) {
    const SafetyState s = todo.front();
    todo.pop_front();
    for (SafetyEvent e : allEvents()) {
      const SafetyState n = transition(s, e).next;
      bool known = false;
      for (const SafetyState& k : seen) known = known || k == n;
      if (!known) {
        seen.push_back(n);
        todo.push_back(n);
      }
    }
  }
  return seen;
}

// ---------------------------------------------------------------- the link

TEST(SafetyStateMachine, StartsWithThePortClosedAndNoTorque) {
  const SafetyState s;
  EXPECT_EQ(s.link, Link::kPortClosed);
  EXPECT_EQ(s.arming, Arming::kOff);
  EXPECT_EQ(driverStateOf(s, status::kEnabled, 0), DriverState::kDisconnected);
}

TEST(SafetyStateMachine, PortOpenedAwaitsTheDeviceFromEveryLinkState) {
  for (Link l : kLinks) {
    EXPECT_EQ(after(at(l, Arming::kOff), SafetyEvent::kPortOpened).link, Link::kAwaitingDevice);
  }
}

TEST(SafetyStateMachine, AStateFrameMeansTheDeviceAnswersButNotWithThePortClosed) {
  EXPECT_EQ(after(at(Link::kAwaitingDevice, Arming::kOff), SafetyEvent::kStateFrame),
            at(Link::kAnswering, Arming::kOff));
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), SafetyEvent::kStateFrame),
            at(Link::kAnswering, Arming::kOn));
  EXPECT_TRUE(refused(at(Link::kPortClosed, Arming::kOff), SafetyEvent::kStateFrame, "closed"));
}

TEST(SafetyStateMachine, DeviceTimeoutDropsTheTorque) {
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), SafetyEvent::kDeviceTimeout),
            at(Link::kAwaitingDevice, Arming::kOff));
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOnUntilEnable), SafetyEvent::kDeviceTimeout),
            at(Link::kAwaitingDevice, Arming::kOffUntilEnable));
  EXPECT_TRUE(
      refused(at(Link::kAwaitingDevice, Arming::kOff), SafetyEvent::kDeviceTimeout, "answering"));
}

TEST(SafetyStateMachine, LosingTheLinkDropsTheTorqueAndKeepsTheLatches) {
  for (SafetyEvent e : {SafetyEvent::kPortClosed, SafetyEvent::kPortOpened}) {
    EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), e).arming, Arming::kOff);
    EXPECT_EQ(after(at(Link::kAnswering, Arming::kOnUntilEnable), e).arming,
              Arming::kOffUntilEnable);
    EXPECT_EQ(after(at(Link::kAnswering, Arming::kOffUntilEnable), e).arming,
              Arming::kOffUntilEnable);
    EXPECT_EQ(after(at(Link::kAnswering, Arming::kEstopLatched), e).arming, Arming::kEstopLatched);
  }
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), SafetyEvent::kPortClosed).link,
            Link::kPortClosed);
}

// ---------------------------------------------------------------- the operator

TEST(SafetyStateMachine, EnableIsRefusedWhileTheHostEstopIsLatched) {
  for (Link l : kLinks) {  // the e-stop's reason comes first, connected or not
    EXPECT_TRUE(refused(at(l, Arming::kEstopLatched), SafetyEvent::kEnableRequested,
                        "call reset_estop first"));
  }
}

TEST(SafetyStateMachine, EnableIsRefusedWithoutADeviceThatAnswers) {
  for (Link l : {Link::kPortClosed, Link::kAwaitingDevice}) {
    for (Arming a : {Arming::kOff, Arming::kOffUntilEnable}) {
      EXPECT_TRUE(refused(at(l, a), SafetyEvent::kEnableRequested, "not connected"));
    }
  }
}

TEST(SafetyStateMachine, TheOperatorsEnableClearsEnableRequired) {
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOffUntilEnable), SafetyEvent::kEnableRequested),
            at(Link::kAnswering, Arming::kOff));
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOnUntilEnable), SafetyEvent::kEnableRequested),
            at(Link::kAnswering, Arming::kOn));
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), SafetyEvent::kEnableRequested),
            at(Link::kAnswering, Arming::kOn));
}

TEST(SafetyStateMachine, DisableHoldsTheTorqueOffUntilAnEnable) {
  for (Link l : kLinks) {
    for (Arming a : {Arming::kOff, Arming::kOn, Arming::kOffUntilEnable, Arming::kOnUntilEnable}) {
      EXPECT_EQ(after(at(l, a), SafetyEvent::kDisableRequested), at(l, Arming::kOffUntilEnable));
    }
    EXPECT_EQ(after(at(l, Arming::kEstopLatched), SafetyEvent::kDisableRequested),
              at(l, Arming::kEstopLatched));
  }
}

TEST(SafetyStateMachine, TheHostEstopLatchesFromEveryState) {
  for (Link l : kLinks) {
    for (Arming a : kArmings) {
      const SafetyState n = after(at(l, a), SafetyEvent::kEstop);
      EXPECT_EQ(n, at(l, Arming::kEstopLatched));
      EXPECT_EQ(driverStateOf(n, status::kEnabled, 0),
                l == Link::kAnswering ? DriverState::kEstop : DriverState::kDisconnected);
    }
  }
}

TEST(SafetyStateMachine, EstopReleaseNeedsAnExplicitEnable) {
  SafetyState s = after(at(Link::kAnswering, Arming::kOn), SafetyEvent::kEstop);
  s = after(s, SafetyEvent::kEstopReset);
  EXPECT_EQ(s.arming, Arming::kOffUntilEnable);
  EXPECT_TRUE(enableRequired(s.arming));
  EXPECT_FALSE(torqueWanted(s.arming));
  // Nothing the device does brings the torque back: only the operator's enable.
  for (SafetyEvent e : {SafetyEvent::kStateFrame, SafetyEvent::kAmplifierOff,
                        SafetyEvent::kDeviceFault, SafetyEvent::kEnableRefused}) {
    EXPECT_FALSE(torqueWanted(after(s, e).arming)) << eventName(e);
    EXPECT_TRUE(enableRequired(after(s, e).arming)) << eventName(e);
  }
  s = after(s, SafetyEvent::kEnableRequested);
  EXPECT_EQ(s.arming, Arming::kOff);
  EXPECT_EQ(after(s, SafetyEvent::kEnableAccepted).arming, Arming::kOn);
}

TEST(SafetyStateMachine, EstopResetWithoutALatchIsIgnored) {
  for (Arming a : {Arming::kOff, Arming::kOn, Arming::kOffUntilEnable}) {
    EXPECT_TRUE(
        refused(at(Link::kAnswering, a), SafetyEvent::kEstopReset, "no host e-stop was latched"));
  }
  const SafetyTransition t =
      transition(at(Link::kAnswering, Arming::kEstopLatched), SafetyEvent::kEstopReset);
  EXPECT_STREQ(t.reason, "host e-stop reset; call enable to enable");
}

// ---------------------------------------------------------------- the device

TEST(SafetyStateMachine, TheDevicesAcceptedEnableTurnsTheTorqueOn) {
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOff), SafetyEvent::kEnableAccepted),
            at(Link::kAnswering, Arming::kOn));
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOnUntilEnable), SafetyEvent::kEnableAccepted),
            at(Link::kAnswering, Arming::kOnUntilEnable));
  // An Enable sent before an e-stop or ~disable: torque needs a new ~enable.
  EXPECT_TRUE(refused(at(Link::kAnswering, Arming::kOffUntilEnable), SafetyEvent::kEnableAccepted,
                      "call enable"));
  EXPECT_TRUE(
      refused(at(Link::kAnswering, Arming::kEstopLatched), SafetyEvent::kEnableAccepted, "e-stop"));
  EXPECT_TRUE(
      refused(at(Link::kAwaitingDevice, Arming::kOff), SafetyEvent::kEnableAccepted, "answer"));
}

TEST(SafetyStateMachine, ARefusedEnableOrADeviceFaultTurnsTheTorqueOff) {
  for (SafetyEvent e : {SafetyEvent::kEnableRefused, SafetyEvent::kDeviceFault}) {
    EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), e), at(Link::kAnswering, Arming::kOff));
    EXPECT_EQ(after(at(Link::kAnswering, Arming::kOnUntilEnable), e),
              at(Link::kAnswering, Arming::kOffUntilEnable));
    EXPECT_EQ(after(at(Link::kAnswering, Arming::kEstopLatched), e),
              at(Link::kAnswering, Arming::kEstopLatched));
  }
}

TEST(SafetyStateMachine, TheDevicesEstopRequiresAnExplicitEnable) {
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOff), SafetyEvent::kDeviceEstop).arming,
            Arming::kOffUntilEnable);
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), SafetyEvent::kDeviceEstop).arming,
            Arming::kOnUntilEnable);
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kEstopLatched), SafetyEvent::kDeviceEstop).arming,
            Arming::kEstopLatched);
}

TEST(SafetyStateMachine, AnAmplifierOffByItselfTurnsTheTorqueOffUnlessAnEnableIsRequired) {
  EXPECT_EQ(after(at(Link::kAnswering, Arming::kOn), SafetyEvent::kAmplifierOff).arming,
            Arming::kOff);
  EXPECT_TRUE(transition(at(Link::kAnswering, Arming::kOff), SafetyEvent::kAmplifierOff).accepted);
  for (Arming a : {Arming::kOffUntilEnable, Arming::kOnUntilEnable, Arming::kEstopLatched}) {
    EXPECT_TRUE(refused(at(Link::kAnswering, a), SafetyEvent::kAmplifierOff, "enable"));
  }
}

// ---------------------------------------------------------------- the whole table

TEST(SafetyStateMachine, TheReachableStatesKeepTheInvariants) {
  const std::vector<SafetyState> states = reachableStates();
  // Every arming but the torque without an answering device: 3 + 3 + 6.
  EXPECT_EQ(states.size(), 14u);
  for (const SafetyState& s : states) {
    if (torqueWanted(s.arming)) {
      EXPECT_EQ(s.link, Link::kAnswering) << armingName(s.arming);
    }
  }
}

TEST(SafetyStateMachine, ARefusedEventChangesNothingAndEveryEventSaysWhy) {
  std::set<std::string> names;
  for (const SafetyState& s : reachableStates()) {
    for (SafetyEvent e : allEvents()) {
      const SafetyTransition t = transition(s, e);
      EXPECT_NE(std::string(t.reason), "");
      if (!t.accepted) {
        EXPECT_EQ(t.next, s) << eventName(e);
      }
      names.insert(eventName(e));
    }
  }
  EXPECT_EQ(names.size(), static_cast<std::size_t>(kSafetyEventCount));
  EXPECT_EQ(names.count("?"), 0u);
}

// ---------------------------------------------------------------- implausible readings

TEST(SafetyStateMachine, AnImplausibleReadingLatchesTheFaultFromEveryStateButTheEstop) {
  for (Link l : kLinks) {
    for (Arming a : kArmings) {
      const SafetyState n = after(at(l, a), SafetyEvent::kImplausibleReading);
      EXPECT_TRUE(transition(at(l, a), SafetyEvent::kImplausibleReading).accepted);
      EXPECT_EQ(n,
                at(l, a == Arming::kEstopLatched ? Arming::kEstopLatched : Arming::kFaultLatched))
          << armingName(a);
    }
  }
  const SafetyState fault = at(Link::kAnswering, Arming::kFaultLatched);
  EXPECT_FALSE(torqueWanted(fault.arming));
  EXPECT_TRUE(enableRequired(fault.arming));  // auto_enable waits for the operator
  EXPECT_EQ(driverStateOf(fault, status::kEnabled, 0), DriverState::kFault);
  EXPECT_EQ(driverStateOf(fault, 0, 0), DriverState::kFault);
  EXPECT_EQ(driverStateOf(fault, status::kEstop, 0), DriverState::kEstop);  // the e-stop first
  EXPECT_EQ(driverStateOf(at(Link::kAwaitingDevice, Arming::kFaultLatched), 0, 0),
            DriverState::kDisconnected);
}

TEST(SafetyStateMachine, TheReadingsFaultClearsByTheOperatorsEnableOnly) {
  const SafetyState fault = at(Link::kAnswering, Arming::kFaultLatched);
  // Nothing the device or the link does, and no ~disable, clears it.
  for (SafetyEvent e :
       {SafetyEvent::kStateFrame, SafetyEvent::kDeviceTimeout, SafetyEvent::kPortOpened,
        SafetyEvent::kPortClosed, SafetyEvent::kEnableAccepted, SafetyEvent::kEnableRefused,
        SafetyEvent::kDeviceFault, SafetyEvent::kDeviceEstop, SafetyEvent::kAmplifierOff,
        SafetyEvent::kDisableRequested, SafetyEvent::kEstopReset}) {
    EXPECT_EQ(after(fault, e).arming, Arming::kFaultLatched) << eventName(e);
  }
  EXPECT_TRUE(refused(fault, SafetyEvent::kEnableAccepted, "before the implausible reading"));
  EXPECT_TRUE(refused(at(Link::kAwaitingDevice, Arming::kFaultLatched),
                      SafetyEvent::kEnableRequested, "not connected"));
  const SafetyTransition enable = transition(fault, SafetyEvent::kEnableRequested);
  EXPECT_EQ(enable.next, at(Link::kAnswering, Arming::kOff));
  EXPECT_STREQ(enable.reason, "the operator's enable clears the implausible reading's fault");
  EXPECT_EQ(after(enable.next, SafetyEvent::kEnableAccepted).arming, Arming::kOn);
  EXPECT_EQ(after(fault, SafetyEvent::kEstop).arming, Arming::kEstopLatched);
}

TEST(SafetyStateMachine, TheUsersStateFromTheHostsStateAndTheDevicesReport) {
  const SafetyState on = at(Link::kAnswering, Arming::kOn);
  EXPECT_EQ(driverStateOf(at(Link::kAwaitingDevice, Arming::kOff), status::kEnabled, 0),
            DriverState::kDisconnected);
  EXPECT_EQ(driverStateOf(on, status::kEnabled, 0), DriverState::kEnabled);
  EXPECT_EQ(driverStateOf(on, 0, 0), DriverState::kConnectedDisabled);  // the device is off
  EXPECT_EQ(driverStateOf(at(Link::kAnswering, Arming::kOff), status::kEnabled, 0),
            DriverState::kConnectedDisabled);  // the host does not want it on
  EXPECT_EQ(driverStateOf(on, status::kEnabled, fault::kAmplifierAlarm), DriverState::kFault);
  EXPECT_EQ(driverStateOf(on, status::kFault, 0), DriverState::kFault);
  EXPECT_EQ(driverStateOf(on, status::kEstop | status::kFault, fault::kAmplifierAlarm),
            DriverState::kEstop);  // the e-stop first
}

// ---------------------------------------------------------------- DriverCore on the machine

TEST(DriverCoreStateMachine, EnableThenHostEstopThenResetThenEnable) {
  Harness h;
  EXPECT_EQ(h.core.safetyState(), at(Link::kAwaitingDevice, Arming::kOff));
  h.enable();
  EXPECT_EQ(h.core.safetyState(), at(Link::kAnswering, Arming::kOn));
  h.core.estop(h.t);
  EXPECT_EQ(h.core.safetyState().arming, Arming::kEstopLatched);
  EXPECT_STREQ(h.core.snapshot(h.t).safety_reason, "host e-stop latched: torque zero");
  std::string why;
  h.core.resetEstop(&why);
  EXPECT_EQ(h.core.safetyState().arming, Arming::kOffUntilEnable);
  EXPECT_TRUE(h.core.snapshot(h.t).enable_required);
  h.device_status &= static_cast<std::uint16_t>(~status::kEnabled);
  h.run(0.01);
  h.enable();
  EXPECT_EQ(h.core.safetyState(), at(Link::kAnswering, Arming::kOn));
  EXPECT_FALSE(h.core.snapshot(h.t).enable_required);
}

TEST(DriverCoreStateMachine, ACommandTimeoutGivesZeroTorqueAndStaysEnabled) {
  Harness h;
  h.enable();
  h.command(1.0, 5);
  ASSERT_GT(h.lastCurrent(), 0);
  h.run(0.025);  // no command for longer than command_timeout
  EXPECT_EQ(h.lastCurrent(), 0);
  EXPECT_EQ(h.core.safetyState(), at(Link::kAnswering, Arming::kOn));
  EXPECT_EQ(h.core.state(), DriverState::kEnabled);
  EXPECT_DOUBLE_EQ(h.core.snapshot(h.t).output_torque_nm, 0.0);
}

TEST(DriverCoreStateMachine, ADeviceTimeoutTurnsTheTorqueOff) {
  Harness h;
  h.enable();
  h.command(1.0, 5);
  h.streaming = false;
  h.run(0.025);
  EXPECT_EQ(h.core.safetyState(), at(Link::kAwaitingDevice, Arming::kOff));
  EXPECT_STREQ(h.core.snapshot(h.t).safety_reason,
               "no State frame within device_timeout: torque zero");
  EXPECT_DOUBLE_EQ(h.core.snapshot(h.t).output_torque_nm, 0.0);
}

TEST(DriverCoreStateMachine, TheDevicesEstopLeavesTheDriverWaitingForAnEnable) {
  Harness h;
  h.enable();
  h.device_status =
      static_cast<std::uint16_t>((h.device_status | status::kEstop) & ~status::kEnabled);
  h.run(0.003);
  EXPECT_EQ(h.core.safetyState().arming, Arming::kOffUntilEnable);
  h.device_status &= static_cast<std::uint16_t>(~status::kEstop);
  h.command(1.0, 50);
  EXPECT_EQ(h.core.safetyState().arming, Arming::kOffUntilEnable);
  EXPECT_EQ(h.core.state(), DriverState::kConnectedDisabled);
}

// ---------------------------------------------------------------- diagnostics

DriverSnapshot snapshotIn(DriverState state) {
  DriverSnapshot s;
  s.state = state;
  s.port_open = state != DriverState::kDisconnected;
  s.device_alive = state != DriverState::kDisconnected;
  return s;
}

TEST(DriverDiagnostics, DisconnectedIsAnErrorThatNamesThePortsTrouble) {
  diagnostics::SafetySummaryContext context;
  DriverSnapshot s = snapshotIn(DriverState::kDisconnected);
  EXPECT_EQ(diagnostics::safetySummary(s, context).level, diagnostics::DiagnosticLevel::kError);
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "disconnected: port closed; torque zero");
  context.port_error = "No such file or directory";
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "disconnected: No such file or directory; torque zero");
  s.port_open = true;
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "disconnected: no State frames from the device; torque zero");
}

TEST(DriverDiagnostics, EstopAndFaultAreErrorsThatSayTheWayOut) {
  const diagnostics::SafetySummaryContext context;
  DriverSnapshot s = snapshotIn(DriverState::kEstop);
  s.host_estop = true;
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "e-stop latched (host): torque zero; ~reset_estop, then ~enable");
  s.host_estop = false;
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "e-stop: the device's e-stop circuit is open; torque zero");
  s = snapshotIn(DriverState::kFault);
  s.device_faults = fault::kAmplifierAlarm | fault::kCommandTimeout;
  const diagnostics::DiagnosticSummary f = diagnostics::safetySummary(s, context);
  EXPECT_EQ(f.level, diagnostics::DiagnosticLevel::kError);
  EXPECT_EQ(f.message,
            "device fault (command_timeout, amplifier_alarm): torque zero; ~enable clears it");
}

TEST(DriverDiagnostics, AnImplausibleReadingsFaultNamesTheReadingAndTheWayOut) {
  const diagnostics::SafetySummaryContext context;
  DriverSnapshot s = snapshotIn(DriverState::kFault);
  s.reading_fault = true;
  s.latched_reading.kind = ReadingFault::kCurrent;
  s.latched_reading.current_name = "measured";
  s.latched_reading.current_ma = 32767;
  s.latched_reading.max_current_ma = 3300;
  const diagnostics::DiagnosticSummary f = diagnostics::safetySummary(s, context);
  EXPECT_EQ(f.level, diagnostics::DiagnosticLevel::kError);
  EXPECT_EQ(f.message,
            "fault: implausible reading: motor current 32767 mA (measured) is beyond +-3300 mA "
            "(max_motor_current); torque zero; ~enable clears it once the readings are plausible");
  s.device_faults = fault::kMotorEncoder;
  EXPECT_NE(diagnostics::safetySummary(s, context).message.find("; device faults: motor_encoder"),
            std::string::npos);
  // The WARN of the period: only when frames were judged implausible in it.
  DriverCounters before;
  EXPECT_TRUE(diagnostics::readingWarnings(s, before).empty());
  s.counters.implausible_angles = 2;
  s.last_implausible = s.latched_reading;
  EXPECT_EQ(diagnostics::readingWarnings(s, before),
            std::vector<std::string>{"implausible readings (latest: motor current 32767 mA "
                                     "(measured) is beyond +-3300 mA (max_motor_current))"});
  EXPECT_TRUE(diagnostics::readingWarnings(s, s.counters).empty());
}

TEST(DriverDiagnostics, EnabledWarnsWithoutAFreshCommand) {
  diagnostics::SafetySummaryContext context;
  context.command_timeout_s = 0.02;
  DriverSnapshot s = snapshotIn(DriverState::kEnabled);
  EXPECT_EQ(diagnostics::safetySummary(s, context).level, diagnostics::DiagnosticLevel::kWarn);
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "enabled, waiting for walker/hip_torque: torque zero");
  s.have_command = true;
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "command timeout: no walker/hip_torque for more than 20.000 ms, holding zero torque");
  s.command_fresh = true;
  EXPECT_EQ(diagnostics::safetySummary(s, context).level, diagnostics::DiagnosticLevel::kOk);
  EXPECT_EQ(diagnostics::safetySummary(s, context).message, "enabled");
}

TEST(DriverDiagnostics, ConnectedDisabledSaysWhatBringsTheTorqueBack) {
  diagnostics::SafetySummaryContext context;
  DriverSnapshot s = snapshotIn(DriverState::kConnectedDisabled);
  EXPECT_EQ(diagnostics::safetySummary(s, context).level, diagnostics::DiagnosticLevel::kOk);
  EXPECT_EQ(diagnostics::safetySummary(s, context).message, "connected, disabled (~enable)");
  s.enable_required = true;
  EXPECT_EQ(diagnostics::safetySummary(s, context).message, "connected, disabled (~enable)");
  context.auto_enable = true;
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "connected, disabled (~enable: after an e-stop or ~disable auto_enable waits for it)");
  s.request_pending = true;
  EXPECT_EQ(diagnostics::safetySummary(s, context).message,
            "connected, disabled (request pending)");
}

TEST(DriverDiagnostics, RejectedCommandsWarnOnlyInThePeriodTheyCame) {
  DriverCounters before;
  DriverCounters now;
  EXPECT_TRUE(diagnostics::commandRejectionWarnings(now, before).empty());
  now.commands_out_of_range = 1;
  EXPECT_EQ(diagnostics::commandRejectionWarnings(now, before),
            std::vector<std::string>{"rejected NaN or out-of-range commands (zeroed)"});
  now.commands_bad_stamp = 3;
  EXPECT_EQ(diagnostics::commandRejectionWarnings(now, before).size(), 2u);
  EXPECT_TRUE(diagnostics::commandRejectionWarnings(now, now).empty());
}

TEST(DriverDiagnostics, TheLinkIsDegradedBelow95PercentOfIntactFrames) {
  protocol::DecoderStats before;
  protocol::DecoderStats now;
  EXPECT_DOUBLE_EQ(diagnostics::linkQualityPercent(now, before), 0.0);  // nothing sent
  now.frames_ok = 940;
  now.crc_errors = 40;
  now.dropped_frames = 20;
  const double quality = diagnostics::linkQualityPercent(now, before);
  EXPECT_DOUBLE_EQ(quality, 94.0);
  DriverSnapshot s = snapshotIn(DriverState::kConnectedDisabled);
  const diagnostics::DiagnosticSummary degraded = diagnostics::linkSummary(s, quality);
  EXPECT_EQ(degraded.level, diagnostics::DiagnosticLevel::kWarn);
  EXPECT_EQ(degraded.message, "link degraded: 94 % of the frames arrive intact");
  EXPECT_EQ(diagnostics::linkSummary(s, 95.0).message, "link OK");
  s.device_alive = false;
  EXPECT_EQ(diagnostics::linkSummary(s, 100.0).message, "no State frames from the device");
  s.port_open = false;
  EXPECT_EQ(diagnostics::linkSummary(s, 100.0).level, diagnostics::DiagnosticLevel::kError);
  EXPECT_EQ(diagnostics::linkSummary(s, 100.0).message, "port closed");
}

TEST(DriverDiagnostics, StatusAndFaultBitsByName) {
  EXPECT_EQ(diagnostics::faultNames(0), "none");
  EXPECT_EQ(diagnostics::faultNames(fault::kOvercurrent | 0x8000), "overcurrent, reserved bits");
  EXPECT_EQ(diagnostics::statusNames(0), "none");
  EXPECT_EQ(diagnostics::statusNames(status::kEnabled | status::kEstop), "enabled, estop");
  EXPECT_EQ(diagnostics::millisecondsText(0.0185), "18.500");
}

}  // namespace
}  // namespace walker_driver

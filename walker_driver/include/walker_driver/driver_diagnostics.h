// The driver's diagnostics as pure functions of DriverCore's snapshot (namespace
// walker_driver::diagnostics): the summary (level and text) of "walker_driver: safety" and
// "walker_driver: link", the warnings about rejected commands, and the names of the device's
// status and fault bits. No ROS: the node copies them into diagnostic_updater (DiagnosticLevel's
// values are diagnostic_msgs/DiagnosticStatus's), and test/test_driver_state_machine.cpp checks
// them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "walker_driver/driver_core.h"

namespace walker_driver {
namespace diagnostics {

enum class DiagnosticLevel : std::uint8_t { kOk = 0, kWarn = 1, kError = 2 };

struct DiagnosticSummary {
  DiagnosticLevel level = DiagnosticLevel::kOk;
  std::string message;
};

// What the safety summary needs beyond the snapshot: the port's last open error ("" when none),
// the configuration's auto_enable and command timeout.
struct SafetySummaryContext {
  std::string port_error;
  bool auto_enable = false;
  double command_timeout_s = kDefaultCommandTimeoutS;
};
DiagnosticSummary safetySummary(const DriverSnapshot& s, const SafetySummaryContext& context);

// The WARN texts for the commands rejected since the previous report (NaN or out of range,
// stamps out of range); empty when none were.
std::vector<std::string> commandRejectionWarnings(const DriverCounters& now,
                                                  const DriverCounters& previous);

// The WARN text for State frames judged implausible since the previous report (counts, angles,
// rates, currents: each also latches the fault), with the latest; empty when none were.
std::vector<std::string> readingWarnings(const DriverSnapshot& now, const DriverCounters& previous);

// Accepted frames among those the device sent since the previous report, in percent (0 when it
// sent none).
double linkQualityPercent(const protocol::DecoderStats& now,
                          const protocol::DecoderStats& previous);
DiagnosticSummary linkSummary(const DriverSnapshot& s, double quality_percent);

// "overcurrent, command_timeout", "enabled, estop"...; "none" without a bit.
std::string faultNames(std::uint16_t faults);
std::string statusNames(std::uint16_t status_bits);
// Seconds as milliseconds with three decimals ("20.000").
std::string millisecondsText(double seconds);

}  // namespace diagnostics
}  // namespace walker_driver

#include "walker_driver/driver_diagnostics.h"

#include <sstream>
#include <utility>

namespace walker_driver {
namespace diagnostics {

namespace {

DiagnosticSummary ok(std::string message) { return {DiagnosticLevel::kOk, std::move(message)}; }
DiagnosticSummary warn(std::string message) { return {DiagnosticLevel::kWarn, std::move(message)}; }
DiagnosticSummary error(std::string message) {
  return {DiagnosticLevel::kError, std::move(message)};
}

DiagnosticSummary enabledSummary(const DriverSnapshot& s, double command_timeout_s) {
  if (!s.have_command) {
    return warn("enabled, waiting for walker/hip_torque: torque zero");
  }
  if (!s.command_fresh) {
    return warn("command timeout: no walker/hip_torque for more than " +
                millisecondsText(command_timeout_s) + " ms, holding zero torque");
  }
  return ok("enabled");
}

}  // namespace

DiagnosticSummary safetySummary(const DriverSnapshot& s, const SafetySummaryContext& context) {
  switch (s.state) {
    case DriverState::kDisconnected:
      if (s.port_open) {
        return error("disconnected: no State frames from the device; torque zero");
      }
      return error(
          "disconnected: " + (context.port_error.empty() ? "port closed" : context.port_error) +
          "; torque zero");
    case DriverState::kEstop:
      return error(s.host_estop ? "e-stop latched (host): torque zero; ~reset_estop, then ~enable"
                                : "e-stop: the device's e-stop circuit is open; torque zero");
    case DriverState::kFault:
      if (s.reading_fault) {
        return error("fault: implausible reading: " + describeReading(s.latched_reading) +
                     "; torque zero; ~enable clears it once the readings are plausible" +
                     (s.device_faults != 0 ? "; device faults: " + faultNames(s.device_faults)
                                           : std::string()));
      }
      return error("device fault (" + faultNames(s.device_faults) +
                   "): torque zero; ~enable clears it");
    case DriverState::kEnabled:
      return enabledSummary(s, context.command_timeout_s);
    case DriverState::kConnectedDisabled:
      break;
  }
  if (s.request_pending) {
    return ok("connected, disabled (request pending)");
  }
  if (s.enable_required && context.auto_enable) {
    return ok(
        "connected, disabled (~enable: after an e-stop or ~disable auto_enable waits for it)");
  }
  return ok("connected, disabled (~enable)");
}

std::vector<std::string> commandRejectionWarnings(const DriverCounters& now,
                                                  const DriverCounters& previous) {
  std::vector<std::string> warnings;
  if (now.commands_nan + now.commands_out_of_range >
      previous.commands_nan + previous.commands_out_of_range) {
    warnings.emplace_back("rejected NaN or out-of-range commands (zeroed)");
  }
  if (now.commands_bad_stamp > previous.commands_bad_stamp) {
    warnings.emplace_back("rejected commands with a stamp out of range (not applied)");
  }
  return warnings;
}

std::vector<std::string> readingWarnings(const DriverSnapshot& now,
                                         const DriverCounters& previous) {
  const DriverCounters& c = now.counters;
  std::vector<std::string> warnings;
  if (c.implausible_count_jumps + c.implausible_angles + c.implausible_rates +
          c.implausible_currents >
      previous.implausible_count_jumps + previous.implausible_angles + previous.implausible_rates +
          previous.implausible_currents) {
    warnings.emplace_back("implausible readings (latest: " + describeReading(now.last_implausible) +
                          ")");
  }
  return warnings;
}

double linkQualityPercent(const protocol::DecoderStats& now,
                          const protocol::DecoderStats& previous) {
  const std::uint64_t ok_frames = now.frames_ok - previous.frames_ok;
  const std::uint64_t lost =
      (now.dropped_frames - previous.dropped_frames) + (now.rejected() - previous.rejected());
  return ok_frames + lost > 0 ? 100.0 * static_cast<double>(ok_frames) / (ok_frames + lost) : 0.0;
}

DiagnosticSummary linkSummary(const DriverSnapshot& s, double quality_percent) {
  if (!s.port_open) {
    return error("port closed");
  }
  if (!s.device_alive) {
    return error("no State frames from the device");
  }
  if (quality_percent < 95.0) {
    std::ostringstream m;
    m.precision(3);
    m << "link degraded: " << quality_percent << " % of the frames arrive intact";
    return warn(m.str());
  }
  return ok("link OK");
}

std::string faultNames(std::uint16_t faults) {
  namespace f = protocol::fault;
  static const std::pair<std::uint16_t, const char*> kNames[] = {
      {f::kOvercurrent, "overcurrent"},
      {f::kMotorEncoder, "motor_encoder"},
      {f::kInnerKneeEncoder, "inner_knee_encoder"},
      {f::kOuterKneeEncoder, "outer_knee_encoder"},
      {f::kCommandTimeout, "command_timeout"},
      {f::kAmplifierAlarm, "amplifier_alarm"},
      {f::kSupplyVoltage, "supply_voltage"},
      {f::kOverTemperature, "over_temperature"},
  };
  std::string s;
  for (const auto& n : kNames) {
    if (faults & n.first) {
      s += (s.empty() ? "" : ", ") + std::string(n.second);
    }
  }
  if (faults & ~f::kDefinedMask) {
    s += (s.empty() ? "" : ", ") + std::string("reserved bits");
  }
  return s.empty() ? "none" : s;
}

std::string statusNames(std::uint16_t status_bits) {
  namespace s = protocol::status;
  std::string r;
  auto add = [&r](const char* n) { r += (r.empty() ? "" : ", ") + std::string(n); };
  if (status_bits & s::kEnabled) add("enabled");
  if (status_bits & s::kEstop) add("estop");
  if (status_bits & s::kFault) add("fault");
  if (status_bits & s::kCommandValid) add("command_valid");
  if (status_bits & s::kCurrentLimited) add("current_limited");
  return r.empty() ? "none" : r;
}

std::string millisecondsText(double seconds) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << seconds * 1e3;
  return s.str();
}

}  // namespace diagnostics
}  // namespace walker_driver

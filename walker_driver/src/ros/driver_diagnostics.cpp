// walker_driver_node's diagnostics (the global queue): "walker_driver: safety" and
// "walker_driver: link", from a snapshot the I/O thread takes.
#include "walker_driver/driver_diagnostics.h"
#include "driver_node.h"

namespace walker_driver {
namespace {

using diagnostics::faultNames;
using diagnostics::statusNames;
std::string ms(double seconds) { return diagnostics::millisecondsText(seconds); }

void setSummary(const diagnostics::DiagnosticSummary& summary,
                diagnostic_updater::DiagnosticStatusWrapper& st) {
  // DiagnosticLevel's values are diagnostic_msgs/DiagnosticStatus's.
  st.summary(static_cast<std::uint8_t>(summary.level), summary.message);
}

}  // namespace

DriverNode::DiagData DriverNode::diagData() {
  return inLoop<DiagData>(
      [this](double now) {
        DiagData r;
        r.snap = core_.snapshot(now);
        r.rtt = core_.roundTrip().summary();
        r.line = core_.lineTime().summary();
        r.valid = true;
        return r;
      },
      DiagData{});
}

namespace {
std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

DriverNode::SourceReport DriverNode::sourceReport() {
  SourceReport r;
  r.ignored = command_sub_.foreignPublishers();
  r.bounds = command_sub_.counters();
  r.publishers = command_sub_.getNumPublishers() + static_cast<std::uint32_t>(r.ignored.size());
  std::lock_guard<std::mutex> lock(mailbox_mutex_);
  r.foreign = source_gate_.rejected();
  r.last_foreign = source_gate_.lastForeignSource();
  return r;
}

void DriverNode::diagnoseSafety(diagnostic_updater::DiagnosticStatusWrapper& st) {
  const DiagData d = diagData();
  if (!d.valid) {
    st.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "the I/O thread does not answer");
    return;
  }
  const SourceReport source = sourceReport();
  summarizeSafety(d.snap, st);
  warnOfRejections(d.snap, source, st);
  addSafetyValues(d.snap, source, st);
}

void DriverNode::summarizeSafety(const DriverSnapshot& s,
                                 diagnostic_updater::DiagnosticStatusWrapper& st) {
  diagnostics::SafetySummaryContext context;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    context.port_error = port_error_;
  }
  context.auto_enable = options_.core.auto_enable;
  context.command_timeout_s = options_.core.command_timeout_s;
  setSummary(diagnostics::safetySummary(s, context), st);
}

// WARN for what was rejected in the period, and for a second publisher.
void DriverNode::warnOfRejections(const DriverSnapshot& s, const SourceReport& r,
                                  diagnostic_updater::DiagnosticStatusWrapper& st) {
  using diagnostic_msgs::DiagnosticStatus;
  const DriverCounters& c = s.counters;
  for (const std::string& warning : diagnostics::commandRejectionWarnings(c, last_counters_)) {
    st.mergeSummary(DiagnosticStatus::WARN, warning);
  }
  for (const std::string& warning : diagnostics::readingWarnings(s, last_counters_)) {
    st.mergeSummary(DiagnosticStatus::WARN, warning);
  }
  last_counters_ = c;
  if (r.publishers > 1) {
    st.mergeSummary(DiagnosticStatus::WARN, std::to_string(r.publishers) + " publishers on " +
                                                command_sub_.getTopic() + " (obeying only " +
                                                source_gate_.allowedText() + ")");
    ROS_WARN_THROTTLE(10.0, "walker_driver: %u publishers on %s (obeying only %s)", r.publishers,
                      command_sub_.getTopic().c_str(), source_gate_.allowedText().c_str());
  }
  if (!r.ignored.empty()) {
    st.mergeSummary(DiagnosticStatus::WARN, "ignoring " + joinNames(r.ignored) + " on " +
                                                command_sub_.getTopic() + " (not connected)");
  }
  if (r.foreign > last_foreign_) {
    st.mergeSummary(DiagnosticStatus::WARN,
                    "rejected commands from a foreign source (" + r.last_foreign + ")");
  }
  last_foreign_ = r.foreign;
}

void DriverNode::addSafetyValues(const DriverSnapshot& s, const SourceReport& r,
                                 diagnostic_updater::DiagnosticStatusWrapper& st) {
  const DriverCounters& c = s.counters;
  st.add("state", stateName(s.state));
  st.add("host e-stop latched", s.host_estop);
  st.add("enable required (after an e-stop or disable)", s.enable_required);
  st.add("device status", statusNames(s.device_status));
  st.add("device faults", faultNames(s.device_faults));
  st.add("command fresh", s.command_fresh);
  st.add("command timeout (ms)", ms(options_.core.command_timeout_s));
  st.add("command timeouts", c.command_timeouts);
  st.add("commands received", c.commands);
  st.add("commands rejected: NaN", c.commands_nan);
  st.add("commands rejected: out of range", c.commands_out_of_range);
  st.add("commands rejected: stamp out of range", c.commands_bad_stamp);
  st.add("commands rejected: foreign source", r.foreign);
  st.add("last foreign source", r.last_foreign.empty() ? std::string("none") : r.last_foreign);
  st.add("command source", source_gate_.allowedText());
  st.add("command publishers", r.publishers);
  st.add("ignored command publishers (not connected)",
         r.ignored.empty() ? std::string("none") : joinNames(r.ignored));
  st.add("commands rejected: message too large", r.bounds.rejected_too_large);
  st.add("commands rejected: counts beyond the bytes", r.bounds.rejected_malformed);
  st.add("max command stamp age (s)", options_.command_stamp_window.max_age_s);
  st.add("max command stamp ahead (s)", options_.command_stamp_window.max_ahead_s);
  st.add("commands clamped at max_torque", c.commands_clamped);
  st.add("torque frames rate-limited", c.commands_rate_limited);
  st.add("max torque (N m)", options_.core.max_torque_nm);
  st.add("max torque rate (N m/s)", options_.core.max_torque_rate_nm_per_s);
  st.add("torque sent (N m)", s.output_torque_nm);
  st.add("current sent (mA)", s.sent_current_ma);
  st.add("current applied by the device (mA)", s.applied_current_ma);
  st.add("current measured (mA)", s.measured_current_ma);
  st.add("device faults seen", c.device_faults);
  st.add("fault latched: implausible reading", s.reading_fault);
  st.add("latched reading",
         s.reading_fault ? describeReading(s.latched_reading) : std::string("none"));
  st.add("readings plausible now", s.readings_plausible);
  st.add("implausible readings: count jump", c.implausible_count_jumps);
  st.add("implausible readings: angle out of range", c.implausible_angles);
  st.add("implausible readings: rate beyond limit", c.implausible_rates);
  st.add("implausible readings: current beyond range", c.implausible_currents);
  st.add("reading faults latched", c.reading_faults);
  st.add("last implausible reading",
         s.last_implausible.found() ? describeReading(s.last_implausible) : std::string("none"));
  st.add("joint limits", options_.core.plausibility.describeLimits());
  st.add("max motor current (mA)", options_.core.max_motor_current_ma);
  st.add("enable frames sent", c.enable_attempts);
  st.add("disable frames sent", c.disable_attempts);
  st.add("enables refused", c.enables_rejected);
  st.add("calibration counts (hip, inner, outer)",
         std::to_string(s.calibration.counts_at_pose[0]) + ", " +
             std::to_string(s.calibration.counts_at_pose[1]) + ", " +
             std::to_string(s.calibration.counts_at_pose[2]));
}

void DriverNode::diagnoseLink(diagnostic_updater::DiagnosticStatusWrapper& st) {
  using diagnostic_msgs::DiagnosticStatus;
  const DiagData d = diagData();
  if (!d.valid) {
    st.summary(DiagnosticStatus::ERROR, "the I/O thread does not answer");
    return;
  }
  // Link quality over the last period: accepted frames among those the device sent.
  const double quality = diagnostics::linkQualityPercent(d.snap.link, last_link_);
  last_link_ = d.snap.link;
  setSummary(diagnostics::linkSummary(d.snap, quality), st);
  addLinkValues(d, quality, st);
}

void DriverNode::addLinkValues(const DiagData& d, double quality,
                               diagnostic_updater::DiagnosticStatusWrapper& st) {
  const DriverSnapshot& s = d.snap;
  const protocol::DecoderStats& l = s.link;
  const DriverCounters& c = s.counters;
  st.add("port", options_.port);
  st.add("baud", options_.baud);
  st.add("connections", c.connections);
  st.add("device timeouts", c.device_timeouts);
  st.add("link quality (%)", quality);
  st.add("state rate (Hz)", s.state_period_s > 0.0 ? 1.0 / s.state_period_s : 0.0);
  st.add("state frames", c.state_frames);
  st.add("frames ok", l.frames_ok);
  st.add("crc errors", l.crc_errors);
  st.add("cobs errors", l.cobs_errors);
  st.add("truncated", l.truncated);
  st.add("oversized", l.oversized);
  st.add("bad version", l.bad_version);
  st.add("unknown type", l.unknown_type);
  st.add("bad length", l.bad_length);
  st.add("late or duplicate frames (sequence)", l.out_of_order);
  st.add("dropped frames (sequence gaps)", l.dropped_frames);
  st.add("sequence resyncs", l.sequence_resyncs);
  st.add("late state frames (> 2 periods)", c.late_state_frames);
  st.add("bytes received", l.bytes_received);
  st.add("bytes discarded", l.bytes_discarded);
  st.add("bytes sent", c.bytes_sent);
  st.add("write overflows", tx_overflows_.load());
  st.add("device rx errors", s.device_rx_errors);
  st.add("round trip p50 (ms)", ms(d.rtt.p50));
  st.add("round trip p99 (ms)", ms(d.rtt.p99));
  st.add("round trip max (ms)", ms(d.rtt.max));
  st.add("line time p50 (ms)", ms(d.line.p50));
  st.add("line time p99 (ms)", ms(d.line.p99));
  LatencyWindow::Summary loop;
  {
    std::lock_guard<std::mutex> lock(mailbox_mutex_);
    loop = controller_loop_.summary();
  }
  st.add("controller loop p50 (ms)", ms(loop.p50));
  st.add("controller loop p99 (ms)", ms(loop.p99));
}

}  // namespace walker_driver

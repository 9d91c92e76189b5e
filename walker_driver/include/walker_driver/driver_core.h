// The host side of the walker's servo link without ROS: the safety state machine (its states,
// events and transitions: driver_state.h), the torque path (validation, limit, rate limit,
// timeout, conversion to motor current), the joint conversion (counts to radians with the gear,
// the encoder resolutions and the calibration, velocities by a filtered difference), the
// plausibility of every State frame before the torque path (an encoder count jump, an angle or a
// rate the joint cannot have: walker_control/joint_plausibility.h with the URDF's limits; a motor
// current beyond the amplifier's range: a fault, torque zero in that same sample),
// Enable/Disable with re-sending, heartbeats, and the link statistics (decoder counters, late
// frames, round-trip latency from last_command_seq). The diagnostics' texts and levels are pure
// functions of a DriverSnapshot (driver_diagnostics.h).
//
// DriverCore owns the protocol Encoder and Decoder: it takes the bytes read from the port and
// returns the bytes to write, so the ROS node (walker_driver_node) only moves bytes and maps
// messages, and every behaviour is unit-tested here with a fake clock
// (test/test_driver_core.cpp). Time is a double in seconds on any monotonic clock. Not
// thread-safe: one thread (the node's I/O thread) calls everything.
//
// protocol.md is the device's side of the contract; docs/conventions.md fixes the joint names
// and signs.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include <walker_control/joint_plausibility.h>

#include "walker_driver/driver_state.h"
#include "walker_driver/latency_window.h"
#include "walker_driver/protocol.h"
#include "walker_driver/units.h"

namespace walker_driver {

// ---- Named limits and timing (SI units; the node's parameters default to these).
// A torque command is applied at the device for at most this long after the driver received
// it (the ur_client_library robot_receive_timeout idea, 20 ms).
constexpr double kDefaultCommandTimeoutS = 0.020;
// The driver sends the zero this long before the command timeout ends, so that the device (one
// state period to sample it, plus the write and the line) is at zero by the deadline.
constexpr double kCommandLinkMarginS = 0.002;
// No valid State frame for this long: the device is lost (disconnected), torque zero.
constexpr double kDefaultDeviceTimeoutS = 0.020;
// The device needs a frame at least every 10 ms (protocol.md 6.1); the driver sends one at least
// this often when it has nothing else to send.
constexpr double kDefaultHeartbeatPeriodS = 0.005;
constexpr double kMaxHeartbeatPeriodS = 0.010;
// Enable/Disable are re-sent when no Ack came within this (protocol.md 7).
constexpr double kDefaultAckTimeoutS = 0.050;
constexpr int kDefaultRequestAttempts = 10;  // Enable gives up after this many sends
// The torque limit: commands are saturated here. The default is the device's current limit
// (3000 mA) times the torque constant and the gear: 3 A * 0.30 N m/A * 10 = 9 N m at the hip.
constexpr double kDefaultMaxTorqueNm = 9.0;
// The torque rate limit (the libfranka rate-limiting idea): at most this change per second of
// the command sent to the device. 500 N m/s = 0.5 N m per 1 ms state period.
constexpr double kDefaultMaxTorqueRateNmPerS = 500.0;
// The rate limit is applied over at most one state period, so that after a pause a command
// still ramps instead of jumping.
constexpr double kRateLimitMaxIntervalS = 0.001;
// A command beyond this magnitude is not a torque the robot could want (a corrupted or unit-
// confused message): it is replaced by zero and counted, like a NaN.
constexpr double kDefaultRejectTorqueNm = 50.0;
// Cut-off of the first-order filter on the velocity difference quotient.
constexpr double kDefaultVelocityCutoffHz = 50.0;
// A measured or applied motor current beyond this is no current the amplifier gives (its peak is
// 3000 mA; + 10 % for the measurement's noise and overshoot): a fault.
constexpr int kDefaultMaxMotorCurrentMa = 3300;
// A State frame that arrives more than this many nominal periods after the previous one is
// counted as late.
constexpr double kLateFrameFactor = 2.0;

// Joint order in arrays: hip, inner_knee, outer_knee (docs/conventions.md).
enum JointIndex : int { kHip = 0, kInnerKnee = 1, kOuterKnee = 2, kJointCount = 3 };
static_assert(kJointCount == walker_control::kWalkerJointCount, "the same joints, in order");
const char* jointName(int joint);

// The calibration: the counts read in the calibration pose and that pose's joint angles.
// joint angle = sign * (counts - counts_at_pose) * rad_per_count + pose_rad.
struct JointCalibration {
  std::array<std::int32_t, kJointCount> counts_at_pose{{0, 0, 0}};
  // The pose: hip 0 (thighs together) and the knees on their stoppers (-phi_off, the URDF's
  // lower limits): "legs straight", as they are when the robot hangs or stands locked.
  std::array<double, kJointCount> pose_rad{{0.0, 0.0, 0.0}};
};

struct DriverConfig {
  protocol::DeviceUnits units;                    // counts/rev, gear, torque constant
  std::array<int, kJointCount> signs{{1, 1, 1}};  // +1, or -1 when an encoder counts backward
  int current_sign = 1;  // +1, or -1 when a positive current gives a negative hip torque
  JointCalibration calibration;
  double max_torque_nm = kDefaultMaxTorqueNm;
  double max_torque_rate_nm_per_s = kDefaultMaxTorqueRateNmPerS;
  double reject_torque_nm = kDefaultRejectTorqueNm;
  double command_timeout_s = kDefaultCommandTimeoutS;
  double device_timeout_s = kDefaultDeviceTimeoutS;
  double heartbeat_period_s = kDefaultHeartbeatPeriodS;
  double ack_timeout_s = kDefaultAckTimeoutS;
  int request_attempts = kDefaultRequestAttempts;
  double velocity_cutoff_hz = kDefaultVelocityCutoffHz;
  // Send Enable by itself when the device is disabled, no e-stop is latched and a controller is
  // there (a fresh command): once, and again whenever the device went off by itself (a device
  // timeout, a reconnection, its watchdog, a reboot), never against the operator's disable or
  // e-stop (until the next enable), never after the device's e-stop (its circuit opened: after
  // its release only an explicit enable brings torque back). It also clears a command_timeout
  // fault (the device's watchdog: a link hiccup whose cause is gone), never another fault.
  bool auto_enable = false;
  // Every State frame is judged before the torque path: a count change beyond what a joint can
  // move between two frames, an angle outside the URDF's range + margin, a rate beyond the URDF's
  // velocity limit x factor (this check's limits and margins; the default has no limits: then
  // only the currents are judged), a measured or applied current beyond max_motor_current_ma.
  // Any of them latches a fault (Arming::kFaultLatched): torque zero at once, Disable sent,
  // until an ~enable with plausible readings.
  walker_control::JointPlausibility plausibility;
  int max_motor_current_ma = kDefaultMaxMotorCurrentMa;  // [1, 32767]

  // Empty when valid, else one line naming the first bad field and its allowed range.
  std::string validate() const;
};

// One State frame, in joint units.
struct JointSample {
  double host_time_s = 0.0;          // arrival at the host
  std::uint32_t device_time_us = 0;  // the device's sampling instant
  std::array<double, kJointCount> position_rad{};
  std::array<double, kJointCount> velocity_radps{};  // filtered difference
  double hip_effort_nm = 0.0;                        // from the measured motor current
  double applied_torque_nm = 0.0;                    // from the current the device applies now
};

// What made a State frame implausible: the first finding in the order count jumps, angles, rates
// (each hip, inner_knee, outer_knee), then the measured and the applied current.
enum class ReadingFault : std::uint8_t { kNone, kCountJump, kAngle, kRate, kCurrent };

struct ReadingFinding {
  ReadingFault kind = ReadingFault::kNone;
  walker_control::PlausibilityFinding joint;  // kCountJump (its kStep), kAngle, kRate
  std::int32_t count_change = 0;              // kCountJump: counts between the two frames
  const char* current_name = "";              // kCurrent: "measured" or "applied"
  std::int32_t current_ma = 0;
  std::int32_t max_current_ma = 0;
  bool found() const { return kind != ReadingFault::kNone; }
};

// One line naming the joint (or the current), the value and the bound: "hip encoder jumped
// -2147483648 counts: hip moved -134947 rad in 1 ms, beyond +-0.115 rad (...)"; "" for none.
std::string describeReading(const ReadingFinding& finding);

struct DriverCounters {
  std::uint64_t state_frames = 0;
  std::uint64_t acks = 0;
  std::uint64_t connections = 0;      // port opened
  std::uint64_t device_timeouts = 0;  // the device went silent while connected
  std::uint64_t late_state_frames = 0;
  std::uint64_t commands = 0;               // HipTorque commands received
  std::uint64_t commands_nan = 0;           // NaN or infinite: replaced by zero
  std::uint64_t commands_out_of_range = 0;  // |torque| > reject_torque: replaced by zero
  std::uint64_t commands_bad_stamp = 0;     // stamp out of its window: not applied (dropped)
  std::uint64_t commands_clamped = 0;       // saturated at max_torque
  std::uint64_t commands_rate_limited = 0;  // frames whose torque the rate limit held back
  std::uint64_t command_timeouts = 0;  // episodes: no command for command_timeout while enabled
  std::uint64_t enable_attempts = 0;   // Enable frames sent
  std::uint64_t disable_attempts = 0;  // Disable frames sent
  std::uint64_t enables_rejected = 0;  // Ack result != accepted, or no Ack
  std::uint64_t device_faults = 0;     // episodes: a fault appeared
  // State frames judged implausible, by the first finding's kind (each also latches the fault).
  std::uint64_t implausible_count_jumps = 0;
  std::uint64_t implausible_angles = 0;
  std::uint64_t implausible_rates = 0;
  std::uint64_t implausible_currents = 0;
  std::uint64_t reading_faults = 0;  // episodes: an implausible reading latched the fault
  std::uint64_t torque_frames_sent = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t bytes_sent = 0;
};

// What the diagnostics show; a copy is cheap.
struct DriverSnapshot {
  DriverState state = DriverState::kDisconnected;
  SafetyState safety;              // the host's state (driver_state.h); the fields below follow
  const char* safety_reason = "";  // why `safety` last changed
  bool port_open = false;
  bool device_alive = false;
  bool want_enabled = false;
  bool host_estop = false;
  bool enable_required = false;     // after an e-stop (or ~disable): only an enable restores torque
  bool reading_fault = false;       // an implausible reading latched the fault (Arming)
  bool readings_plausible = true;   // the latest State frame's
  ReadingFinding latched_reading;   // the finding that latched the fault last
  ReadingFinding last_implausible;  // the latest implausible finding
  bool have_command = false;        // a command arrived since the start
  bool command_fresh = false;       // the newest command is younger than the timeout
  bool request_pending = false;
  std::uint16_t device_status = 0;
  std::uint16_t device_faults = 0;
  std::uint16_t device_rx_errors = 0;
  std::int16_t applied_current_ma = 0;
  std::int16_t measured_current_ma = 0;
  std::int16_t sent_current_ma = 0;  // the last TorqueCommand
  double output_torque_nm = 0.0;     // the torque of the last TorqueCommand
  double state_period_s = 0.0;       // nominal, from device_time_us
  double last_state_host_s = 0.0;
  protocol::DecoderStats link;
  DriverCounters counters;
  JointCalibration calibration;
};

enum class RequestOutcome : std::uint8_t { kNone, kPending, kSucceeded, kFailed };
struct RequestStatus {
  RequestOutcome outcome = RequestOutcome::kNone;
  std::string message;
};

class DriverCore {
 public:
  // The config must be valid (DriverConfig::validate()).
  explicit DriverCore(const DriverConfig& config);

  // ---- Link.
  void onPortOpened(double now_s);
  void onPortClosed(double now_s);

  // Bytes read from the port. on_sample(const JointSample&) is called for every State frame
  // accepted, in order.
  template <typename Handler>
  void onBytes(const std::uint8_t* data, std::size_t size, double now_s, Handler&& on_sample) {
    decoder_.feed(data, size, [&](const protocol::Frame& frame) {
      if (handleFrame(frame, now_s)) {
        on_sample(static_cast<const JointSample&>(sample_));
      }
    });
  }

  // ---- Commands (walker_msgs/HipTorque.torque_nm, N m on the inner leg about `hip`).
  void onCommand(double torque_nm, double now_s);
  // A command the node refused for its stamp (out of the window, malformed): counted, never
  // applied, and not a sign of the controller's life: the torque of the last accepted command
  // holds until its command timeout, then zero.
  void onCommandStampRejected();

  // The wire bytes due now (TorqueCommand, Enable/Disable, Heartbeat); call after onBytes,
  // after onCommand and whenever nextWakeup() has come. capacity >= kPollBufferSize.
  static constexpr std::size_t kPollBufferSize = 4 * protocol::kMaxWireFrameSize;
  std::size_t poll(double now_s, std::uint8_t* out, std::size_t capacity);
  // When poll() must run again at the latest (absolute, same clock).
  double nextWakeup(double now_s) const;

  // ---- Operator requests (the node's services). Each returns a request id (> 0) to watch
  // with requestStatus(), or 0 with the reason in *why when refused at once.
  std::uint32_t requestEnable(double now_s, std::string* why);
  std::uint32_t requestDisable(double now_s);
  // Latches the host e-stop: torque zero, Disable sent, Enable refused until resetEstop().
  void estop(double now_s);
  bool resetEstop(std::string* why);
  // Takes the latest counts as the calibration pose. Refused while enabled or without a State.
  bool calibrate(std::string* why);
  RequestStatus requestStatus(std::uint32_t id) const;

  // ---- State.
  DriverState state() const;
  const SafetyState& safetyState() const { return safety_; }
  DriverSnapshot snapshot(double now_s) const;
  const JointSample& lastSample() const { return sample_; }
  bool haveSample() const { return have_sample_; }
  const DriverConfig& config() const { return config_; }
  const DriverCounters& counters() const { return counters_; }
  const protocol::DecoderStats& linkStats() const { return decoder_.stats(); }
  // Round trips host frame -> State showing its seq in last_command_seq, and the same minus
  // last_command_age_us (the time on the line and in the two stacks).
  const LatencyWindow& roundTrip() const { return round_trip_; }
  const LatencyWindow& lineTime() const { return line_time_; }
  // Latest raw counts (hip = motor counts).
  const std::array<std::int32_t, kJointCount>& rawCounts() const { return raw_counts_; }

  // Joint angle of raw counts with the current calibration.
  double jointAngle(int joint, std::int32_t counts) const;
  // The device current for a hip torque (sign and units applied), saturated to int16.
  std::int16_t currentForTorque(double torque_nm) const;
  double torqueForCurrent(std::int32_t current_ma) const;

 private:
  struct Request {
    bool active = false;
    std::uint32_t id = 0;
    protocol::FrameType type = protocol::FrameType::kEnable;
    int attempts = 0;
    double sent_s = 0.0;
    std::array<std::uint16_t, 4> seqs{};  // the sequence numbers of its last sends
  };

  bool handleFrame(const protocol::Frame& frame, double now_s);
  void handleState(const protocol::StateFrame& s, std::uint16_t seq, double now_s);
  // The parts of a State frame: the interval on the device's clock since the previous one (0
  // without one), the safety events of the device's report, the round trip, the joints.
  double trackStatePeriod(const protocol::StateFrame& s, std::uint16_t seq, double now_s);
  void applyDeviceReport(const protocol::StateFrame& s, double now_s);
  void measureRoundTrip(const protocol::StateFrame& s, double now_s);
  void updateJoints(const protocol::StateFrame& s, double dt_s, double now_s);
  // The latest sample and currents against the limits (the counts' change since `previous`,
  // dt_s before, when there was one: with_previous); then the fault on a finding.
  ReadingFinding judgeReadings(bool with_previous,
                               const std::array<std::int32_t, kJointCount>& previous,
                               double dt_s) const;
  void onReadings(const ReadingFinding& finding);
  void handleAck(const protocol::Ack& a);
  // The one place safety_ changes: transition() of the state and the event (safety_reason_
  // keeps the reason of the last change). Returns whether the event was accepted.
  bool apply(SafetyEvent event);
  bool answering() const { return safety_.link == Link::kAnswering; }
  void updateTimeouts(double now_s);
  bool commandFresh(double now_s) const;
  bool autoEnableDue(double now_s) const;
  double targetTorque(double now_s) const;
  void finishRequest(bool success, const std::string& message);
  std::uint32_t startRequest(protocol::FrameType type);
  std::size_t send(const protocol::Payload& payload, double now_s, std::uint8_t* out,
                   std::size_t capacity);
  // poll()'s parts; each returns the bytes it wrote to out.
  std::size_t sendRequestFrame(double now_s, std::uint8_t* out, std::size_t capacity);
  std::size_t sendTorque(double now_s, std::uint8_t* out, std::size_t capacity);
  std::size_t sendZeroOrHeartbeat(double now_s, std::uint8_t* out, std::size_t capacity);
  // The port closed or the device timed out: torque zero, the pending request failed.
  void loseDevice(SafetyEvent event);

  DriverConfig config_;
  protocol::Encoder encoder_;
  protocol::Decoder decoder_{protocol::Direction::kDeviceToHost};

  // The safety state (driver_state.h): the link and the host's intent for the amplifier.
  SafetyState safety_;
  const char* safety_reason_ = "";

  // link
  bool send_delimiter_ = false;
  double last_state_s_ = 0.0;
  double last_tx_s_ = -1e9;
  // auto_enable sends Enable once per episode: re-armed when the device answers again and when
  // the amplifier went off by itself.
  bool auto_enable_done_ = false;

  // device's latest report
  std::uint16_t device_status_ = 0;
  std::uint16_t device_faults_ = 0;
  std::uint16_t device_rx_errors_ = 0;
  std::int16_t applied_ma_ = 0;
  std::int16_t measured_ma_ = 0;
  std::uint32_t last_device_time_us_ = 0;
  std::uint16_t last_state_seq_ = 0;
  double state_period_s_ = 0.0;
  bool have_sample_ = false;
  JointSample sample_;
  std::array<std::int32_t, kJointCount> raw_counts_{{0, 0, 0}};
  bool readings_plausible_ = true;  // the latest State frame's
  ReadingFinding latched_reading_;
  ReadingFinding last_implausible_;
  bool have_last_cmd_seq_ = false;
  std::uint16_t last_seen_cmd_seq_ = 0;

  // requests
  Request request_;
  std::uint32_t next_request_id_ = 0;
  std::array<std::pair<std::uint32_t, RequestStatus>, 8> history_{};  // the latest requests

  // torque path
  bool have_command_ = false;
  double command_nm_ = 0.0;
  double command_time_s_ = -1e9;
  bool command_dirty_ = false;   // arrived since the last TorqueCommand sent
  bool command_expired_ = true;  // a timeout episode is running (counted once)
  bool safety_zero_ = false;     // the newest command was NaN or out of range: zero, not ramped
  double output_nm_ = 0.0;       // the rate limiter's state: the torque last sent
  double output_time_s_ = 0.0;
  std::int16_t sent_ma_ = 0;

  // round trip: send time per sequence number
  struct Sent {
    std::uint16_t seq = 0;
    double time_s = -1.0;
  };
  std::array<Sent, 256> sent_{};
  LatencyWindow round_trip_;
  LatencyWindow line_time_;

  DriverCounters counters_;
};

}  // namespace walker_driver

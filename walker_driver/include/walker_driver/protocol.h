// The walker serial link protocol (ROS-free). The authoritative description, with byte tables,
// is walker_driver/doc/protocol.md; this header implements it.
//
// A frame on the wire is COBS(raw) followed by one 0x00 delimiter, where
//   raw = version (u8) | type (u8) | sequence (u16 LE) | payload (fixed size per type)
//         | CRC-16/CCITT-FALSE of everything before it (u16 LE).
// All multi-byte fields are little-endian. Nothing here allocates: the encoder writes into a
// caller buffer and the decoder works in fixed buffers sized by kMaxEncodedFrameSize.
#pragma once

#include <cstddef>
#include <cstdint>
#include <variant>

#include "walker_driver/cobs.h"
#include "walker_driver/crc16.h"

namespace walker_driver::protocol {

constexpr std::uint8_t kProtocolVersion = 1;
constexpr std::uint8_t kDelimiter = 0x00;

constexpr std::size_t kHeaderSize = 4;  // version, type, sequence
constexpr std::size_t kCrcSize = 2;
constexpr std::size_t kMinRawFrameSize = kHeaderSize + kCrcSize;  // an empty payload
// Bounds of every frame, present and future, of this protocol version.
constexpr std::size_t kMaxPayloadSize = 56;
constexpr std::size_t kMaxRawFrameSize = kHeaderSize + kMaxPayloadSize + kCrcSize;  // 62
constexpr std::size_t kMaxEncodedFrameSize = cobsMaxEncodedSize(kMaxRawFrameSize);  // 63
constexpr std::size_t kMaxWireFrameSize = kMaxEncodedFrameSize + 1;                 // 64

// Sequence numbers (see protocol.md, "Sequence numbers").
constexpr std::uint16_t kSequenceWindow = 1024;    // forward jumps up to this are gaps
constexpr std::uint32_t kResyncAfterDiscards = 4;  // consecutive late frames that force a resync

// Device-side watchdog and default timing (documented contract; enforced by the firmware).
constexpr std::uint32_t kDeviceWatchdogTimeoutUs = 20000;
constexpr std::uint32_t kDefaultStateRateHz = 1000;
constexpr std::uint32_t kDefaultBaudRate = 921600;

enum class FrameType : std::uint8_t {
  // host -> device
  kTorqueCommand = 0x01,
  kEnable = 0x02,
  kDisable = 0x03,
  kHeartbeat = 0x04,
  // device -> host
  kState = 0x81,
  kAck = 0x82,
};

enum class Direction : std::uint8_t { kHostToDevice, kDeviceToHost };

// StateFrame::status bits.
namespace status {
constexpr std::uint16_t kEnabled = 1u << 0;         // amplifier enabled, commands applied
constexpr std::uint16_t kEstop = 1u << 1;           // hardware e-stop circuit open
constexpr std::uint16_t kFault = 1u << 2;           // at least one fault bit latched
constexpr std::uint16_t kCommandValid = 1u << 3;    // a host frame was received since boot
constexpr std::uint16_t kCurrentLimited = 1u << 4;  // applied current clamped by the device
constexpr std::uint16_t kDefinedMask = 0x001F;
}  // namespace status

// StateFrame::faults bits (latched until an accepted Enable).
namespace fault {
constexpr std::uint16_t kOvercurrent = 1u << 0;
constexpr std::uint16_t kMotorEncoder = 1u << 1;
constexpr std::uint16_t kInnerKneeEncoder = 1u << 2;
constexpr std::uint16_t kOuterKneeEncoder = 1u << 3;
constexpr std::uint16_t kCommandTimeout = 1u << 4;  // device watchdog expired while enabled
constexpr std::uint16_t kAmplifierAlarm = 1u << 5;
constexpr std::uint16_t kSupplyVoltage = 1u << 6;
constexpr std::uint16_t kOverTemperature = 1u << 7;
constexpr std::uint16_t kDefinedMask = 0x00FF;
}  // namespace fault

// Ack::result values.
enum class AckResult : std::uint8_t {
  kAccepted = 0,
  kRejectedFault = 1,  // Enable refused: a fault cause is still present
  kRejectedEstop = 2,  // Enable refused: the e-stop circuit is open
};

// device -> host, at the state rate. 30 bytes of payload.
struct StateFrame {
  std::uint32_t device_time_us = 0;       // free-running device clock, wraps at 2^32
  std::int32_t motor_counts = 0;          // motor encoder, x4 quadrature counts since power-up
  std::int32_t inner_knee_counts = 0;     // inner knee encoder (4000 counts/rev)
  std::int32_t outer_knee_counts = 0;     // outer knee encoder (4000 counts/rev)
  std::int16_t motor_current_ma = 0;      // measured motor current
  std::int16_t applied_current_ma = 0;    // current command being applied (0 unless enabled)
  std::uint16_t status = 0;               // status:: bits
  std::uint16_t faults = 0;               // fault:: bits
  std::uint16_t last_command_seq = 0;     // sequence of the last host frame accepted by the device
  std::uint16_t last_command_age_us = 0;  // time from its reception to this sample (saturates)
  std::uint16_t rx_error_count = 0;       // host frames the device rejected, wraps at 2^16

  bool operator==(const StateFrame& o) const;
  bool operator!=(const StateFrame& o) const { return !(*this == o); }
};

// device -> host, answers each Enable and Disable. 4 bytes of payload.
struct Ack {
  std::uint16_t acked_seq = 0;  // sequence of the Enable/Disable frame answered
  std::uint8_t acked_type = 0;  // its FrameType
  std::uint8_t result = 0;      // AckResult

  bool operator==(const Ack& o) const {
    return acked_seq == o.acked_seq && acked_type == o.acked_type && result == o.result;
  }
  bool operator!=(const Ack& o) const { return !(*this == o); }
};

// host -> device. 2 bytes of payload.
struct TorqueCommand {
  std::int16_t current_ma = 0;  // motor current command; + gives + torque on `hip`

  bool operator==(const TorqueCommand& o) const { return current_ma == o.current_ma; }
  bool operator!=(const TorqueCommand& o) const { return !(*this == o); }
};

// host -> device, empty payloads.
struct Enable {
  bool operator==(const Enable&) const { return true; }
  bool operator!=(const Enable&) const { return false; }
};
struct Disable {
  bool operator==(const Disable&) const { return true; }
  bool operator!=(const Disable&) const { return false; }
};
struct Heartbeat {
  bool operator==(const Heartbeat&) const { return true; }
  bool operator!=(const Heartbeat&) const { return false; }
};

using Payload = std::variant<StateFrame, Ack, TorqueCommand, Enable, Disable, Heartbeat>;

struct Frame {
  std::uint16_t seq = 0;
  Payload payload;

  FrameType type() const;
  bool operator==(const Frame& o) const { return seq == o.seq && payload == o.payload; }
  bool operator!=(const Frame& o) const { return !(*this == o); }
};

// Payload sizes of the defined types (the frame's payload must be exactly this long).
constexpr std::size_t kStatePayloadSize = 30;
constexpr std::size_t kAckPayloadSize = 4;
constexpr std::size_t kTorqueCommandPayloadSize = 2;
constexpr std::size_t kEmptyPayloadSize = 0;

constexpr std::size_t kStateWireSize =
    cobsMaxEncodedSize(kHeaderSize + kStatePayloadSize + kCrcSize) + 1;  // 38 at most

FrameType typeOf(const Payload& payload);
// Whether `type` is a defined frame type; if so, its direction and payload size.
bool isKnownType(std::uint8_t type);
Direction directionOf(FrameType type);
std::size_t payloadSize(FrameType type);
const char* typeName(FrameType type);

// Writes the raw (unstuffed) frame incl. CRC into `out`. Returns its size, or 0 if
// `capacity` is too small.
std::size_t serializeRawFrame(const Payload& payload, std::uint16_t seq, std::uint8_t* out,
                              std::size_t capacity);

// Writes the complete wire frame, COBS(raw) + 0x00, into `out`. Returns its size, or 0 if
// `capacity` is too small (kMaxWireFrameSize always suffices).
std::size_t encodeFrame(const Payload& payload, std::uint16_t seq, std::uint8_t* out,
                        std::size_t capacity);

// Result of one byte pushed into the decoder, or of parsing one raw frame.
enum class DecodeStatus : std::uint8_t {
  kNeedMore,     // no complete frame yet (also: an empty frame, i.e. a repeated delimiter)
  kFrame,        // a frame was accepted
  kCobsError,    // a COBS code byte pointed past the end of the frame
  kTruncated,    // fewer bytes than a header and a CRC
  kCrcError,     // CRC mismatch
  kBadVersion,   // CRC ok, version byte is not kProtocolVersion
  kUnknownType,  // CRC ok, type undefined or not of the receiving direction
  kBadLength,    // CRC ok, payload length wrong for its type
  kOversized,    // more than kMaxEncodedFrameSize bytes without a delimiter
  kOutOfOrder,   // a duplicate or late frame (sequence), discarded
};
const char* statusName(DecodeStatus status);

// Checks and parses one raw (COBS-decoded) frame: size, CRC, version, type, direction, length.
// No sequence check. On kFrame, `out` holds the frame.
DecodeStatus parseRawFrame(const std::uint8_t* raw, std::size_t size, Direction rx_direction,
                           Frame* out);

// Stamps sequence numbers: each sender has one counter for all the frames it sends.
class Encoder {
 public:
  explicit Encoder(std::uint16_t first_seq = 0) : next_seq_(first_seq) {}

  // Encodes `payload` with the next sequence number; returns the wire size (0: buffer too small,
  // and the sequence number is not used up).
  std::size_t encode(const Payload& payload, std::uint8_t* out, std::size_t capacity);

  std::uint16_t nextSequence() const { return next_seq_; }
  void setNextSequence(std::uint16_t seq) { next_seq_ = seq; }

 private:
  std::uint16_t next_seq_;
};

struct DecoderStats {
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_discarded = 0;  // bytes of rejected frames and of oversized input
  std::uint64_t frames_ok = 0;        // accepted frames
  std::uint64_t cobs_errors = 0;
  std::uint64_t truncated = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t bad_version = 0;
  std::uint64_t unknown_type = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t oversized = 0;
  std::uint64_t out_of_order = 0;      // duplicates and late frames, discarded
  std::uint64_t sequence_gaps = 0;     // accepted frames that followed a gap
  std::uint64_t dropped_frames = 0;    // sum of the gaps: frames the sender sent that never came
  std::uint64_t sequence_resyncs = 0;  // the sequence was re-anchored (sender restart, long outage)

  // Frames rejected for any reason (each delimited frame counts once, in exactly one counter).
  std::uint64_t rejected() const {
    return cobs_errors + truncated + crc_errors + bad_version + unknown_type + bad_length +
           oversized + out_of_order;
  }
};

// Streaming decoder for one receiving end. Takes arbitrary byte chunks; a frame ends at each
// 0x00. Fixed buffers only: no allocation, no exceptions.
class Decoder {
 public:
  explicit Decoder(Direction rx_direction) : rx_direction_(rx_direction) {}

  // Pushes one byte. On DecodeStatus::kFrame, `*out` holds the accepted frame.
  DecodeStatus push(std::uint8_t byte, Frame* out);

  // Pushes a chunk; calls on_frame(const Frame&) for each accepted frame. Returns the number of
  // frames accepted. Same result as pushing the bytes one by one, but faster.
  template <typename Handler>
  std::size_t feed(const std::uint8_t* data, std::size_t size, Handler&& on_frame) {
    std::size_t frames = 0;
    std::size_t pos = 0;
    while (pos < size) {
      bool got_frame = false;
      pos += consume(data + pos, size - pos, &scratch_, &got_frame);
      if (got_frame) {
        on_frame(static_cast<const Frame&>(scratch_));
        ++frames;
      }
    }
    return frames;
  }

  // Consumes bytes up to and including the delimiter of the next accepted frame (then sets
  // *got_frame and fills *out), or all of them. Returns the number of bytes consumed.
  std::size_t consume(const std::uint8_t* data, std::size_t size, Frame* out, bool* got_frame);

  const DecoderStats& stats() const { return stats_; }
  void resetStats() { stats_ = DecoderStats{}; }
  // Forget the sequence history (e.g. after reopening the port): the next frame anchors it.
  void resetSequence();
  // Drop a partial frame, forget the sequence; the stats are kept.
  void reset();

  bool hasSequence() const { return have_seq_; }
  std::uint16_t lastSequence() const { return last_seq_; }
  // The COBS bytes (without delimiter) of the frame just accepted; valid until the next push.
  const std::uint8_t* lastEncoded() const { return encoded_; }
  std::size_t lastEncodedSize() const { return last_encoded_size_; }

 private:
  DecodeStatus finishFrame(Frame* out);
  bool acceptSequence(std::uint16_t seq);

  Direction rx_direction_;
  std::uint8_t encoded_[kMaxEncodedFrameSize] = {};
  std::uint8_t raw_[kMaxRawFrameSize] = {};
  std::size_t size_ = 0;
  std::size_t last_encoded_size_ = 0;
  bool discarding_ = false;
  bool have_seq_ = false;
  std::uint16_t last_seq_ = 0;
  std::uint32_t consecutive_discards_ = 0;
  DecoderStats stats_;
  Frame scratch_;
};

}  // namespace walker_driver::protocol

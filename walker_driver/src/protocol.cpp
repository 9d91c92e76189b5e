#include "walker_driver/protocol.h"

#include <type_traits>

namespace walker_driver::protocol {
namespace {

// Little-endian field writers and readers (explicit shifts: independent of the host's order).
class Writer {
 public:
  explicit Writer(std::uint8_t* p) : p_(p) {}
  void u8(std::uint8_t v) { *p_++ = v; }
  void u16(std::uint16_t v) {
    *p_++ = static_cast<std::uint8_t>(v);
    *p_++ = static_cast<std::uint8_t>(v >> 8);
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) {
      *p_++ = static_cast<std::uint8_t>(v >> (8 * i));
    }
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }

 private:
  std::uint8_t* p_;
};

class Reader {
 public:
  explicit Reader(const std::uint8_t* p) : p_(p) {}
  std::uint8_t u8() { return *p_++; }
  std::uint16_t u16() {
    const std::uint16_t v = static_cast<std::uint16_t>(p_[0] | (p_[1] << 8));
    p_ += 2;
    return v;
  }
  std::uint32_t u32() {
    const std::uint32_t v =
        static_cast<std::uint32_t>(p_[0]) | (static_cast<std::uint32_t>(p_[1]) << 8) |
        (static_cast<std::uint32_t>(p_[2]) << 16) | (static_cast<std::uint32_t>(p_[3]) << 24);
    p_ += 4;
    return v;
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }

 private:
  const std::uint8_t* p_;
};

void writePayload(const StateFrame& s, Writer& w) {
  w.u32(s.device_time_us);
  w.i32(s.motor_counts);
  w.i32(s.inner_knee_counts);
  w.i32(s.outer_knee_counts);
  w.i16(s.motor_current_ma);
  w.i16(s.applied_current_ma);
  w.u16(s.status);
  w.u16(s.faults);
  w.u16(s.last_command_seq);
  w.u16(s.last_command_age_us);
  w.u16(s.rx_error_count);
}
void writePayload(const Ack& a, Writer& w) {
  w.u16(a.acked_seq);
  w.u8(a.acked_type);
  w.u8(a.result);
}
void writePayload(const TorqueCommand& c, Writer& w) { w.i16(c.current_ma); }
void writePayload(const Enable&, Writer&) {}
void writePayload(const Disable&, Writer&) {}
void writePayload(const Heartbeat&, Writer&) {}

StateFrame readState(Reader& r) {
  StateFrame s;
  s.device_time_us = r.u32();
  s.motor_counts = r.i32();
  s.inner_knee_counts = r.i32();
  s.outer_knee_counts = r.i32();
  s.motor_current_ma = r.i16();
  s.applied_current_ma = r.i16();
  s.status = r.u16();
  s.faults = r.u16();
  s.last_command_seq = r.u16();
  s.last_command_age_us = r.u16();
  s.rx_error_count = r.u16();
  return s;
}

Ack readAck(Reader& r) {
  Ack a;
  a.acked_seq = r.u16();
  a.acked_type = r.u8();
  a.result = r.u8();
  return a;
}

}  // namespace

bool StateFrame::operator==(const StateFrame& o) const {
  return device_time_us == o.device_time_us && motor_counts == o.motor_counts &&
         inner_knee_counts == o.inner_knee_counts && outer_knee_counts == o.outer_knee_counts &&
         motor_current_ma == o.motor_current_ma && applied_current_ma == o.applied_current_ma &&
         status == o.status && faults == o.faults && last_command_seq == o.last_command_seq &&
         last_command_age_us == o.last_command_age_us && rx_error_count == o.rx_error_count;
}

FrameType Frame::type() const { return typeOf(payload); }

FrameType typeOf(const Payload& payload) {
  return std::visit(
      [](const auto& p) -> FrameType {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, StateFrame>) {
          return FrameType::kState;
        } else if constexpr (std::is_same_v<T, Ack>) {
          return FrameType::kAck;
        } else if constexpr (std::is_same_v<T, TorqueCommand>) {
          return FrameType::kTorqueCommand;
        } else if constexpr (std::is_same_v<T, Enable>) {
          return FrameType::kEnable;
        } else if constexpr (std::is_same_v<T, Disable>) {
          return FrameType::kDisable;
        } else {
          static_assert(std::is_same_v<T, Heartbeat>);
          return FrameType::kHeartbeat;
        }
      },
      payload);
}

bool isKnownType(std::uint8_t type) {
  switch (static_cast<FrameType>(type)) {
    case FrameType::kTorqueCommand:
    case FrameType::kEnable:
    case FrameType::kDisable:
    case FrameType::kHeartbeat:
    case FrameType::kState:
    case FrameType::kAck:
      return true;
  }
  return false;
}

Direction directionOf(FrameType type) {
  return (static_cast<std::uint8_t>(type) & 0x80u) ? Direction::kDeviceToHost
                                                   : Direction::kHostToDevice;
}

std::size_t payloadSize(FrameType type) {
  switch (type) {
    case FrameType::kState:
      return kStatePayloadSize;
    case FrameType::kAck:
      return kAckPayloadSize;
    case FrameType::kTorqueCommand:
      return kTorqueCommandPayloadSize;
    case FrameType::kEnable:
    case FrameType::kDisable:
    case FrameType::kHeartbeat:
      return kEmptyPayloadSize;
  }
  return 0;
}

const char* typeName(FrameType type) {
  switch (type) {
    case FrameType::kState:
      return "State";
    case FrameType::kAck:
      return "Ack";
    case FrameType::kTorqueCommand:
      return "TorqueCommand";
    case FrameType::kEnable:
      return "Enable";
    case FrameType::kDisable:
      return "Disable";
    case FrameType::kHeartbeat:
      return "Heartbeat";
  }
  return "unknown";
}

const char* statusName(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kNeedMore:
      return "need more";
    case DecodeStatus::kFrame:
      return "frame";
    case DecodeStatus::kCobsError:
      return "COBS error";
    case DecodeStatus::kTruncated:
      return "truncated";
    case DecodeStatus::kCrcError:
      return "CRC error";
    case DecodeStatus::kBadVersion:
      return "bad version";
    case DecodeStatus::kUnknownType:
      return "unknown type";
    case DecodeStatus::kBadLength:
      return "bad length";
    case DecodeStatus::kOversized:
      return "oversized";
    case DecodeStatus::kOutOfOrder:
      return "out of order";
  }
  return "?";
}

std::size_t serializeRawFrame(const Payload& payload, std::uint16_t seq, std::uint8_t* out,
                              std::size_t capacity) {
  const FrameType type = typeOf(payload);
  const std::size_t size = kHeaderSize + payloadSize(type) + kCrcSize;
  if (capacity < size) {
    return 0;
  }
  Writer w(out);
  w.u8(kProtocolVersion);
  w.u8(static_cast<std::uint8_t>(type));
  w.u16(seq);
  std::visit([&w](const auto& p) { writePayload(p, w); }, payload);
  w.u16(crc16(out, size - kCrcSize));
  return size;
}

std::size_t encodeFrame(const Payload& payload, std::uint16_t seq, std::uint8_t* out,
                        std::size_t capacity) {
  std::uint8_t raw[kMaxRawFrameSize];
  const std::size_t raw_size = serializeRawFrame(payload, seq, raw, sizeof(raw));
  if (raw_size == 0 || capacity < 1) {
    return 0;
  }
  const std::size_t encoded = cobsEncode(raw, raw_size, out, capacity - 1);
  if (encoded == 0) {
    return 0;
  }
  out[encoded] = kDelimiter;
  return encoded + 1;
}

DecodeStatus parseRawFrame(const std::uint8_t* raw, std::size_t size, Direction rx_direction,
                           Frame* out) {
  if (size < kMinRawFrameSize) {
    return DecodeStatus::kTruncated;
  }
  const std::size_t body = size - kCrcSize;
  const std::uint16_t received_crc = static_cast<std::uint16_t>(raw[body] | (raw[body + 1] << 8));
  if (crc16(raw, body) != received_crc) {
    return DecodeStatus::kCrcError;
  }
  if (raw[0] != kProtocolVersion) {
    return DecodeStatus::kBadVersion;
  }
  if (!isKnownType(raw[1])) {
    return DecodeStatus::kUnknownType;
  }
  const FrameType type = static_cast<FrameType>(raw[1]);
  if (directionOf(type) != rx_direction) {
    return DecodeStatus::kUnknownType;
  }
  if (body - kHeaderSize != payloadSize(type)) {
    return DecodeStatus::kBadLength;
  }
  Reader r(raw + 2);
  out->seq = r.u16();
  switch (type) {
    case FrameType::kState:
      out->payload = readState(r);
      break;
    case FrameType::kAck:
      out->payload = readAck(r);
      break;
    case FrameType::kTorqueCommand:
      out->payload = TorqueCommand{r.i16()};
      break;
    case FrameType::kEnable:
      out->payload = Enable{};
      break;
    case FrameType::kDisable:
      out->payload = Disable{};
      break;
    case FrameType::kHeartbeat:
      out->payload = Heartbeat{};
      break;
  }
  return DecodeStatus::kFrame;
}

std::size_t Encoder::encode(const Payload& payload, std::uint8_t* out, std::size_t capacity) {
  const std::size_t n = encodeFrame(payload, next_seq_, out, capacity);
  if (n != 0) {
    ++next_seq_;
  }
  return n;
}

}  // namespace walker_driver::protocol

// libFuzzer target for walker_driver::protocol::Decoder.
//
// Input: one mode byte, then the rest.
//   mode bit 0 = 0: the rest is the byte stream as received.
//   mode bit 0 = 1: the rest describes frames that get a correct CRC and COBS before decoding,
//                   so the checks behind the CRC (version, type, length, sequence) are reached:
//                   repeated [ctl, body...], ctl & 0x3F = body length (0..63),
//                   ctl & 0x40: flip one bit after the CRC, ctl & 0x80: omit the delimiter.
//   mode bit 1: the receiving direction (0: host, device->host frames; 1: device).
//   mode bits 2..7: seed of the chunking of the second pass.
//
// Invariants checked (a violation aborts, which libFuzzer reports as a crash):
//   1. every accepted frame re-encodes to exactly the bytes it was decoded from;
//   2. every accepted frame has a type of the receiving direction;
//   3. each delimited frame is counted exactly once: frames_ok + rejected() equals the number
//      of non-empty delimited frames plus the oversized ones, computed independently here;
//   4. feeding the same stream in arbitrary chunks gives the same frames and the same stats.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "walker_driver/protocol.h"

using namespace walker_driver::protocol;

namespace {

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz_decoder invariant violated: %s\n", what);
    std::abort();
  }
}

std::vector<std::uint8_t> buildStructured(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> stream;
  std::size_t pos = 0;
  while (pos < size) {
    const std::uint8_t ctl = data[pos++];
    std::size_t len = ctl & 0x3Fu;
    if (len > size - pos) {
      len = size - pos;
    }
    std::uint8_t raw[64 + kCrcSize];
    std::memcpy(raw, data + pos, len);
    pos += len;
    const std::uint16_t crc = crc16(raw, len);
    raw[len] = static_cast<std::uint8_t>(crc);
    raw[len + 1] = static_cast<std::uint8_t>(crc >> 8);
    const std::size_t raw_size = len + kCrcSize;
    if ((ctl & 0x40u) && raw_size > 0) {
      raw[crc % raw_size] ^= static_cast<std::uint8_t>(1u << (crc % 8));
    }
    std::uint8_t enc[cobsMaxEncodedSize(sizeof(raw))];
    const std::size_t n = cobsEncode(raw, raw_size, enc, sizeof(enc));
    stream.insert(stream.end(), enc, enc + n);
    if (!(ctl & 0x80u)) {
      stream.push_back(kDelimiter);
    }
  }
  return stream;
}

// Counts the frames the decoder must account for, without using the decoder.
std::uint64_t expectedFrameCount(const std::vector<std::uint8_t>& stream) {
  std::uint64_t count = 0;
  std::size_t run = 0;
  for (const auto b : stream) {
    if (b != kDelimiter) {
      if (++run == kMaxEncodedFrameSize + 1) {
        ++count;  // oversized: counted when the bound is crossed
      }
    } else {
      if (run > 0 && run <= kMaxEncodedFrameSize) {
        ++count;
      }
      run = 0;
    }
  }
  return count;
}

bool sameStats(const DecoderStats& a, const DecoderStats& b) {
  return a.bytes_received == b.bytes_received && a.bytes_discarded == b.bytes_discarded &&
         a.frames_ok == b.frames_ok && a.cobs_errors == b.cobs_errors &&
         a.truncated == b.truncated && a.crc_errors == b.crc_errors &&
         a.bad_version == b.bad_version && a.unknown_type == b.unknown_type &&
         a.bad_length == b.bad_length && a.oversized == b.oversized &&
         a.out_of_order == b.out_of_order && a.sequence_gaps == b.sequence_gaps &&
         a.dropped_frames == b.dropped_frames && a.sequence_resyncs == b.sequence_resyncs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  const std::uint8_t mode = data[0];
  const std::vector<std::uint8_t> stream = (mode & 1u)
                                               ? buildStructured(data + 1, size - 1)
                                               : std::vector<std::uint8_t>(data + 1, data + size);
  const Direction rx = (mode & 2u) ? Direction::kHostToDevice : Direction::kDeviceToHost;

  // Pass 1: byte by byte, checking each accepted frame.
  Decoder decoder(rx);
  std::vector<Frame> frames;
  Frame frame;
  for (const auto b : stream) {
    if (decoder.push(b, &frame) != DecodeStatus::kFrame) {
      continue;
    }
    check(directionOf(frame.type()) == rx, "accepted a frame of the other direction");
    std::uint8_t again[kMaxWireFrameSize];
    const std::size_t n = encodeFrame(frame.payload, frame.seq, again, sizeof(again));
    check(n == decoder.lastEncodedSize() + 1, "re-encoded size differs");
    check(std::memcmp(again, decoder.lastEncoded(), n - 1) == 0, "re-encoded bytes differ");
    check(again[n - 1] == kDelimiter, "re-encoded frame lacks its delimiter");
    frames.push_back(frame);
  }
  const DecoderStats& st = decoder.stats();
  check(st.bytes_received == stream.size(), "bytes_received");
  check(st.bytes_discarded <= st.bytes_received, "bytes_discarded");
  check(st.frames_ok == frames.size(), "frames_ok");
  check(st.frames_ok + st.rejected() == expectedFrameCount(stream), "frame accounting");
  check(st.dropped_frames >= st.sequence_gaps, "gaps vs dropped");

  // Pass 2: the same stream in pseudo-random chunks through feed().
  Decoder chunked(rx);
  std::size_t k = 0;
  bool same = true;
  std::uint32_t lcg = 0x9E3779B9u ^ (mode >> 2);
  std::size_t pos = 0;
  while (pos < stream.size()) {
    lcg = lcg * 1664525u + 1013904223u;
    std::size_t n = (lcg >> 24) % 97;
    if (n > stream.size() - pos) {
      n = stream.size() - pos;
    }
    chunked.feed(stream.data() + pos, n, [&](const Frame& f) {
      same = same && k < frames.size() && f == frames[k];
      ++k;
    });
    pos += n;
  }
  check(same && k == frames.size(), "chunked feed gave other frames");
  check(sameStats(chunked.stats(), st), "chunked feed gave other stats");
  return 0;
}

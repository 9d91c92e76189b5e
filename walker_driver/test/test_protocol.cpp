#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "example_frames.h"
#include "walker_driver/protocol.h"
#include "walker_driver/units.h"

namespace walker_driver::protocol {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes wire(const Payload& payload, std::uint16_t seq) {
  Bytes out(kMaxWireFrameSize);
  const std::size_t n = encodeFrame(payload, seq, out.data(), out.size());
  EXPECT_GT(n, 0u);
  out.resize(n);
  return out;
}

// A raw body (header + payload) with its CRC appended, stuffed and delimited.
Bytes stuffWithCrc(Bytes body) {
  const std::uint16_t crc = crc16(body.data(), body.size());
  body.push_back(static_cast<std::uint8_t>(crc));
  body.push_back(static_cast<std::uint8_t>(crc >> 8));
  Bytes out(cobsMaxEncodedSize(body.size()) + 1);
  const std::size_t n = cobsEncode(body.data(), body.size(), out.data(), out.size());
  out.resize(n);
  out.push_back(kDelimiter);
  return out;
}

std::vector<Frame> feedAll(Decoder& decoder, const Bytes& bytes) {
  std::vector<Frame> frames;
  decoder.feed(bytes.data(), bytes.size(), [&frames](const Frame& f) { frames.push_back(f); });
  return frames;
}

void append(Bytes& to, const Bytes& from) { to.insert(to.end(), from.begin(), from.end()); }

StateFrame randomState(std::mt19937& rng) {
  StateFrame s;
  s.device_time_us = static_cast<std::uint32_t>(rng());
  s.motor_counts = static_cast<std::int32_t>(rng());
  s.inner_knee_counts = static_cast<std::int32_t>(rng());
  s.outer_knee_counts = static_cast<std::int32_t>(rng() % 3 == 0 ? 0 : rng());
  s.motor_current_ma = static_cast<std::int16_t>(rng());
  s.applied_current_ma = static_cast<std::int16_t>(rng());
  s.status = static_cast<std::uint16_t>(rng());
  s.faults = static_cast<std::uint16_t>(rng() % 2 ? 0 : rng());
  s.last_command_seq = static_cast<std::uint16_t>(rng());
  s.last_command_age_us = static_cast<std::uint16_t>(rng());
  s.rx_error_count = static_cast<std::uint16_t>(rng());
  return s;
}

// One frame of each type, with the direction that receives it.
struct Sample {
  Payload payload;
  Direction rx;
};
std::vector<Sample> samples() {
  return {
      {exampleStateFrame(), Direction::kDeviceToHost},
      {Ack{0x0BCE, static_cast<std::uint8_t>(FrameType::kEnable),
           static_cast<std::uint8_t>(AckResult::kAccepted)},
       Direction::kDeviceToHost},
      {TorqueCommand{-1500}, Direction::kHostToDevice},
      {Enable{}, Direction::kHostToDevice},
      {Disable{}, Direction::kHostToDevice},
      {Heartbeat{}, Direction::kHostToDevice},
  };
}

TEST(Protocol, SizesAndBounds) {
  EXPECT_EQ(kMaxWireFrameSize, 64u);
  EXPECT_LE(kHeaderSize + kStatePayloadSize + kCrcSize, kMaxRawFrameSize);
  for (const auto& s : samples()) {
    const FrameType t = typeOf(s.payload);
    EXPECT_LE(payloadSize(t), kMaxPayloadSize);
    EXPECT_EQ(directionOf(t), s.rx) << typeName(t);
    const Bytes w = wire(s.payload, 1);
    EXPECT_LE(w.size(), kMaxWireFrameSize);
    EXPECT_EQ(w.back(), kDelimiter);
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
      EXPECT_NE(w[i], 0) << "a 0x00 inside a stuffed frame";
    }
  }
  EXPECT_EQ(wire(exampleStateFrame(), 0x1234).size(), kStateWireSize);
}

TEST(Protocol, EncodeRefusesSmallBuffer) {
  std::uint8_t out[kMaxWireFrameSize];
  const std::size_t need = wire(exampleStateFrame(), 7).size();
  EXPECT_EQ(encodeFrame(exampleStateFrame(), 7, out, need - 1), 0u);
  EXPECT_EQ(encodeFrame(exampleStateFrame(), 7, out, need), need);
  Encoder enc(5);
  EXPECT_EQ(enc.encode(exampleStateFrame(), out, need - 1), 0u);
  EXPECT_EQ(enc.nextSequence(), 5) << "a failed encode must not use up a sequence number";
  EXPECT_EQ(enc.encode(exampleStateFrame(), out, sizeof(out)), need);
  EXPECT_EQ(enc.nextSequence(), 6);
}

TEST(Protocol, RoundTripEveryFrameType) {
  for (const auto& s : samples()) {
    Decoder decoder(s.rx);
    const Bytes w = wire(s.payload, 0xBEEF);
    const auto frames = feedAll(decoder, w);
    ASSERT_EQ(frames.size(), 1u) << typeName(typeOf(s.payload));
    EXPECT_EQ(frames[0].seq, 0xBEEF);
    EXPECT_EQ(frames[0].type(), typeOf(s.payload));
    EXPECT_TRUE(frames[0].payload == s.payload) << typeName(typeOf(s.payload));
    EXPECT_EQ(decoder.stats().frames_ok, 1u);
    EXPECT_EQ(decoder.stats().rejected(), 0u);
    EXPECT_EQ(decoder.stats().bytes_discarded, 0u);
    EXPECT_EQ(decoder.lastEncodedSize(), w.size() - 1);
  }
}

TEST(Protocol, RoundTripRandomAndExtremeStates) {
  std::mt19937 rng(1);
  Decoder decoder(Direction::kDeviceToHost);
  Encoder encoder(65530);  // crosses the wrap of the sequence number
  std::vector<StateFrame> sent;
  Bytes stream;
  StateFrame extreme;
  extreme.device_time_us = std::numeric_limits<std::uint32_t>::max();
  extreme.motor_counts = std::numeric_limits<std::int32_t>::min();
  extreme.inner_knee_counts = std::numeric_limits<std::int32_t>::max();
  extreme.outer_knee_counts = -1;
  extreme.motor_current_ma = std::numeric_limits<std::int16_t>::min();
  extreme.applied_current_ma = std::numeric_limits<std::int16_t>::max();
  extreme.status = 0xFFFF;
  extreme.faults = 0xFFFF;
  extreme.last_command_seq = 0xFFFF;
  extreme.last_command_age_us = 0;
  extreme.rx_error_count = 0xFFFF;
  sent.push_back(extreme);
  sent.push_back(StateFrame{});  // all zeros: the worst case for COBS
  for (int i = 0; i < 500; ++i) {
    sent.push_back(randomState(rng));
  }
  for (const auto& s : sent) {
    std::uint8_t buf[kMaxWireFrameSize];
    const std::size_t n = encoder.encode(s, buf, sizeof(buf));
    ASSERT_GT(n, 0u);
    stream.insert(stream.end(), buf, buf + n);
  }
  const auto frames = feedAll(decoder, stream);
  ASSERT_EQ(frames.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(frames[i].seq, static_cast<std::uint16_t>(65530 + i));
    ASSERT_TRUE(std::holds_alternative<StateFrame>(frames[i].payload));
    EXPECT_TRUE(std::get<StateFrame>(frames[i].payload) == sent[i]) << i;
  }
  EXPECT_EQ(decoder.stats().sequence_gaps, 0u);
  EXPECT_EQ(decoder.stats().rejected(), 0u);
}

TEST(Protocol, TorqueCommandExtremes) {
  Decoder decoder(Direction::kHostToDevice);
  Encoder encoder;
  for (const std::int16_t ma : {std::int16_t{0}, std::int16_t{1}, std::int16_t{-1},
                                std::numeric_limits<std::int16_t>::min(),
                                std::numeric_limits<std::int16_t>::max(), std::int16_t{256}}) {
    std::uint8_t buf[kMaxWireFrameSize];
    const std::size_t n = encoder.encode(TorqueCommand{ma}, buf, sizeof(buf));
    std::vector<Frame> frames;
    decoder.feed(buf, n, [&frames](const Frame& f) { frames.push_back(f); });
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(std::get<TorqueCommand>(frames[0].payload).current_ma, ma);
  }
}

TEST(Protocol, WrongDirectionIsUnknownType) {
  Decoder host(Direction::kDeviceToHost);
  EXPECT_TRUE(feedAll(host, wire(TorqueCommand{5}, 1)).empty());
  EXPECT_TRUE(feedAll(host, wire(Heartbeat{}, 2)).empty());
  EXPECT_EQ(host.stats().unknown_type, 2u);
  Decoder device(Direction::kHostToDevice);
  EXPECT_TRUE(feedAll(device, wire(exampleStateFrame(), 1)).empty());
  EXPECT_EQ(device.stats().unknown_type, 1u);
}

TEST(Protocol, ValidCrcButBadHeaderOrLength) {
  Decoder decoder(Direction::kHostToDevice);
  // Version 2.
  EXPECT_TRUE(feedAll(decoder, stuffWithCrc({0x02, 0x04, 0x01, 0x00})).empty());
  EXPECT_EQ(decoder.stats().bad_version, 1u);
  // Undefined type 0x7F.
  EXPECT_TRUE(feedAll(decoder, stuffWithCrc({0x01, 0x7F, 0x02, 0x00})).empty());
  EXPECT_EQ(decoder.stats().unknown_type, 1u);
  // TorqueCommand with 1 and 3 payload bytes; Heartbeat with 1.
  EXPECT_TRUE(feedAll(decoder, stuffWithCrc({0x01, 0x01, 0x03, 0x00, 0x10})).empty());
  EXPECT_TRUE(feedAll(decoder, stuffWithCrc({0x01, 0x01, 0x04, 0x00, 0x10, 0x00, 0x00})).empty());
  EXPECT_TRUE(feedAll(decoder, stuffWithCrc({0x01, 0x04, 0x05, 0x00, 0x00})).empty());
  EXPECT_EQ(decoder.stats().bad_length, 3u);
  // Shorter than a header and a CRC.
  EXPECT_TRUE(feedAll(decoder, stuffWithCrc({0x01, 0x04})).empty());
  EXPECT_TRUE(feedAll(decoder, Bytes{0x02, 0x01, 0x00}).empty());
  EXPECT_EQ(decoder.stats().truncated, 2u);
  // And the manual construction does produce a valid frame when everything is right.
  const auto ok = feedAll(decoder, stuffWithCrc({0x01, 0x01, 0x06, 0x00, 0x10, 0x00}));
  ASSERT_EQ(ok.size(), 1u);
  EXPECT_EQ(std::get<TorqueCommand>(ok[0].payload).current_ma, 16);
  EXPECT_EQ(decoder.stats().frames_ok, 1u);
  EXPECT_EQ(decoder.stats().rejected(), 7u);
}

// Every single-bit flip of every byte of a frame (delimiter excluded) is rejected, and the
// valid frame that follows is still decoded.
TEST(Corruption, EverySingleBitFlipIsRejected) {
  std::mt19937 rng(3);
  std::vector<Sample> cases = samples();
  for (int i = 0; i < 50; ++i) {
    cases.push_back({randomState(rng), Direction::kDeviceToHost});
  }
  std::size_t flips = 0;
  for (const auto& c : cases) {
    const Bytes good = wire(c.payload, 100);
    const Bytes next = wire(c.payload, 101);
    for (std::size_t byte = 0; byte + 1 < good.size(); ++byte) {
      for (int bit = 0; bit < 8; ++bit) {
        Bytes stream = good;
        stream[byte] ^= static_cast<std::uint8_t>(1u << bit);
        append(stream, next);
        Decoder decoder(c.rx);
        const auto frames = feedAll(decoder, stream);
        ASSERT_EQ(frames.size(), 1u)
            << typeName(typeOf(c.payload)) << " byte " << byte << " bit " << bit;
        EXPECT_EQ(frames[0].seq, 101);
        const auto& st = decoder.stats();
        EXPECT_GE(st.crc_errors + st.cobs_errors + st.truncated, 1u);
        EXPECT_EQ(st.frames_ok, 1u);
        ++flips;
      }
    }
  }
  EXPECT_GT(flips, 10000u);
}

// CRC-16/CCITT detects every 2-bit error in frames this short; through COBS too.
TEST(Corruption, EveryDoubleBitFlipOfAStateFrameIsRejected) {
  const Bytes good = wire(exampleStateFrame(), 100);
  const std::size_t bits = (good.size() - 1) * 8;
  Decoder decoder(Direction::kDeviceToHost);
  std::size_t pairs = 0;
  for (std::size_t a = 0; a < bits; ++a) {
    for (std::size_t b = a + 1; b < bits; ++b) {
      Bytes stream = good;
      stream[a / 8] ^= static_cast<std::uint8_t>(1u << (a % 8));
      stream[b / 8] ^= static_cast<std::uint8_t>(1u << (b % 8));
      decoder.reset();
      decoder.feed(stream.data(), stream.size(), [&](const Frame&) {
        ADD_FAILURE() << "accepted with bits " << a << " and " << b << " flipped";
      });
      ++pairs;
    }
  }
  EXPECT_EQ(decoder.stats().frames_ok, 0u);
  EXPECT_EQ(pairs, bits * (bits - 1) / 2);
}

TEST(Corruption, FlippedDelimiterLosesTwoFramesOnly) {
  const Bytes a = wire(exampleStateFrame(), 1);
  Bytes stream = a;
  stream.back() = 0x40;  // the delimiter is corrupted: frames 1 and 2 merge
  append(stream, wire(exampleStateFrame(), 2));
  append(stream, wire(exampleStateFrame(), 3));
  Decoder decoder(Direction::kDeviceToHost);
  const auto frames = feedAll(decoder, stream);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].seq, 3);
  EXPECT_EQ(decoder.stats().oversized + decoder.stats().cobs_errors + decoder.stats().crc_errors,
            1u);
}

TEST(Corruption, TruncatedFramesAreRejectedAndCounted) {
  for (const auto& c : samples()) {
    const Bytes good = wire(c.payload, 10);
    for (std::size_t keep = 1; keep + 1 < good.size(); ++keep) {
      Bytes stream(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(keep));
      stream.push_back(kDelimiter);  // the frame is cut short: the next delimiter comes early
      append(stream, wire(c.payload, 11));
      Decoder decoder(c.rx);
      const auto frames = feedAll(decoder, stream);
      ASSERT_EQ(frames.size(), 1u) << typeName(typeOf(c.payload)) << " keep " << keep;
      EXPECT_EQ(frames[0].seq, 11);
      const auto& st = decoder.stats();
      EXPECT_EQ(st.truncated + st.cobs_errors + st.crc_errors, 1u);
      EXPECT_EQ(st.bytes_discarded, keep);
    }
  }
  // A cut that leaves less than a header and a CRC, with intact COBS, counts as truncated.
  Decoder decoder(Direction::kHostToDevice);
  feedAll(decoder, Bytes{0x03, 0x01, 0x04, 0x00});
  EXPECT_EQ(decoder.stats().truncated, 1u);
}

TEST(Corruption, OversizedInputWithoutDelimiter) {
  Decoder decoder(Direction::kDeviceToHost);
  Bytes junk(5000, 0x55);
  EXPECT_TRUE(feedAll(decoder, junk).empty());
  EXPECT_EQ(decoder.stats().oversized, 1u) << "one oversized frame, however long";
  EXPECT_EQ(decoder.stats().bytes_discarded, junk.size());
  // The next delimiter ends it; the frame after that is fine.
  Bytes rest{kDelimiter};
  append(rest, wire(exampleStateFrame(), 9));
  const auto frames = feedAll(decoder, rest);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(decoder.stats().oversized, 1u);
  EXPECT_EQ(decoder.stats().frames_ok, 1u);
}

TEST(Corruption, OversizedBoundaryIsExact) {
  {
    Decoder decoder(Direction::kDeviceToHost);
    Bytes at_limit(kMaxEncodedFrameSize, 0x55);
    at_limit.push_back(kDelimiter);
    feedAll(decoder, at_limit);
    EXPECT_EQ(decoder.stats().oversized, 0u);
    EXPECT_EQ(decoder.stats().rejected(), 1u);  // a COBS error, but not oversized
  }
  {
    Decoder decoder(Direction::kDeviceToHost);
    Bytes over(kMaxEncodedFrameSize + 1, 0x55);
    over.push_back(kDelimiter);
    feedAll(decoder, over);
    EXPECT_EQ(decoder.stats().oversized, 1u);
    EXPECT_EQ(decoder.stats().rejected(), 1u);
  }
}

TEST(Corruption, GarbageBetweenValidFrames) {
  std::mt19937 rng(11);
  Decoder decoder(Direction::kDeviceToHost);
  Encoder encoder;
  Bytes stream;
  std::vector<StateFrame> sent;
  std::size_t garbage_bytes = 0;
  for (int i = 0; i < 300; ++i) {
    // Garbage of random length and content (zeros included), ended by a delimiter: line noise
    // on an idle line followed by the sender's resynchronising 0x00.
    const std::size_t len = rng() % 120;
    for (std::size_t k = 0; k < len; ++k) {
      const auto b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
      stream.push_back(b);
      garbage_bytes += b != 0;
    }
    stream.push_back(kDelimiter);
    sent.push_back(randomState(rng));
    std::uint8_t buf[kMaxWireFrameSize];
    const std::size_t n = encoder.encode(sent.back(), buf, sizeof(buf));
    stream.insert(stream.end(), buf, buf + n);
  }
  const auto frames = feedAll(decoder, stream);
  ASSERT_EQ(frames.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_TRUE(std::get<StateFrame>(frames[i].payload) == sent[i]);
  }
  const auto& st = decoder.stats();
  EXPECT_EQ(st.frames_ok, sent.size());
  EXPECT_GT(st.rejected(), 100u);
  EXPECT_EQ(st.bytes_discarded, garbage_bytes) << "every garbage byte is counted";
  EXPECT_EQ(st.sequence_gaps, 0u);
  EXPECT_EQ(st.bytes_received, stream.size());
}

TEST(Corruption, GarbageWithoutDelimiterCostsOnlyTheNextFrame) {
  Decoder decoder(Direction::kDeviceToHost);
  Bytes stream = wire(exampleStateFrame(), 1);
  append(stream, Bytes{0x13, 0x37, 0x42});  // noise right before frame 2, no 0x00
  append(stream, wire(exampleStateFrame(), 2));
  append(stream, wire(exampleStateFrame(), 3));
  const auto frames = feedAll(decoder, stream);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].seq, 1);
  EXPECT_EQ(frames[1].seq, 3);
  EXPECT_EQ(decoder.stats().rejected(), 1u);
  EXPECT_EQ(decoder.stats().sequence_gaps, 1u);
  EXPECT_EQ(decoder.stats().dropped_frames, 1u);
}

std::vector<Frame> feedSeqs(Decoder& decoder, const std::vector<std::uint16_t>& seqs) {
  Bytes stream;
  for (const auto s : seqs) {
    append(stream, wire(exampleStateFrame(), s));
  }
  return feedAll(decoder, stream);
}

std::vector<std::uint16_t> seqsOf(const std::vector<Frame>& frames) {
  std::vector<std::uint16_t> out;
  for (const auto& f : frames) {
    out.push_back(f.seq);
  }
  return out;
}

TEST(Sequence, GapsAreCounted) {
  Decoder decoder(Direction::kDeviceToHost);
  const auto frames = feedSeqs(decoder, {0, 1, 2, 5, 6, 10});
  EXPECT_EQ(seqsOf(frames), (std::vector<std::uint16_t>{0, 1, 2, 5, 6, 10}));
  EXPECT_EQ(decoder.stats().sequence_gaps, 2u);
  EXPECT_EQ(decoder.stats().dropped_frames, 5u);
  EXPECT_EQ(decoder.stats().out_of_order, 0u);
}

TEST(Sequence, DuplicatesAndLateFramesAreDiscarded) {
  Decoder decoder(Direction::kDeviceToHost);
  const auto frames = feedSeqs(decoder, {7, 8, 8, 9, 11, 10, 12});
  EXPECT_EQ(seqsOf(frames), (std::vector<std::uint16_t>{7, 8, 9, 11, 12}));
  EXPECT_EQ(decoder.stats().out_of_order, 2u);
  EXPECT_EQ(decoder.stats().sequence_gaps, 1u);
  EXPECT_EQ(decoder.stats().dropped_frames, 1u);
  EXPECT_EQ(decoder.stats().frames_ok, 5u);
  EXPECT_EQ(decoder.lastSequence(), 12);
}

TEST(Sequence, WrapsAround) {
  Decoder decoder(Direction::kDeviceToHost);
  const auto frames = feedSeqs(decoder, {65534, 65535, 0, 1, 3});
  EXPECT_EQ(frames.size(), 5u);
  EXPECT_EQ(decoder.stats().dropped_frames, 1u);
  EXPECT_EQ(decoder.stats().out_of_order, 0u);
}

TEST(Sequence, FarJumpResynchronises) {
  Decoder decoder(Direction::kDeviceToHost);
  const auto frames = feedSeqs(decoder, {10, 11, 30000, 30001});
  EXPECT_EQ(frames.size(), 4u);
  EXPECT_EQ(decoder.stats().sequence_resyncs, 1u);
  EXPECT_EQ(decoder.stats().dropped_frames, 0u);
  // The largest forward jump that still counts as a gap.
  Decoder edge(Direction::kDeviceToHost);
  feedSeqs(edge, {0, kSequenceWindow});
  EXPECT_EQ(edge.stats().dropped_frames, kSequenceWindow - 1u);
  EXPECT_EQ(edge.stats().sequence_resyncs, 0u);
}

TEST(Sequence, SenderRestartIsAcceptedAfterFewDiscards) {
  Decoder decoder(Direction::kDeviceToHost);
  // The device ran to 500, then rebooted and counts from 0 again.
  const auto frames = feedSeqs(decoder, {499, 500, 0, 1, 2, 3, 4, 5});
  EXPECT_EQ(seqsOf(frames), (std::vector<std::uint16_t>{499, 500, 3, 4, 5}));
  EXPECT_EQ(decoder.stats().out_of_order, kResyncAfterDiscards - 1u);
  EXPECT_EQ(decoder.stats().sequence_resyncs, 1u);
  // resetSequence (the driver reopening the port) avoids even those.
  Decoder reopened(Direction::kDeviceToHost);
  feedSeqs(reopened, {499, 500});
  reopened.resetSequence();
  EXPECT_EQ(feedSeqs(reopened, {0, 1}).size(), 2u);
  EXPECT_EQ(reopened.stats().out_of_order, 0u);
}

TEST(Decoder, ChunkingDoesNotMatter) {
  std::mt19937 rng(5);
  Encoder encoder;
  Bytes stream;
  for (int i = 0; i < 200; ++i) {
    std::uint8_t buf[kMaxWireFrameSize];
    const std::size_t n = encoder.encode(randomState(rng), buf, sizeof(buf));
    stream.insert(stream.end(), buf, buf + n);
    if (i % 7 == 0) {
      stream.push_back(0x99);  // some corruption too
    }
    if (i % 13 == 0) {
      encoder.setNextSequence(static_cast<std::uint16_t>(encoder.nextSequence() + 2));
    }
  }
  Decoder whole(Direction::kDeviceToHost);
  const auto expected = feedAll(whole, stream);
  for (int trial = 0; trial < 20; ++trial) {
    Decoder chunked(Direction::kDeviceToHost);
    std::vector<Frame> got;
    std::size_t pos = 0;
    while (pos < stream.size()) {
      const std::size_t n = std::min<std::size_t>(stream.size() - pos, rng() % 80);
      chunked.feed(stream.data() + pos, n, [&got](const Frame& f) { got.push_back(f); });
      pos += n;
    }
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_TRUE(got[i] == expected[i]);
    }
    EXPECT_EQ(chunked.stats().rejected(), whole.stats().rejected());
    EXPECT_EQ(chunked.stats().dropped_frames, whole.stats().dropped_frames);
  }
}

TEST(Decoder, PushReportsEachOutcome) {
  Decoder decoder(Direction::kHostToDevice);
  Frame f;
  const Bytes w = wire(Heartbeat{}, 3);
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    EXPECT_EQ(decoder.push(w[i], &f), DecodeStatus::kNeedMore);
  }
  EXPECT_EQ(decoder.push(kDelimiter, &f), DecodeStatus::kFrame);
  EXPECT_EQ(f.type(), FrameType::kHeartbeat);
  EXPECT_EQ(decoder.push(kDelimiter, &f), DecodeStatus::kNeedMore) << "empty frames are padding";
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    decoder.push(w[i], &f);
  }
  EXPECT_EQ(decoder.push(kDelimiter, &f), DecodeStatus::kOutOfOrder);
  EXPECT_STREQ(statusName(DecodeStatus::kOutOfOrder), "out of order");
}

TEST(Units, Conversions) {
  const DeviceUnits u;
  using walker_driver::protocol::kPi;
  EXPECT_DOUBLE_EQ(u.kneeRad(4000), 2 * kPi);
  EXPECT_DOUBLE_EQ(u.kneeRad(-1000), -kPi / 2);
  EXPECT_DOUBLE_EQ(u.hipRad(100000), 2 * kPi);  // 10000 counts/motor rev, 10 motor revs
  EXPECT_DOUBLE_EQ(u.hipTorqueNm(1000), 3.0);   // 1 A * 0.30 N m/A * 10
  EXPECT_EQ(u.currentMaForHipTorque(3.0), 1000);
  EXPECT_EQ(u.currentMaForHipTorque(-0.0015), -1);  // rounds half away from zero
  EXPECT_EQ(u.currentMaForHipTorque(1e9), std::numeric_limits<std::int16_t>::max());
  EXPECT_EQ(u.currentMaForHipTorque(-1e9), std::numeric_limits<std::int16_t>::min());
  EXPECT_EQ(u.currentMaForHipTorque(std::nan("")), 0);
  EXPECT_EQ(u.currentMaForHipTorque(std::numeric_limits<double>::infinity()),
            std::numeric_limits<std::int16_t>::max());
}

}  // namespace
}  // namespace walker_driver::protocol

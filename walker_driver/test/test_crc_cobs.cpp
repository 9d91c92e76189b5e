#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "walker_driver/cobs.h"
#include "walker_driver/crc16.h"

namespace walker_driver::protocol {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(Crc16, CheckValue) {
  const char* check = "123456789";
  const auto* data = reinterpret_cast<const std::uint8_t*>(check);
  EXPECT_EQ(crc16(data, 9), 0x29B1);
  EXPECT_EQ(crc16Bitwise(data, 9), 0x29B1);
}

TEST(Crc16, EmptyIsInit) { EXPECT_EQ(crc16(nullptr, 0), 0xFFFF); }

TEST(Crc16, TableMatchesBitwiseAndIsIncremental) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    Bytes data(rng() % 100);
    for (auto& b : data) {
      b = static_cast<std::uint8_t>(rng());
    }
    const std::uint16_t whole = crc16(data.data(), data.size());
    EXPECT_EQ(whole, crc16Bitwise(data.data(), data.size()));
    const std::size_t cut = data.empty() ? 0 : rng() % data.size();
    EXPECT_EQ(whole, crc16(data.data() + cut, data.size() - cut, crc16(data.data(), cut)));
  }
}

Bytes encode(const Bytes& raw) {
  Bytes out(cobsMaxEncodedSize(raw.size()));
  const std::size_t n = cobsEncode(raw.data(), raw.size(), out.data(), out.size());
  out.resize(n);
  return out;
}

bool decode(const Bytes& enc, Bytes* raw) {
  raw->assign(enc.size() + 1, 0xAA);
  std::size_t n = 0;
  if (!cobsDecode(enc.data(), enc.size(), raw->data(), raw->size(), &n)) {
    return false;
  }
  raw->resize(n);
  return true;
}

TEST(Cobs, KnownVectors) {
  // Examples of Cheshire & Baker's paper (the delimiter is not part of the block here).
  EXPECT_EQ(encode({}), (Bytes{0x01}));
  EXPECT_EQ(encode({0x00}), (Bytes{0x01, 0x01}));
  EXPECT_EQ(encode({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01}));
  EXPECT_EQ(encode({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(encode({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(encode({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
  Bytes run254(254);
  for (std::size_t i = 0; i < run254.size(); ++i) {
    run254[i] = static_cast<std::uint8_t>(i + 1);
  }
  const Bytes enc = encode(run254);
  ASSERT_EQ(enc.size(), 256u);
  EXPECT_EQ(enc.front(), 0xFF);
  EXPECT_EQ(enc.back(), 0x01);
}

TEST(Cobs, RoundTripRandomNeverContainsZero) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    Bytes raw(rng() % 700);
    const unsigned zero_odds = 1 + rng() % 8;
    for (auto& b : raw) {
      b = (rng() % zero_odds == 0) ? 0 : static_cast<std::uint8_t>(1 + rng() % 255);
    }
    const Bytes enc = encode(raw);
    ASSERT_FALSE(enc.empty());
    EXPECT_LE(enc.size(), cobsMaxEncodedSize(raw.size()));
    for (const auto b : enc) {
      ASSERT_NE(b, 0);
    }
    Bytes back;
    ASSERT_TRUE(decode(enc, &back));
    EXPECT_EQ(back, raw);
  }
}

TEST(Cobs, EncodeRefusesSmallBuffer) {
  const Bytes raw{1, 2, 3};
  std::uint8_t out[3];
  EXPECT_EQ(cobsEncode(raw.data(), raw.size(), out, sizeof(out)), 0u);
}

TEST(Cobs, DecodeRejectsMalformed) {
  Bytes raw;
  EXPECT_FALSE(decode({}, &raw));                  // empty block
  EXPECT_FALSE(decode({0x03, 0x11}, &raw));        // code runs past the end
  EXPECT_FALSE(decode({0x02, 0x00}, &raw));        // a zero inside the block
  EXPECT_FALSE(decode({0x00}, &raw));              // a zero code
  EXPECT_FALSE(decode({0x02, 0x11, 0x05}, &raw));  // second block runs past the end
  // Output capacity is enforced.
  const Bytes enc{0x05, 0x11, 0x22, 0x33, 0x44};
  std::uint8_t small[3];
  std::size_t n = 0;
  EXPECT_FALSE(cobsDecode(enc.data(), enc.size(), small, sizeof(small), &n));
}

}  // namespace
}  // namespace walker_driver::protocol

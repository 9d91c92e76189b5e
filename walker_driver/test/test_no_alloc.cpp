// The encoder and the decoder's hot path never touch the heap: global operator new is
// replaced by a counting one and must not be called while frames are encoded and decoded.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "walker_driver/protocol.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::size_t> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load()) {
    ++g_allocations;
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace walker_driver::protocol {
namespace {

TEST(NoAlloc, EncodeAndDecodeDoNotAllocate) {
  std::mt19937 rng(9);
  Encoder encoder;
  Decoder host(Direction::kDeviceToHost);
  Decoder device(Direction::kHostToDevice);
  std::uint8_t buf[kMaxWireFrameSize];
  std::uint8_t noise[200];
  for (auto& b : noise) {
    b = static_cast<std::uint8_t>(rng());
  }
  std::size_t frames = 0;
  g_counting = true;
  for (int i = 0; i < 1000; ++i) {
    StateFrame s;
    s.device_time_us = static_cast<std::uint32_t>(i);
    s.motor_counts = static_cast<std::int32_t>(rng());
    std::size_t n = encoder.encode(s, buf, sizeof(buf));
    frames += host.feed(buf, n, [](const Frame&) {});
    n = encoder.encode(TorqueCommand{static_cast<std::int16_t>(i)}, buf, sizeof(buf));
    frames += device.feed(buf, n, [](const Frame&) {});
    n = encoder.encode(Heartbeat{}, buf, sizeof(buf));
    frames += device.feed(buf, n, [](const Frame&) {});
    host.feed(noise, sizeof(noise), [](const Frame&) {});  // errors and oversized input
    host.feed(&kDelimiter, 1, [](const Frame&) {});
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0u);
  EXPECT_EQ(frames, 3000u);
  EXPECT_GT(host.stats().rejected(), 0u);
}

}  // namespace
}  // namespace walker_driver::protocol

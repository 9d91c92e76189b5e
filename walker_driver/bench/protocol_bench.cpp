// walker_driver_protocol_bench: ns per StateFrame encoded, decoded, and both.
// Run e.g. with --benchmark_repetitions=10 --benchmark_report_aggregates_only=true for medians.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "walker_driver/protocol.h"

namespace {

using walker_driver::protocol::Decoder;
using walker_driver::protocol::Direction;
using walker_driver::protocol::Encoder;
using walker_driver::protocol::Frame;
using walker_driver::protocol::kMaxWireFrameSize;
using walker_driver::protocol::StateFrame;

StateFrame sampleState(std::uint32_t i) {
  StateFrame s;
  s.device_time_us = 1000u * i;
  s.motor_counts = -12345 + static_cast<std::int32_t>(i);
  s.inner_knee_counts = 1000;
  s.outer_knee_counts = 0;
  s.motor_current_ma = -1500;
  s.applied_current_ma = -1520;
  s.status = 0x0009;
  s.last_command_seq = static_cast<std::uint16_t>(i);
  s.last_command_age_us = 250;
  return s;
}

void BM_EncodeState(benchmark::State& state) {
  Encoder encoder;
  std::uint8_t buf[kMaxWireFrameSize];
  std::uint32_t i = 0;
  for (auto _ : state) {
    const std::size_t n = encoder.encode(sampleState(i++), buf, sizeof(buf));
    benchmark::DoNotOptimize(n);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeState);

void BM_DecodeState(benchmark::State& state) {
  // A pre-encoded stream of 1024 consecutive frames, decoded frame by frame.
  constexpr std::size_t kFrames = 1024;
  Encoder encoder;
  std::vector<std::uint8_t> stream;
  std::vector<std::size_t> ends;
  for (std::uint32_t i = 0; i < kFrames; ++i) {
    std::uint8_t buf[kMaxWireFrameSize];
    const std::size_t n = encoder.encode(sampleState(i), buf, sizeof(buf));
    stream.insert(stream.end(), buf, buf + n);
    ends.push_back(stream.size());
  }
  Decoder decoder(Direction::kDeviceToHost);
  std::size_t k = 0;
  std::size_t begin = 0;
  std::int64_t sum = 0;
  for (auto _ : state) {
    decoder.feed(stream.data() + begin, ends[k] - begin,
                 [&sum](const Frame& f) { sum += std::get<StateFrame>(f.payload).motor_counts; });
    begin = ends[k];
    if (++k == kFrames) {
      k = 0;
      begin = 0;
      decoder.resetSequence();  // the stream starts over at seq 0
    }
  }
  benchmark::DoNotOptimize(sum);
  if (decoder.stats().rejected() != 0) {
    state.SkipWithError("decoder rejected frames");
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(stream.size() / kFrames));
}
BENCHMARK(BM_DecodeState);

void BM_EncodeDecodeState(benchmark::State& state) {
  Encoder encoder;
  Decoder decoder(Direction::kDeviceToHost);
  std::uint8_t buf[kMaxWireFrameSize];
  std::uint32_t i = 0;
  std::int64_t sum = 0;
  for (auto _ : state) {
    const std::size_t n = encoder.encode(sampleState(i++), buf, sizeof(buf));
    decoder.feed(buf, n,
                 [&sum](const Frame& f) { sum += std::get<StateFrame>(f.payload).motor_counts; });
  }
  benchmark::DoNotOptimize(sum);
  if (decoder.stats().frames_ok != static_cast<std::uint64_t>(state.iterations())) {
    state.SkipWithError("frames lost");
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeDecodeState);

}  // namespace

BENCHMARK_MAIN();

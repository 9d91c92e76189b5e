// Writes the seed corpus of the decoder fuzzer (see fuzz_decoder.cpp for the input format):
// encoded frames of every type, alone and in streams, with noise, and structured-mode seeds.
// Usage: make_seed_corpus DIR
#include <cstdio>
#include <string>
#include <vector>

#include "../test/example_frames.h"
#include "walker_driver/protocol.h"

using namespace walker_driver::protocol;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes wire(const Payload& p, std::uint16_t seq) {
  std::uint8_t buf[kMaxWireFrameSize];
  const std::size_t n = encodeFrame(p, seq, buf, sizeof(buf));
  return Bytes(buf, buf + n);
}

Bytes raw(const Payload& p, std::uint16_t seq) {
  std::uint8_t buf[kMaxRawFrameSize];
  const std::size_t n = serializeRawFrame(p, seq, buf, sizeof(buf));
  return Bytes(buf, buf + n - kCrcSize);  // the fuzzer appends the CRC itself
}

bool write(const std::string& dir, const std::string& name, std::uint8_t mode, const Bytes& b) {
  const std::string path = dir + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    std::perror(path.c_str());
    return false;
  }
  std::fputc(mode, f);
  std::fwrite(b.data(), 1, b.size(), f);
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const StateFrame s = exampleStateFrame();
  const Payload to_host[] = {s, StateFrame{}, Ack{0x0BCE, 0x02, 0}, Ack{7, 0x02, 2}};
  const Payload to_device[] = {TorqueCommand{-1500}, TorqueCommand{0}, Enable{}, Disable{},
                               Heartbeat{}};
  bool ok = true;
  int i = 0;
  Bytes host_stream;
  Bytes device_stream;
  Bytes host_structured;
  Bytes device_structured;
  std::uint16_t seq = 0xFFF0;
  for (const auto& p : to_host) {
    ok &= write(dir, "host_frame_" + std::to_string(i++), 0x00, wire(p, seq));
    const Bytes w = wire(p, seq);
    host_stream.insert(host_stream.end(), w.begin(), w.end());
    const Bytes r = raw(p, seq++);
    host_structured.push_back(static_cast<std::uint8_t>(r.size()));
    host_structured.insert(host_structured.end(), r.begin(), r.end());
  }
  for (const auto& p : to_device) {
    ok &= write(dir, "device_frame_" + std::to_string(i++), 0x02, wire(p, seq));
    const Bytes w = wire(p, seq);
    device_stream.insert(device_stream.end(), w.begin(), w.end());
    const Bytes r = raw(p, seq++);
    device_structured.push_back(static_cast<std::uint8_t>(r.size()));
    device_structured.insert(device_structured.end(), r.begin(), r.end());
  }
  // Streams with a gap, a duplicate and noise.
  Bytes noisy = host_stream;
  const Bytes dup = wire(s, 0x0001);
  noisy.insert(noisy.end(), dup.begin(), dup.end());
  noisy.insert(noisy.end(), dup.begin(), dup.end());
  noisy.insert(noisy.end(), {0x13, 0x37, 0x00, 0xFF, 0xFE, 0x00});
  const Bytes later = wire(s, 0x0005);
  noisy.insert(noisy.end(), later.begin(), later.end());
  ok &= write(dir, "host_stream", 0x00, host_stream);
  ok &= write(dir, "host_noisy_stream", 0x04, noisy);
  ok &= write(dir, "device_stream", 0x02, device_stream);
  ok &= write(dir, "host_structured", 0x01, host_structured);
  ok &= write(dir, "device_structured", 0x03, device_structured);
  ok &= write(dir, "oversized", 0x00, Bytes(200, 0x41));
  return ok ? 0 : 1;
}

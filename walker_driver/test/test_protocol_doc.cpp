// The hex examples of doc/protocol.md are checked byte for byte against the encoder, so the
// document a firmware author reads cannot drift from the code.
//
// An example in the document is a fenced block whose info string is `text example=NAME`,
// holding hex bytes separated by white space.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "example_frames.h"
#include "walker_driver/protocol.h"

#ifndef WALKER_DRIVER_PROTOCOL_MD
#error "WALKER_DRIVER_PROTOCOL_MD must name doc/protocol.md"
#endif

namespace walker_driver::protocol {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::map<std::string, Bytes> readExamples() {
  std::ifstream in(WALKER_DRIVER_PROTOCOL_MD);
  EXPECT_TRUE(in.good()) << "cannot open " << WALKER_DRIVER_PROTOCOL_MD;
  std::map<std::string, Bytes> examples;
  const std::string marker = "```text example=";
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(marker, 0) != 0) {
      continue;
    }
    const std::string name = line.substr(marker.size());
    EXPECT_EQ(examples.count(name), 0u) << "duplicate example " << name;
    Bytes& bytes = examples[name];
    while (std::getline(in, line) && line.rfind("```", 0) != 0) {
      std::istringstream words(line);
      std::string word;
      while (words >> word) {
        EXPECT_EQ(word.size(), 2u) << "example " << name << ": '" << word << "'";
        EXPECT_TRUE(std::isxdigit(static_cast<unsigned char>(word[0])) &&
                    std::isxdigit(static_cast<unsigned char>(word[1])))
            << "example " << name << ": '" << word << "'";
        bytes.push_back(static_cast<std::uint8_t>(std::stoul(word, nullptr, 16)));
      }
    }
  }
  return examples;
}

// The frames that protocol.md shows; keep in step with its text.
struct Example {
  std::string name;
  Payload payload;
  std::uint16_t seq;
};

std::vector<Example> documentedFrames() {
  const StateFrame s = exampleStateFrame();
  return {
      {"state", s, 0x1234},
      {"ack", Ack{0x0BCE, static_cast<std::uint8_t>(FrameType::kEnable), 0}, 0x1235},
      {"torque", TorqueCommand{-1500}, 0x0BCD},
      {"enable", Enable{}, 0x0BCE},
      {"disable", Disable{}, 0x0BCF},
      {"heartbeat", Heartbeat{}, 0x0100},
  };
}

std::string hex(const Bytes& b) {
  std::string out;
  char buf[4];
  for (const auto x : b) {
    std::snprintf(buf, sizeof(buf), "%02X ", x);
    out += buf;
  }
  return out;
}

TEST(ProtocolDoc, HexExamplesMatchTheEncoder) {
  const auto examples = readExamples();
  for (const auto& e : documentedFrames()) {
    Bytes raw(kMaxRawFrameSize);
    raw.resize(serializeRawFrame(e.payload, e.seq, raw.data(), raw.size()));
    Bytes w(kMaxWireFrameSize);
    w.resize(encodeFrame(e.payload, e.seq, w.data(), w.size()));
    ASSERT_EQ(examples.count(e.name + "-raw"), 1u) << "protocol.md lacks " << e.name << "-raw";
    ASSERT_EQ(examples.count(e.name + "-wire"), 1u) << "protocol.md lacks " << e.name << "-wire";
    EXPECT_EQ(examples.at(e.name + "-raw"), raw) << e.name << ": encoder gives " << hex(raw);
    EXPECT_EQ(examples.at(e.name + "-wire"), w) << e.name << ": encoder gives " << hex(w);
    // And the documented wire bytes decode to the documented frame.
    Decoder decoder(directionOf(typeOf(e.payload)));
    const Bytes& doc = examples.at(e.name + "-wire");
    std::size_t n = 0;
    decoder.feed(doc.data(), doc.size(), [&](const Frame& f) {
      EXPECT_EQ(f.seq, e.seq);
      EXPECT_TRUE(f.payload == e.payload) << e.name;
      ++n;
    });
    EXPECT_EQ(n, 1u) << e.name;
  }
}

TEST(ProtocolDoc, CrcExamples) {
  const auto examples = readExamples();
  ASSERT_EQ(examples.count("crc-check"), 1u);
  const Bytes& check = examples.at("crc-check");  // "123456789" then its CRC, LE
  ASSERT_EQ(check.size(), 11u);
  EXPECT_EQ(crc16(check.data(), 9), check[9] | (check[10] << 8));
  EXPECT_EQ(crc16(check.data(), 9), 0x29B1);
}

}  // namespace
}  // namespace walker_driver::protocol

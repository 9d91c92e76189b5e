// What the suite's libFuzzer targets share (walker_add_fuzz_test puts this directory on their
// include path; a developer tool, not installed): the property check, the ROS deserialisation a
// subscriber does, and the seed corpus a target writes when WALKER_FUZZ_SEEDS names a directory.
// Input layout of the message targets: the first byte picks the input, the rest is its bytes.
#ifndef WALKER_FUZZ_SUPPORT_H
#define WALKER_FUZZ_SUPPORT_H

#include <ros/serialization.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace walker_fuzz {

// A violated property aborts, which libFuzzer reports as a crash with the input that caused it.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "%s: property violated: %s\n", program_invocation_short_name, what);
    std::abort();
  }
}

// As roscpp builds a message from its bytes; false where it would drop it (a stream overrun).
template <typename M>
bool deserialize(const std::uint8_t* data, std::size_t size, M* msg) {
  try {
    ros::serialization::IStream stream(const_cast<std::uint8_t*>(data),
                                       static_cast<std::uint32_t>(size));
    ros::serialization::deserialize(stream, *msg);
    return true;
  } catch (const ros::serialization::StreamOverrunException&) {
    return false;
  }
}

inline void writeSeedBytes(const std::string& dir, const char* name,
                           const std::vector<std::uint8_t>& bytes) {
  FILE* f = std::fopen((dir + "/" + name).c_str(), "wb");
  if (!f) return;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

// One seed: the input byte `kind`, then the message's serialisation.
template <typename M>
void writeSeed(const std::string& dir, const char* name, std::uint8_t kind, const M& msg) {
  const std::uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<std::uint8_t> bytes(n + 1);
  bytes[0] = kind;
  ros::serialization::OStream stream(bytes.data() + 1, n);
  ros::serialization::serialize(stream, msg);
  writeSeedBytes(dir, name, bytes);
}

// For LLVMFuzzerInitialize: with WALKER_FUZZ_SEEDS=DIR, write the seeds to DIR and exit.
template <typename WriteSeeds>
void writeSeedsIfAsked(WriteSeeds write_seeds) {
  if (const char* dir = std::getenv("WALKER_FUZZ_SEEDS")) {
    write_seeds(std::string(dir));
    std::exit(0);
  }
}

}  // namespace walker_fuzz

#endif  // WALKER_FUZZ_SUPPORT_H

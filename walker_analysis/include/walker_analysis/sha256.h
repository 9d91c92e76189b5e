// SHA-256 (FIPS 180-4) of a byte string, as 64 lowercase hex digits: the provenance's hash of a
// URDF that was read (no library: the suite links no crypto library).
#pragma once

#include <string>

namespace walker_sim {
namespace analysis {
std::string sha256Hex(const std::string& bytes);
}  // namespace analysis
}  // namespace walker_sim

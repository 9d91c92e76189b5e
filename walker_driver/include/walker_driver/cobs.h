// Consistent Overhead Byte Stuffing (Cheshire & Baker 1999). The encoded block contains no 0x00
// byte, so 0x00 delimits frames on the wire. The delimiter is not written by these functions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace walker_driver::protocol {

// Upper bound of the encoded size of `raw_size` bytes (one code byte per 254 bytes, at least 1).
constexpr std::size_t cobsMaxEncodedSize(std::size_t raw_size) {
  return raw_size + raw_size / 254 + 1;
}

// Encodes `size` bytes into `out` (no delimiter). Returns the encoded size, or 0 when
// `capacity` is too small (nothing useful is written then).
std::size_t cobsEncode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                       std::size_t capacity);

// Decodes one COBS block of `size` bytes (without the delimiter) into `out`.
// Returns false if the block is empty, contains a 0x00 byte, a code byte points past the end
// of the block, or the output would exceed `capacity`. `out` may not alias `in`.
bool cobsDecode(const std::uint8_t* in, std::size_t size, std::uint8_t* out, std::size_t capacity,
                std::size_t* decoded_size);

}  // namespace walker_driver::protocol

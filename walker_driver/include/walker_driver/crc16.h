// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, no final XOR).
// Check value: crc16("123456789") == 0x29B1.
#pragma once

#include <cstddef>
#include <cstdint>

namespace walker_driver::protocol {

constexpr std::uint16_t kCrc16Init = 0xFFFF;
constexpr std::uint16_t kCrc16Poly = 0x1021;

// CRC of `size` bytes, continuing from `crc` (start with kCrc16Init).
std::uint16_t crc16(const std::uint8_t* data, std::size_t size, std::uint16_t crc = kCrc16Init);

// Bit-by-bit reference implementation (the one protocol.md shows); same result, slower.
std::uint16_t crc16Bitwise(const std::uint8_t* data, std::size_t size,
                           std::uint16_t crc = kCrc16Init);

}  // namespace walker_driver::protocol

#include "walker_driver/cobs.h"

namespace walker_driver::protocol {

std::size_t cobsEncode(const std::uint8_t* in, std::size_t size, std::uint8_t* out,
                       std::size_t capacity) {
  if (capacity < cobsMaxEncodedSize(size)) {
    return 0;
  }
  std::size_t code_pos = 0;  // where the current block's code byte goes
  std::size_t write = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < size; ++i) {
    if (in[i] == 0) {
      out[code_pos] = code;
      code_pos = write++;
      code = 1;
    } else {
      out[write++] = in[i];
      if (++code == 0xFF) {
        out[code_pos] = code;
        code_pos = write++;
        code = 1;
      }
    }
  }
  out[code_pos] = code;
  return write;
}

bool cobsDecode(const std::uint8_t* in, std::size_t size, std::uint8_t* out, std::size_t capacity,
                std::size_t* decoded_size) {
  if (size == 0) {
    return false;
  }
  std::size_t read = 0;
  std::size_t write = 0;
  while (read < size) {
    const std::uint8_t code = in[read];
    if (code == 0 || read + code > size) {
      return false;  // a 0x00 inside the block, or a block that runs past the end
    }
    ++read;
    for (std::uint8_t k = 1; k < code; ++k) {
      if (in[read] == 0 || write == capacity) {
        return false;
      }
      out[write++] = in[read++];
    }
    if (code != 0xFF && read != size) {
      if (write == capacity) {
        return false;
      }
      out[write++] = 0;
    }
  }
  *decoded_size = write;
  return true;
}

}  // namespace walker_driver::protocol

#include <cstring>

#include "walker_driver/protocol.h"

namespace walker_driver::protocol {

DecodeStatus Decoder::push(std::uint8_t byte, Frame* out) {
  ++stats_.bytes_received;
  if (byte != kDelimiter) {
    if (discarding_) {
      ++stats_.bytes_discarded;
      return DecodeStatus::kNeedMore;
    }
    if (size_ == kMaxEncodedFrameSize) {
      // The bound is checked before the byte is stored: drop everything up to the next 0x00.
      ++stats_.oversized;
      stats_.bytes_discarded += size_ + 1;
      size_ = 0;
      discarding_ = true;
      return DecodeStatus::kOversized;
    }
    encoded_[size_++] = byte;
    return DecodeStatus::kNeedMore;
  }
  if (discarding_) {
    discarding_ = false;  // end of an oversized frame, already counted
    return DecodeStatus::kNeedMore;
  }
  if (size_ == 0) {
    return DecodeStatus::kNeedMore;  // repeated delimiter: padding or resynchronisation
  }
  return finishFrame(out);
}

std::size_t Decoder::consume(const std::uint8_t* data, std::size_t size, Frame* out,
                             bool* got_frame) {
  *got_frame = false;
  std::size_t pos = 0;
  while (pos < size) {
    const auto* delimiter =
        static_cast<const std::uint8_t*>(std::memchr(data + pos, kDelimiter, size - pos));
    const std::size_t run =
        delimiter != nullptr ? static_cast<std::size_t>(delimiter - (data + pos)) : size - pos;
    if (run > 0) {  // non-zero bytes: append what fits, as push() would
      stats_.bytes_received += run;
      if (discarding_) {
        stats_.bytes_discarded += run;
      } else if (run <= kMaxEncodedFrameSize - size_) {
        std::memcpy(encoded_ + size_, data + pos, run);
        size_ += run;
      } else {
        ++stats_.oversized;
        stats_.bytes_discarded += size_ + run;
        size_ = 0;
        discarding_ = true;
      }
      pos += run;
    }
    if (delimiter == nullptr) {
      break;
    }
    ++stats_.bytes_received;
    ++pos;
    if (discarding_) {
      discarding_ = false;
    } else if (size_ > 0 && finishFrame(out) == DecodeStatus::kFrame) {
      *got_frame = true;
      break;
    }
  }
  return pos;
}

DecodeStatus Decoder::finishFrame(Frame* out) {
  const std::size_t n = size_;
  size_ = 0;
  std::size_t raw_size = 0;
  DecodeStatus s = DecodeStatus::kCobsError;
  if (cobsDecode(encoded_, n, raw_, sizeof(raw_), &raw_size)) {
    s = parseRawFrame(raw_, raw_size, rx_direction_, out);
  }
  switch (s) {
    case DecodeStatus::kFrame:
      if (acceptSequence(out->seq)) {
        ++stats_.frames_ok;
        last_encoded_size_ = n;
        return s;
      }
      s = DecodeStatus::kOutOfOrder;
      ++stats_.out_of_order;
      break;
    case DecodeStatus::kCobsError:
      ++stats_.cobs_errors;
      break;
    case DecodeStatus::kTruncated:
      ++stats_.truncated;
      break;
    case DecodeStatus::kCrcError:
      ++stats_.crc_errors;
      break;
    case DecodeStatus::kBadVersion:
      ++stats_.bad_version;
      break;
    case DecodeStatus::kUnknownType:
      ++stats_.unknown_type;
      break;
    case DecodeStatus::kBadLength:
      ++stats_.bad_length;
      break;
    case DecodeStatus::kNeedMore:
    case DecodeStatus::kOversized:
    case DecodeStatus::kOutOfOrder:
      break;  // not produced by parseRawFrame
  }
  stats_.bytes_discarded += n;
  return s;
}

bool Decoder::acceptSequence(std::uint16_t seq) {
  if (have_seq_) {
    const std::uint16_t delta = static_cast<std::uint16_t>(seq - last_seq_);
    if (delta >= 1 && delta <= kSequenceWindow) {
      if (delta > 1) {
        ++stats_.sequence_gaps;
        stats_.dropped_frames += delta - 1u;
      }
      last_seq_ = seq;
      consecutive_discards_ = 0;
      return true;
    }
    const bool late = delta == 0 || delta >= 0x10000u - kSequenceWindow;
    if (late && consecutive_discards_ + 1 < kResyncAfterDiscards) {
      ++consecutive_discards_;
      return false;  // duplicate or late: discard
    }
    ++stats_.sequence_resyncs;  // far jump, or the sender keeps going "backwards": restarted
  }
  have_seq_ = true;
  last_seq_ = seq;
  consecutive_discards_ = 0;
  return true;
}

void Decoder::resetSequence() {
  have_seq_ = false;
  last_seq_ = 0;
  consecutive_discards_ = 0;
}

void Decoder::reset() {
  size_ = 0;
  last_encoded_size_ = 0;
  discarding_ = false;
  resetSequence();
}

}  // namespace walker_driver::protocol

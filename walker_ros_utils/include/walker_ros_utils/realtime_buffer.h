// A single-value buffer between a non-realtime writer (a subscriber callback) and a realtime
// reader (a control loop), in the manner of realtime_tools::RealtimeBuffer: the writer takes a
// mutex, the reader only ever try_locks it and keeps the previous value when the writer holds
// it, so the loop never blocks on a subscriber.
#pragma once

#include <mutex>

namespace walker_ros_utils {
template <typename T>
class RealtimeBuffer {
 public:
  RealtimeBuffer() = default;
  explicit RealtimeBuffer(const T& initial) : non_rt_(initial), rt_(initial) {}
  RealtimeBuffer(const RealtimeBuffer&) = delete;
  RealtimeBuffer& operator=(const RealtimeBuffer&) = delete;

  // Non-realtime side: may block briefly.
  void writeFromNonRT(const T& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    non_rt_ = value;
    new_data_ = true;
  }

  // Realtime side: never blocks. Returns the newest value the writer published, or the value
  // returned last time when the writer holds the lock right now.
  const T& readFromRT() {
    if (mutex_.try_lock()) {
      if (new_data_) {
        rt_ = non_rt_;
        new_data_ = false;
      }
      mutex_.unlock();
    }
    return rt_;
  }

  // Both sides: reset to a value (e.g. at a restart of the loop).
  void initRT(const T& value) {
    std::lock_guard<std::mutex> lock(mutex_);
    non_rt_ = value;
    rt_ = value;
    new_data_ = false;
  }

 private:
  std::mutex mutex_;
  T non_rt_{};
  T rt_{};
  bool new_data_ = false;
};

}  // namespace walker_ros_utils

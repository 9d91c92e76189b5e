// A window of the latest latencies (thread-safe) with percentiles, for the diagnostics and the
// benchmarks: realtime mode records state stamp -> command arrival, lockstep mode the round trip
// state sent -> answer received.
#pragma once

#include <algorithm>
#include <cstddef>
#include <mutex>
#include <vector>

namespace walker_sim {
class LatencyStats {
 public:
  explicit LatencyStats(std::size_t window = 20000) : window_(window) { samples_.reserve(window); }

  void add(double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (samples_.size() < window_)
      samples_.push_back(seconds);
    else
      samples_[next_] = seconds;
    next_ = (next_ + 1) % window_;
    ++count_;
  }

  struct Summary {
    std::size_t count = 0;  // in the window
    double p50 = 0.0, p99 = 0.0, max = 0.0;
  };

  Summary summary() const {
    std::vector<double> copy;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      copy = samples_;
    }
    Summary s;
    s.count = copy.size();
    if (copy.empty()) return s;
    std::sort(copy.begin(), copy.end());
    auto at = [&copy](double q) {
      return copy[std::min(copy.size() - 1, static_cast<std::size_t>(q * copy.size()))];
    };
    s.p50 = at(0.50);
    s.p99 = at(0.99);
    s.max = copy.back();
    return s;
  }

  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    samples_.clear();
    next_ = 0;
  }

 private:
  mutable std::mutex mutex_;
  std::size_t window_;
  std::vector<double> samples_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace walker_sim

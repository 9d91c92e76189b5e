// The latest N latency samples (seconds) with percentiles: the driver's round-trip figures in
// its diagnostics and the benchmark's. Fixed storage: add() never allocates. Not thread-safe
// (copy it under the owner's lock to summarise elsewhere).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace walker_driver {

class LatencyWindow {
 public:
  explicit LatencyWindow(std::size_t capacity = 2048) : samples_(capacity, 0.0) {}

  void add(double seconds) {
    samples_[next_] = seconds;
    next_ = (next_ + 1) % samples_.size();
    if (size_ < samples_.size()) {
      ++size_;
    }
    ++total_;
  }
  void clear() {
    next_ = 0;
    size_ = 0;
  }

  std::size_t size() const { return size_; }
  std::uint64_t total() const { return total_; }

  struct Summary {
    std::size_t count = 0;
    double p50 = 0.0;
    double p99 = 0.0;
    double max = 0.0;
    double mean = 0.0;
  };
  // Nearest-rank percentiles of the samples in the window (allocates a copy).
  Summary summary() const {
    Summary s;
    s.count = size_;
    if (size_ == 0) {
      return s;
    }
    std::vector<double> v(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(size_));
    std::sort(v.begin(), v.end());
    s.p50 = percentile(v, 0.50);
    s.p99 = percentile(v, 0.99);
    s.max = v.back();
    double sum = 0.0;
    for (double x : v) {
      sum += x;
    }
    s.mean = sum / static_cast<double>(v.size());
    return s;
  }

  // Nearest rank of a sorted, non-empty vector: the smallest sample with at least q of the
  // samples at or below it.
  static double percentile(const std::vector<double>& sorted, double q) {
    const double rank = q * static_cast<double>(sorted.size());
    std::size_t i = static_cast<std::size_t>(rank);
    if (static_cast<double>(i) < rank) {
      ++i;
    }
    i = std::min(std::max<std::size_t>(i, 1), sorted.size());
    return sorted[i - 1];
  }

 private:
  std::vector<double> samples_;
  std::size_t next_ = 0;
  std::size_t size_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace walker_driver

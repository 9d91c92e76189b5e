// Work distribution for sweeps and basins: a pool of std::threads over task indices, a progress
// bar on stderr, and shards (--shard i/n) that split a grid into contiguous parts for independent
// jobs.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace walker_sim {
namespace analysis {
// Hardware threads, or $WALKER_ANALYSIS_THREADS when set (>= 1).
size_t defaultThreadCount();

// Runs task(i, worker) for i in [0, count) on `threads` workers (>= 1). The first exception a
// task throws is rethrown after all workers stopped.
void parallelFor(size_t count, size_t threads, const std::function<void(size_t, size_t)>& task);

// "[#####.....]  45/100  3.2 s" on stderr, redrawn at most 10 times a second; thread-safe.
class ProgressBar {
 public:
  ProgressBar(std::string label, size_t total, bool enabled);
  ~ProgressBar();
  void advance(size_t n = 1);
  void finish();

 private:
  void draw(bool final_draw);

  std::string label_;
  size_t total_;
  bool enabled_;
  std::atomic<size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool finished_ = false;
};

// Whether stderr is a terminal (the progress bar's default).
bool stderrIsTerminal();

struct Shard {
  size_t index = 0;
  size_t count = 1;
  // The contiguous part [begin, end) of n items this shard owns (128-bit products: a grid of
  // 10^10 points split into 10^9 shards does not overflow).
  size_t begin(size_t n) const { return part(n, index); }
  size_t end(size_t n) const { return part(n, index + 1); }
  size_t part(size_t n, size_t i) const {
    return static_cast<size_t>(static_cast<unsigned __int128>(n) * i / count);
  }
};
// Parses "i/n" (0 <= i < n); throws std::invalid_argument naming --shard.
Shard parseShard(const std::string& text);

}  // namespace analysis
}  // namespace walker_sim

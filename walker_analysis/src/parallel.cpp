#include "walker_analysis/parallel.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <thread>
#include <vector>

#include "walker_analysis/cli.h"

namespace walker_sim {
namespace analysis {
size_t defaultThreadCount() {
  if (const char* env = std::getenv("WALKER_ANALYSIS_THREADS")) {
    const long n = std::strtol(env, nullptr, 10);
    if (n >= 1) return static_cast<size_t>(n);
  }
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : n;
}

void parallelFor(size_t count, size_t threads, const std::function<void(size_t, size_t)>& task) {
  if (count == 0) return;
  threads = std::max<size_t>(1, std::min(threads, count));
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](size_t w) {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= count) return;
      try {
        task(i, w);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;  // stop handing out work
        return;
      }
    }
  };
  if (threads == 1)
    worker(0);
  else {
    std::vector<std::thread> pool;
    for (size_t w = 0; w < threads; ++w) pool.emplace_back(worker, w);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

bool stderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled && total > 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  if (enabled_) draw(false);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::advance(size_t n) {
  done_ += n;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  if (now - last_draw_ > std::chrono::milliseconds(100) || done_ >= total_) {
    last_draw_ = now;
    draw(false);
  }
}

void ProgressBar::finish() {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  draw(true);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void ProgressBar::draw(bool) {
  const size_t done = std::min(done_.load(), total_);
  const int width = 30;
  const int filled = static_cast<int>(width * done / total_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar(static_cast<size_t>(filled), '#');
  bar += std::string(static_cast<size_t>(width - filled), '.');
  std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.1f s", label_.c_str(), bar.c_str(), done, total_,
               elapsed);
  if (done > 0 && done < total_)
    std::fprintf(stderr, "  (%.0f s left)  ", elapsed / done * (total_ - done));
  else
    std::fprintf(stderr, "               ");
  std::fflush(stderr);
}

Shard parseShard(const std::string& text) {
  const size_t slash = text.find('/');
  auto fail = [&]() -> Shard {
    throw std::invalid_argument("--shard: expected i/n with 0 <= i < n (e.g. 0/4), got '" + text +
                                "'");
  };
  if (slash == std::string::npos) return fail();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  long i = 0, n = 0;
  if (parseDecimalInteger(a, &i) != NumberParse::kOk) return fail();
  if (parseDecimalInteger(b, &n) != NumberParse::kOk || n < 1 || i < 0 || i >= n) return fail();
  Shard s;
  s.index = static_cast<size_t>(i);
  s.count = static_cast<size_t>(n);
  return s;
}

}  // namespace analysis
}  // namespace walker_sim

// Callback queues for the suite's state -> command loop (roscpp's CallbackQueueInterface).
//
// roscpp hands every message to a callback queue and a spinner thread calls it: one thread
// wake-up per message on top of the transport's, and in a tight loop most of its cost. So:
//
//  - InlineCallbackQueue calls each callback at once, on the thread that delivers the message:
//    roscpp's poll thread for TCPROS, and the publisher's own thread inside one process (a nodelet
//    manager), where publish() returns after the subscriber's callback has run. For short
//    callbacks only (while one runs, the process's network I/O waits), and the inline
//    subscriptions must not form a cycle across threads (A's callback publishing to B's inline
//    subscription while B's publishes to A's).
//  - PollingCallbackQueue is served by a thread of its owner that waits for the next callback,
//    spinning on an atomic count for a while first (no lock while it spins), then sleeping.
//
// Both keep roscpp's contract for removeByID: it returns once no callback of that owner runs or
// waits (a subscriber's shutdown relies on it).
#pragma once

#include <ros/callback_queue_interface.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <thread>

namespace walker_ros_utils {

class InlineCallbackQueue : public ros::CallbackQueueInterface {
 public:
  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t /*owner_id*/) override {
    std::lock_guard<std::recursive_mutex> calling(call_mutex_);
    if (!enabled_) return;
    // TryAgain: another thread is in the same subscription's callback (roscpp lets one in at a
    // time); it is short, so wait for it here rather than lose the message.
    while (!callback->ready() || callback->call() == ros::CallbackInterface::TryAgain)
      std::this_thread::yield();
  }
  void removeByID(uint64_t /*owner_id*/) override {
    std::lock_guard<std::recursive_mutex> calling(call_mutex_);  // waits for a call in progress
  }
  // After disable() callbacks are dropped (for shutting down).
  void disable() {
    std::lock_guard<std::recursive_mutex> calling(call_mutex_);
    enabled_ = false;
  }

 private:
  std::recursive_mutex call_mutex_;  // recursive: a callback may publish to an inline sibling
  bool enabled_ = true;
};

class PollingCallbackQueue : public ros::CallbackQueueInterface {
 public:
  using Clock = std::chrono::steady_clock;

  void addCallback(const ros::CallbackInterfacePtr& callback, uint64_t owner_id) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!enabled_) return;
      queue_.push_back(Entry{callback, owner_id});
      pending_.store(queue_.size(), std::memory_order_release);
    }
    wake_.notify_one();
  }

  void removeByID(uint64_t owner_id) override {
    std::lock_guard<std::recursive_mutex> calling(call_mutex_);
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(),
                                [owner_id](const Entry& e) { return e.owner_id == owner_id; }),
                 queue_.end());
    pending_.store(queue_.size(), std::memory_order_release);
  }

  // Calls the callbacks queued now, in order. When there are none it waits for one until
  // `deadline`, spinning for `spin` of that time before it sleeps. Returns how many it called.
  int callAvailable(Clock::time_point deadline, Clock::duration spin = Clock::duration::zero()) {
    if (spin > Clock::duration::zero() && pending_.load(std::memory_order_acquire) == 0) {
      const Clock::time_point until = std::min(deadline, Clock::now() + spin);
      do {
        for (int i = 0; i < 64 && pending_.load(std::memory_order_acquire) == 0; ++i) relax();
      } while (pending_.load(std::memory_order_acquire) == 0 && Clock::now() < until);
    }
    if (pending_.load(std::memory_order_acquire) == 0) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_until(lock, deadline, [this] { return !queue_.empty() || !enabled_; });
    }
    std::lock_guard<std::recursive_mutex> calling(call_mutex_);
    std::deque<Entry> batch;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      batch.swap(queue_);
      pending_.store(0, std::memory_order_release);
    }
    int called = 0;
    while (!batch.empty()) {
      const Entry& e = batch.front();
      if (!e.callback->ready() || e.callback->call() == ros::CallbackInterface::TryAgain) {
        // Not now: it and the rest go back in front of what came meanwhile.
        std::lock_guard<std::mutex> lock(mutex_);
        queue_.insert(queue_.begin(), batch.begin(), batch.end());
        pending_.store(queue_.size(), std::memory_order_release);
        break;
      }
      batch.pop_front();
      ++called;
    }
    return called;
  }

  bool empty() const { return pending_.load(std::memory_order_acquire) == 0; }

  // After disable() callbacks are dropped and a waiting callAvailable() returns.
  void disable() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      enabled_ = false;
      queue_.clear();
      pending_.store(0, std::memory_order_release);
    }
    wake_.notify_all();
  }

 private:
  struct Entry {
    ros::CallbackInterfacePtr callback;
    uint64_t owner_id;
  };

  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  std::recursive_mutex call_mutex_;  // held while callbacks run (removeByID waits on it)
  std::mutex mutex_;                 // the queue
  std::condition_variable wake_;
  std::deque<Entry> queue_;
  std::atomic<std::size_t> pending_{0};
  bool enabled_ = true;
};

}  // namespace walker_ros_utils

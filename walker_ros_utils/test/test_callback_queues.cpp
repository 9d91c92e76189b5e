// The callback queues of the state -> command loop (callback_queues.h), without a master: where
// and when callbacks run, retries, removal and shutdown.
#include <gtest/gtest.h>

#include <atomic>
#include <boost/make_shared.hpp>
#include <chrono>
#include <thread>
#include <vector>

#include "walker_ros_utils/callback_queues.h"

namespace {
using walker_ros_utils::InlineCallbackQueue;
using walker_ros_utils::PollingCallbackQueue;
using Clock = std::chrono::steady_clock;

// Records its calls; answers TryAgain for the first `busy` of them.
class Recorder : public ros::CallbackInterface {
 public:
  Recorder(std::vector<int>* log, int id, int busy = 0) : log_(log), id_(id), busy_(busy) {}
  CallResult call() override {
    ++calls;
    thread = std::this_thread::get_id();
    if (busy_ > 0) {
      --busy_;
      return TryAgain;
    }
    if (log_) log_->push_back(id_);
    return Success;
  }
  int calls = 0;
  std::thread::id thread;

 private:
  std::vector<int>* log_;
  int id_;
  int busy_;
};

// Blocks in its call until released.
class Gate : public ros::CallbackInterface {
 public:
  CallResult call() override {
    inside = true;
    while (!released) std::this_thread::yield();
    return Success;
  }
  std::atomic<bool> inside{false}, released{false};
};

TEST(InlineCallbackQueue, CallsOnTheAddingThreadBeforeAddReturns) {
  InlineCallbackQueue q;
  auto r = boost::make_shared<Recorder>(nullptr, 1);
  q.addCallback(r, 7);
  EXPECT_EQ(r->calls, 1);
  EXPECT_EQ(r->thread, std::this_thread::get_id());
}

TEST(InlineCallbackQueue, RetriesTryAgainUntilTheCallHappens) {
  InlineCallbackQueue q;
  std::vector<int> log;
  auto r = boost::make_shared<Recorder>(&log, 1, 3);
  q.addCallback(r, 7);
  EXPECT_EQ(r->calls, 4);
  EXPECT_EQ(log, std::vector<int>{1});
}

TEST(InlineCallbackQueue, DropsCallbacksAfterDisable) {
  InlineCallbackQueue q;
  q.disable();
  auto r = boost::make_shared<Recorder>(nullptr, 1);
  q.addCallback(r, 7);
  EXPECT_EQ(r->calls, 0);
}

TEST(InlineCallbackQueue, RemoveByIdWaitsForTheCallInProgress) {
  InlineCallbackQueue q;
  auto gate = boost::make_shared<Gate>();
  std::thread caller([&] { q.addCallback(gate, 7); });
  while (!gate->inside) std::this_thread::yield();
  std::atomic<bool> removed{false};
  std::thread remover([&] {
    q.removeByID(7);
    removed = true;
  });
  // While the call runs, removeByID must not return (a bounded look: it can only pass wrongly).
  const auto until = Clock::now() + std::chrono::milliseconds(20);
  while (Clock::now() < until) ASSERT_FALSE(removed);
  gate->released = true;
  caller.join();
  remover.join();
  EXPECT_TRUE(removed);
}

TEST(PollingCallbackQueue, CallsQueuedCallbacksInOrderOnTheServingThread) {
  PollingCallbackQueue q;
  std::vector<int> log;
  auto a = boost::make_shared<Recorder>(&log, 1), b = boost::make_shared<Recorder>(&log, 2);
  q.addCallback(a, 7);
  q.addCallback(b, 8);
  EXPECT_TRUE(log.empty()) << "nothing runs before the queue is served";
  EXPECT_FALSE(q.empty());
  EXPECT_EQ(q.callAvailable(Clock::now()), 2);
  EXPECT_EQ(log, (std::vector<int>{1, 2}));
  EXPECT_EQ(a->thread, std::this_thread::get_id());
  EXPECT_TRUE(q.empty());
}

TEST(PollingCallbackQueue, ReturnsAtTheDeadlineWhenNothingComes) {
  PollingCallbackQueue q;
  const auto deadline = Clock::now() + std::chrono::milliseconds(5);
  EXPECT_EQ(q.callAvailable(deadline, std::chrono::milliseconds(2)), 0);
  EXPECT_GE(Clock::now(), deadline);
}

// A sleeping server and a spinning one both take a callback added from another thread.
TEST(PollingCallbackQueue, WakesForACallbackFromAnotherThread) {
  for (const auto spin : {Clock::duration::zero(), Clock::duration(std::chrono::seconds(30))}) {
    PollingCallbackQueue q;
    std::vector<int> log;
    auto r = boost::make_shared<Recorder>(&log, 1);
    std::thread producer([&] { q.addCallback(r, 7); });
    int called = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (called == 0 && Clock::now() < deadline) called = q.callAvailable(deadline, spin);
    producer.join();
    EXPECT_EQ(called, 1);
    EXPECT_LT(Clock::now(), deadline);
    EXPECT_EQ(log, std::vector<int>{1});
  }
}

TEST(PollingCallbackQueue, KeepsTryAgainAndWhatFollowsInOrder) {
  PollingCallbackQueue q;
  std::vector<int> log;
  q.addCallback(boost::make_shared<Recorder>(&log, 1), 7);
  q.addCallback(boost::make_shared<Recorder>(&log, 2, 1), 8);
  q.addCallback(boost::make_shared<Recorder>(&log, 3), 9);
  EXPECT_EQ(q.callAvailable(Clock::now()), 1);
  EXPECT_EQ(log, std::vector<int>{1});
  q.addCallback(boost::make_shared<Recorder>(&log, 4), 10);
  EXPECT_EQ(q.callAvailable(Clock::now()), 3);
  EXPECT_EQ(log, (std::vector<int>{1, 2, 3, 4}));
}

TEST(PollingCallbackQueue, RemoveByIdDropsOnlyThatOwner) {
  PollingCallbackQueue q;
  std::vector<int> log;
  q.addCallback(boost::make_shared<Recorder>(&log, 1), 7);
  q.addCallback(boost::make_shared<Recorder>(&log, 2), 8);
  q.addCallback(boost::make_shared<Recorder>(&log, 3), 7);
  q.removeByID(7);
  EXPECT_EQ(q.callAvailable(Clock::now()), 1);
  EXPECT_EQ(log, std::vector<int>{2});
}

TEST(PollingCallbackQueue, DisableWakesTheServerAndDropsCallbacks) {
  PollingCallbackQueue q;
  std::atomic<bool> returned{false};
  std::thread server([&] {
    q.callAvailable(Clock::now() + std::chrono::seconds(60));
    returned = true;
  });
  q.disable();
  server.join();
  EXPECT_TRUE(returned);
  auto r = boost::make_shared<Recorder>(nullptr, 1);
  q.addCallback(r, 7);
  EXPECT_EQ(q.callAvailable(Clock::now()), 0);
  EXPECT_EQ(r->calls, 0);
}
}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

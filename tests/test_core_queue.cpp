#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <thread>
#include <vector>

#include <hammer/hammer.hpp>

#include "support/tiny_pairs.hpp"

using namespace HAMMER;
using namespace HAMMER::testing;

namespace {

// A pair whose inverse model blocks until the test opens the gate.
struct Gate {
  std::promise<void> entered;
  std::shared_future<void> open;
  std::atomic<bool> first{true};
  std::atomic<int> runs{0};
};

void registerGated(Core& core, Gate& gate) {
  core.registerPair(SimpleInverseModel::make("gated", StringVector{},
                                             [&gate](const State::KPtr&, const State::KPtr&) {
                                               if (gate.first.exchange(false)) {
                                                 gate.entered.set_value();
                                                 gate.open.wait();
                                               }
                                               ++gate.runs;
                                               return Signals::make();
                                             }),
                    SimpleForwardModel::make("f", [](const Signals::KPtr&) { return State::make(); }));
  core.setConfidenceFunction([](const std::string&, const State&, const State&) { return 1.0; });
}

}  // namespace

TEST(CoreQueue, UpdateQueuesAndReturns) {
  CoreOptions options;
  options.queueCapacity = 8;
  Core core(options);
  Gate gate;
  std::promise<void> opener;
  gate.open = opener.get_future().share();
  registerGated(core, gate);
  core.update(State::make());
  gate.entered.get_future().wait();                        // the driver runs step 0 and is held inside it
  for (int i = 0; i < 5; ++i) core.update(State::make());  // returns at once: queued
  EXPECT_EQ(core.pending(), 6u);
  EXPECT_EQ(core.completedSteps(), 0u);
  opener.set_value();
  core.wait();
  EXPECT_EQ(gate.runs.load(), 6);
  EXPECT_EQ(core.pending(), 0u);
  EXPECT_EQ(core.confidence("gated"), 5.0);
}

TEST(CoreQueue, KeepLatestDropsOldestAndCounts) {
  CoreOptions options;
  options.queueCapacity = 3;
  options.overflow = OverflowPolicy::KeepLatest;
  Core core(options);
  Gate gate;
  std::promise<void> opener;
  gate.open = opener.get_future().share();
  registerGated(core, gate);
  core.update(State::make());
  gate.entered.get_future().wait();
  for (int i = 0; i < 10; ++i) core.update(State::make());  // 3 fit, 7 dropped
  EXPECT_EQ(core.droppedSteps(), 7u);
  opener.set_value();
  core.wait();
  EXPECT_EQ(gate.runs.load(), 4);
  EXPECT_EQ(core.completedSteps(), 4u);
}

TEST(CoreQueue, BlockPolicyLosesNothing) {
  CoreOptions options;
  options.queueCapacity = 2;
  options.threads = 2;
  Core core(options);
  Gate gate;
  std::promise<void> opener;
  gate.open = opener.get_future().share();
  registerGated(core, gate);
  core.update(State::make());
  gate.entered.get_future().wait();
  core.update(State::make());
  core.update(State::make());  // the queue is full now
  std::promise<void> producerDone;
  std::thread producer([&] {
    for (int i = 0; i < 20; ++i) core.update(State::make());  // blocks until room frees up
    producerDone.set_value();
  });
  auto done = producerDone.get_future();
  EXPECT_EQ(done.wait_for(std::chrono::milliseconds(0)), std::future_status::timeout);
  opener.set_value();
  done.wait();
  producer.join();
  core.wait();
  EXPECT_EQ(gate.runs.load(), 23);
  EXPECT_EQ(core.droppedSteps(), 0u);
}

TEST(CoreQueue, StepsRunInOrder) {
  Core core(CoreOptions{2});
  std::vector<double> seen;
  core.registerPair(SimpleInverseModel::make("order", StringVector{"a0"},
                                             [&](const State::KPtr& current, const State::KPtr&) {
                                               seen.push_back(current->get<double>("a0"));
                                               return Signals::make();
                                             }),
                    SimpleForwardModel::make("f", [](const Signals::KPtr&) {
                      State::Ptr p = State::make();
                      p->put<double>("a0", 0.0);
                      return p;
                    }));
  core.setConfidenceFunction(absoluteErrorConfidence);
  std::vector<double> expected;
  for (std::size_t t = 0; t < 500; ++t) {
    State::Ptr s = State::make();
    s->put<double>("a0", static_cast<double>(t));
    expected.push_back(static_cast<double>(t));
    if (t % 7 == 0) {
      core.step(s);
    } else {
      core.update(s);
    }
  }
  core.wait();
  EXPECT_EQ(seen, expected);
}

TEST(CoreQueue, RegisterPairWaitsForQueuedSteps) {
  Core core(CoreOptions{2});
  registerTinyPair(core, tinySpec(0));
  core.setConfidenceFunction([](const std::string&, const State&, const State&) { return 1.0; });
  for (std::size_t t = 0; t < 100; ++t) core.update(makeState(t));
  registerTinyPair(core, tinySpec(1));  // waits until the 100 steps are done
  EXPECT_EQ(core.completedSteps(), 100u);
  EXPECT_EQ(core.confidence("pair0"), 99.0);
  EXPECT_EQ(core.confidence("pair1"), 0.0);
}

// The loop over whole jobs (ParallelLoop.h): every item once, the caller's
// callbacks on the calling thread only, the first failure carried out.
#include "dmat/Cancellation.h"
#include "dmat/ParallelLoop.h"
#include "dmat/Threads.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace dmat;

namespace
{
constexpr std::size_t kItems = 40;
}

TEST(ParallelLoop, EveryItemRunsOnceAndTheCallbacksStayOnTheCallingThread)
{
  for (int requested : {1, 2, 3})
  {
    ScopedThreadCount threads(requested);
    const std::thread::id caller = std::this_thread::get_id();
    const int count = parallelLoopThreads(kItems);
    EXPECT_EQ(count, resolveThreadCount(requested));
    EXPECT_EQ(parallelLoopThreads(1), 1);
    EXPECT_EQ(parallelLoopThreads(0), 1);
    std::vector<std::atomic<int>> runs(kItems);
    std::vector<std::size_t> order;
    std::mutex orderLock;
    std::vector<std::size_t> doneCounts;
    std::atomic<int> polledElsewhere{0}, doneElsewhere{0}, badThread{0};
    parallelLoop(
      kItems,
      [&](int thread, std::size_t n, const std::function<bool()>& stop) {
        if (thread < 0 || thread >= count)
        {
          ++badThread;
        }
        EXPECT_FALSE(stop());
        ++runs[n];
        const std::lock_guard<std::mutex> lock(orderLock);
        order.push_back(n);
      },
      [&](std::size_t done) {
        if (std::this_thread::get_id() != caller)
        {
          ++doneElsewhere;
        }
        doneCounts.push_back(done);
      },
      [&]() {
        if (std::this_thread::get_id() != caller)
        {
          ++polledElsewhere;
        }
        return false;
      });
    for (std::size_t n = 0; n < kItems; ++n)
    {
      EXPECT_EQ(runs[n].load(), 1) << "item " << n << ", " << requested << " threads";
    }
    EXPECT_EQ(badThread.load(), 0);
    EXPECT_EQ(polledElsewhere.load(), 0);
    EXPECT_EQ(doneElsewhere.load(), 0);
    // The calling thread's done counts rise and end at most at kItems (it
    // may have run no item at all: the others can take them all).
    for (std::size_t i = 1; i < doneCounts.size(); ++i)
    {
      EXPECT_LT(doneCounts[i - 1], doneCounts[i]);
    }
    EXPECT_LE(doneCounts.empty() ? 0 : doneCounts.back(), kItems);
    if (count == 1)
    {
      // On one thread: in order, every item reported.
      for (std::size_t n = 0; n < kItems; ++n)
      {
        EXPECT_EQ(order[n], n);
      }
      EXPECT_EQ(doneCounts.size(), kItems);
    }
  }
}

TEST(ParallelLoop, TheFailureOfTheSmallestItemIsRethrownAndStopsTheOthers)
{
  for (int requested : {1, 2})
  {
    ScopedThreadCount threads(requested);
    std::atomic<int> started{0};
    std::atomic<bool> threeFailed{false};
    try
    {
      parallelLoop(kItems, [&](int, std::size_t n, const std::function<bool()>& stop) {
        ++started;
        if (n == 3)
        {
          threeFailed = true;
          throw std::invalid_argument("item 3");
        }
        if (n == 5)
        {
          // Fails after item 3 (on another thread), still running when
          // the loop stops: item 3's failure is the one rethrown.
          const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
          while (!threeFailed && std::chrono::steady_clock::now() < until)
          {
            std::this_thread::yield();
          }
          throw std::invalid_argument("item 5");
        }
        // The others end early once an item failed.
        for (int spin = 0; spin < 100000 && !stop(); ++spin)
        {
          std::this_thread::yield();
        }
        if (stop())
        {
          throw FitCancelled();
        }
      });
      ADD_FAILURE() << "no exception, " << requested << " threads";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_STREQ(e.what(), "item 3") << requested << " threads";
    }
    // Items not started when item 3 failed are skipped.
    EXPECT_LT(started.load(), static_cast<int>(kItems));
  }
}

TEST(ParallelLoop, ACancellationOfTheCallerEndsTheLoopWithFitCancelled)
{
  for (int requested : {1, 2})
  {
    ScopedThreadCount threads(requested);
    // Every item waits for the cancellation, which comes at the caller's
    // fifth poll (its own item polls): no item starts after it.
    std::atomic<int> started{0};
    int polls = 0;
    EXPECT_THROW(parallelLoop(
                   kItems,
                   [&](int, std::size_t, const std::function<bool()>& stop) {
                     ++started;
                     const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
                     while (!stop() && std::chrono::steady_clock::now() < until)
                     {
                       std::this_thread::sleep_for(std::chrono::milliseconds(1));
                     }
                     throw FitCancelled();
                   },
                   {}, [&]() { return ++polls > 4; }),
      FitCancelled);
    EXPECT_EQ(polls, 5);
    EXPECT_LE(started.load(), parallelLoopThreads(kItems));
    // An item that throws FitCancelled itself cancels the loop too.
    EXPECT_THROW(parallelLoop(kItems,
                   [&](int, std::size_t n, const std::function<bool()>&) {
                     if (n == 7)
                     {
                       throw FitCancelled();
                     }
                   }),
      FitCancelled);
  }
}

TEST(ParallelLoop, ACallerTestThatThrowsIsRethrownNotLetOutOfTheThreads)
{
  for (int requested : {1, 2})
  {
    ScopedThreadCount threads(requested);
    // Each item waits for the caller's first poll, so the calling thread
    // takes an item (the others cannot take them all), and that poll throws.
    std::atomic<int> polls{0};
    EXPECT_THROW(parallelLoop(
                   kItems,
                   [&](int, std::size_t, const std::function<bool()>& stop) {
                     const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
                     while (polls == 0 && !stop() && std::chrono::steady_clock::now() < until)
                     {
                       std::this_thread::sleep_for(std::chrono::milliseconds(1));
                     }
                   },
                   {},
                   [&]() -> bool {
                     ++polls;
                     throw std::runtime_error("the caller's test failed");
                   }),
      std::runtime_error)
      << requested << " threads";
    EXPECT_EQ(polls.load(), 1) << requested << " threads";
  }
}

// The frame cache (CachedFrames.h): the source's surfaces and errors, each
// frame loaded once within the budget, again past it.
#include "dmat/CachedFrames.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace dmat;

namespace
{
/// Frame k: a triangle whose first vertex is (k, 0, 0), with k + 3 vertices
/// in all, so that the frames differ in content and size.
TriangleSurface frameOf(int k)
{
  TriangleSurface s;
  for (int i = 0; i <= k + 2; ++i)
  {
    s.vertices.push_back(Vec3(k, i, 0.0));
  }
  s.triangles.push_back({0, 1, 2});
  return s;
}

struct CountingSource
{
  std::vector<std::atomic<int>> loads;
  explicit CountingSource(int frames) : loads(frames) {}
  FrameSource source(int failingFrame = -1)
  {
    FrameSource s;
    s.frameCount = static_cast<int>(loads.size());
    s.load = [this, failingFrame](int k) {
      if (k < 0 || k >= static_cast<int>(loads.size()))
      {
        throw std::out_of_range("no frame " + std::to_string(k));
      }
      ++loads[k];
      if (k == failingFrame && loads[k] == 1)
      {
        throw std::runtime_error("frame " + std::to_string(k) + " is bad");
      }
      return frameOf(k);
    };
    s.names = {"a.obj"};
    return s;
  }
};

void expectSame(const TriangleSurface& a, const TriangleSurface& b)
{
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
  {
    EXPECT_EQ(a.vertices[i], b.vertices[i]);
  }
  EXPECT_EQ(a.triangles, b.triangles);
}
} // namespace

TEST(CachedFrames, EachFrameIsLoadedOnceAndComesBackUnchanged)
{
  CountingSource counting(5);
  const FrameSource cached = cachedFrames(counting.source(), std::size_t(1) << 20);
  EXPECT_EQ(cached.frameCount, 5);
  EXPECT_EQ(cached.names, std::vector<std::string>{"a.obj"});
  for (int pass = 0; pass < 3; ++pass)
  {
    for (int k = 4; k >= 0; --k)
    {
      expectSame(cached.load(k), frameOf(k));
    }
  }
  for (int k = 0; k < 5; ++k)
  {
    EXPECT_EQ(counting.loads[k], 1) << "frame " << k;
  }
}

TEST(CachedFrames, FramesPastTheBudgetAreLoadedEachTime)
{
  CountingSource counting(3);
  // Room for frames 0 and 1 (the first two loaded), not for 2 as well.
  const std::size_t budget = surfaceBytes(frameOf(0)) + surfaceBytes(frameOf(1));
  EXPECT_EQ(surfaceBytes(frameOf(1)), 4 * sizeof(Vec3) + sizeof(Triangle));
  const FrameSource cached = cachedFrames(counting.source(), budget);
  for (int pass = 0; pass < 4; ++pass)
  {
    for (int k = 0; k < 3; ++k)
    {
      expectSame(cached.load(k), frameOf(k));
    }
  }
  EXPECT_EQ(counting.loads[0], 1);
  EXPECT_EQ(counting.loads[1], 1);
  EXPECT_EQ(counting.loads[2], 4);
  // No budget: nothing is kept.
  CountingSource uncached(2);
  const FrameSource none = cachedFrames(uncached.source(), 0);
  none.load(1);
  none.load(1);
  EXPECT_EQ(uncached.loads[1], 2);
}

TEST(CachedFrames, ALoadThatThrowsKeepsNothingAndTheErrorsAreTheSources)
{
  CountingSource counting(3);
  const FrameSource cached = cachedFrames(counting.source(1), std::size_t(1) << 20);
  EXPECT_THROW(
    {
      try
      {
        cached.load(1);
      }
      catch (const std::runtime_error& e)
      {
        EXPECT_STREQ(e.what(), "frame 1 is bad");
        throw;
      }
    },
    std::runtime_error);
  expectSame(cached.load(1), frameOf(1)); // loaded again, and now kept
  expectSame(cached.load(1), frameOf(1));
  EXPECT_EQ(counting.loads[1], 2);
  EXPECT_THROW(cached.load(3), std::out_of_range);
  EXPECT_THROW(cached.load(-1), std::out_of_range);
}

TEST(CachedFrames, ThreadsLoadingAtOnceGetTheirOwnFrames)
{
  CountingSource counting(16);
  const FrameSource cached = cachedFrames(counting.source(), std::size_t(1) << 20);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
  {
    threads.emplace_back([&, t]() {
      for (int pass = 0; pass < 20; ++pass)
      {
        for (int k = 0; k < 16; ++k)
        {
          const int frame = (k + 5 * t) % 16;
          const TriangleSurface s = cached.load(frame);
          if (s.vertices.size() != static_cast<std::size_t>(frame + 3) ||
            s.vertices[0] != Vec3(frame, 0.0, 0.0))
          {
            ++wrong;
          }
        }
      }
    });
  }
  for (std::thread& t : threads)
  {
    t.join();
  }
  EXPECT_EQ(wrong, 0);
  for (int k = 0; k < 16; ++k)
  {
    // Two threads may both load a frame not yet kept; no more than one each.
    EXPECT_GE(counting.loads[k], 1);
    EXPECT_LE(counting.loads[k], 4);
  }
}

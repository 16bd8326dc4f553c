// The thread count (Threads.h): clamped to the cores, and results that do
// not depend on it, bit for bit.
#include "TestSupport.h"
#include "dmat/Cancellation.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/Refinement.h"
#include "dmat/SequenceFitter.h"
#include "dmat/Threads.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace dmat;

namespace
{
/// Runs `f` with exactly `threads` OpenMP threads (not clamped: 3 threads
/// even on 2 cores), restoring the count after.
template <class F>
auto withThreads(int threads, F f)
{
#ifdef _OPENMP
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto result = f();
  omp_set_num_threads(before);
  return result;
#else
  (void)threads;
  return f();
#endif
}

void expectBitwiseEqual(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const char* what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    ASSERT_EQ(a[i].x(), b[i].x()) << what << " " << i;
    ASSERT_EQ(a[i].y(), b[i].y()) << what << " " << i;
    ASSERT_EQ(a[i].z(), b[i].z()) << what << " " << i;
  }
}
/// A capsule turning and rising a little over `count` frames.
std::vector<TriangleSurface> capsuleFrames(int count)
{
  const TriangleSurface s =
    dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, 24, 48);
  std::vector<TriangleSurface> frames;
  for (int k = 0; k < count; ++k)
  {
    frames.push_back(dmat_test::movedRigidly(s, dmat_test::rotationAbout(Vec3(0, 1, 0), 0.1 * k),
      Vec3(0, 0.05 * k, 0)));
  }
  return frames;
}

/// Three spheres on the capsule's axis joined by two cones.
MedialMesh capsuleReference()
{
  MedialMesh reference;
  reference.centers = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  reference.radii = {0.45, 0.4, 0.28};
  reference.edges = {{0, 1}, {1, 2}};
  return reference;
}
} // namespace

TEST(Threads, ZeroMeansAllCoresAndMoreIsClamped)
{
  const int cores = availableCores();
  ASSERT_GE(cores, 1);
  EXPECT_EQ(resolveThreadCount(0), cores);
  EXPECT_EQ(resolveThreadCount(1), 1);
  EXPECT_EQ(resolveThreadCount(cores), cores);
  EXPECT_EQ(resolveThreadCount(cores + 7), cores);
  EXPECT_EQ(resolveThreadCount(100000), cores);
  EXPECT_THROW(resolveThreadCount(-2), std::invalid_argument);
  EXPECT_THROW(applyThreadCount(-5), std::invalid_argument);
}

#ifdef _OPENMP
// OMP_NUM_THREADS=100000 made libgomp crash at the first parallel loop: the
// environment's count is clamped to the cores before any loop runs.
TEST(Threads, TheEnvironmentsCountIsClampedToTheCores)
{
  const int cores = availableCores();
  omp_set_num_threads(100000); // what OMP_NUM_THREADS=100000 sets
  const ThreadChoice choice = applyThreadCount(kThreadsFromEnvironment);
  EXPECT_EQ(choice.threads, cores);
  EXPECT_EQ(choice.requested, 100000);
  EXPECT_TRUE(choice.clamped);
  EXPECT_EQ(choice.note, "OMP_NUM_THREADS asks for 100000 threads, more than the " +
      std::to_string(cores) + " cores: using " + std::to_string(cores));
  EXPECT_EQ(omp_get_max_threads(), cores);
  int team = 0;
#pragma omp parallel
  {
#pragma omp single
    team = omp_get_num_threads();
  }
  EXPECT_LE(team, cores);

  const ThreadChoice one = applyThreadCount(1);
  EXPECT_EQ(one.threads, 1);
  EXPECT_FALSE(one.clamped);
  EXPECT_TRUE(one.note.empty());
  EXPECT_EQ(omp_get_max_threads(), 1);
  omp_set_num_threads(cores);
}

// A filter inside ParaView sets its count for its own work only: the count
// before is back when the scope ends, and the clamp note is the same as
// applyThreadCount's.
TEST(Threads, AScopedCountIsUndoneWhenItsScopeEnds)
{
  const int cores = availableCores();
  omp_set_num_threads(3);
  {
    ScopedThreadCount scoped(1);
    EXPECT_EQ(scoped.choice().threads, 1);
    EXPECT_EQ(omp_get_max_threads(), 1);
  }
  EXPECT_EQ(omp_get_max_threads(), 3);
  {
    ScopedThreadCount scoped(cores + 5);
    EXPECT_EQ(scoped.choice().threads, cores);
    EXPECT_TRUE(scoped.choice().clamped);
    EXPECT_EQ(scoped.choice().note, std::to_string(cores + 5) +
        " threads were asked for, more than the " + std::to_string(cores) + " cores: using " +
        std::to_string(cores));
    EXPECT_EQ(omp_get_max_threads(), cores);
  }
  EXPECT_EQ(omp_get_max_threads(), 3);
  EXPECT_THROW(ScopedThreadCount(-2), std::invalid_argument);
  EXPECT_EQ(omp_get_max_threads(), 3);
  omp_set_num_threads(cores);
}
#endif

TEST(Threads, ARequestOutsideItsRangeIsNamed)
{
  EXPECT_EQ(threadCountError("NumberOfThreads", kThreadsFromEnvironment), "");
  EXPECT_EQ(threadCountError("NumberOfThreads", 0), "");
  EXPECT_EQ(threadCountError("NumberOfThreads", 64), "");
  EXPECT_EQ(threadCountError("NumberOfThreads", -2),
    "NumberOfThreads must be -1 (OMP_NUM_THREADS, or all cores), 0 (all cores) or a positive "
    "count, got -2");
}

// Results identical for 1, 2 and 3 threads: the fit and the medial axis
// transform, compared bit for bit.
TEST(Threads, TheFitIsBitwiseTheSameForAnyThreadCount)
{
  const std::vector<TriangleSurface> frames = capsuleFrames(3);
  const MedialMesh reference = capsuleReference();
  const auto fit = [&]() { return fitSequence(framesInMemory(frames), reference, 0, FitParameters()); };
  const SequenceResult one = withThreads(1, fit);
  for (int threads : {2, 3})
  {
    const SequenceResult other = withThreads(threads, fit);
    ASSERT_EQ(other.frames.size(), one.frames.size());
    for (std::size_t k = 0; k < one.frames.size(); ++k)
    {
      expectBitwiseEqual(other.frames[k].centers, one.frames[k].centers, "centres");
      EXPECT_EQ(other.frames[k].radii, one.frames[k].radii) << threads << " threads, frame " << k;
      EXPECT_EQ(other.frames[k].vertexErrors, one.frames[k].vertexErrors) << threads << " threads";
      EXPECT_EQ(other.frames[k].energy, one.frames[k].energy) << threads << " threads";
    }
  }
}

TEST(Threads, TheMedialAxisTransformIsBitwiseTheSameForAnyThreadCount)
{
  const TriangleSurface s =
    dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, 12, 24);
  MedialAxisParameters parameters;
  parameters.targetSpheres = 20;
  const auto transform = [&]() { return medialAxisTransform(s, parameters).mesh; };
  const MedialMesh one = withThreads(1, transform);
  for (int threads : {2, 3})
  {
    const MedialMesh other = withThreads(threads, transform);
    expectBitwiseEqual(other.centers, one.centers, "centres");
    EXPECT_EQ(other.radii, one.radii) << threads << " threads";
    EXPECT_EQ(other.edges, one.edges) << threads << " threads";
    EXPECT_EQ(other.triangles, one.triangles) << threads << " threads";
  }
}

// The refinement refits its frames side by side, one fit per thread: the
// same spheres, errors and energies as on one thread.
TEST(Threads, TheRefinementsFramesSideBySideGiveTheSameFitForAnyThreadCount)
{
  const std::vector<TriangleSurface> frames = capsuleFrames(5);
  const MedialMesh reference = capsuleReference();
  RefinementTarget placement;
  placement.sequencePlacedSpheres = 4;
  const auto refine = [&]() {
    return fitSequenceToTarget(framesInMemory(frames), reference, 2, FitParameters(), placement);
  };
  const RefinedSequence one = withThreads(1, refine);
  ASSERT_EQ(one.placedSpheres, 4);
  for (int threads : {2, 3})
  {
    const RefinedSequence other = withThreads(threads, refine);
    EXPECT_EQ(other.reference.edges, one.reference.edges) << threads << " threads";
    ASSERT_EQ(other.fit.frames.size(), one.fit.frames.size());
    for (std::size_t k = 0; k < one.fit.frames.size(); ++k)
    {
      EXPECT_EQ(other.fit.frames[k].frame, static_cast<int>(k));
      expectBitwiseEqual(other.fit.frames[k].centers, one.fit.frames[k].centers, "centres");
      EXPECT_EQ(other.fit.frames[k].radii, one.fit.frames[k].radii) << threads << " threads";
      EXPECT_EQ(other.fit.frames[k].vertexErrors, one.fit.frames[k].vertexErrors);
      EXPECT_EQ(other.fit.frames[k].energy, one.fit.frames[k].energy) << threads << " threads";
    }
  }
}

// Several sphere counts in one call share the Voronoi step: each result is
// the one transform of that count, bit for bit.
TEST(Threads, TheTransformsAtSeveralCountsAreEachTheTransformOfThatCount)
{
  const TriangleSurface s =
    dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, 12, 24);
  MedialAxisParameters parameters;
  const std::vector<MedialAxisResult> both = medialAxisTransforms(s, parameters, {12, 20});
  ASSERT_EQ(both.size(), 2u);
  for (int t = 0; t < 2; ++t)
  {
    parameters.targetSpheres = t == 0 ? 12 : 20;
    const MedialAxisResult alone = medialAxisTransform(s, parameters);
    expectBitwiseEqual(both[t].mesh.centers, alone.mesh.centers, "centres");
    EXPECT_EQ(both[t].mesh.radii, alone.mesh.radii) << parameters.targetSpheres;
    EXPECT_EQ(both[t].mesh.edges, alone.mesh.edges) << parameters.targetSpheres;
    EXPECT_EQ(both[t].mesh.triangles, alone.mesh.triangles) << parameters.targetSpheres;
    EXPECT_EQ(both[t].meanError, alone.meanError);
    EXPECT_EQ(both[t].contactWeight, alone.contactWeight);
  }
  EXPECT_NE(both[0].mesh.sphereCount(), both[1].mesh.sphereCount());
  EXPECT_THROW(medialAxisTransforms(s, parameters, {}), std::invalid_argument);
  EXPECT_THROW(medialAxisTransforms(s, parameters, {12, 1}), std::invalid_argument);
  // Its own count is not one of them.
  parameters.targetSpheres = 0;
  EXPECT_EQ(medialAxisTransforms(s, parameters, {12}).front().mesh.radii, both[0].mesh.radii);
}

// A cancellation while the frames are refitted side by side ends the
// refinement with FitCancelled, and the callbacks (a VTK filter's progress
// and abort test) are only ever called on the calling thread.
TEST(Threads, TheRefinementsCallbacksStayOnTheCallingThreadAndCancelTheRefits)
{
  const std::vector<TriangleSurface> frames = capsuleFrames(6);
  const MedialMesh reference = capsuleReference();
  RefinementTarget placement;
  placement.sequencePlacedSpheres = 4;
  for (int threads : {1, 2})
  {
    const std::thread::id caller = std::this_thread::get_id();
    int elsewhere = 0, refitProgress = 0;
    bool refining = false, cancelNow = false;
    SequenceCallbacks callbacks;
    callbacks.progress = [&](double, const std::string& message) {
      elsewhere += std::this_thread::get_id() != caller ? 1 : 0;
      refining = refining || message.rfind("refining", 0) == 0;
      refitProgress += refining && message.find(" of ") != std::string::npos ? 1 : 0;
    };
    callbacks.cancelled = [&]() {
      elsewhere += std::this_thread::get_id() != caller ? 1 : 0;
      return cancelNow;
    };
    // Uncancelled: every refit reports on the calling thread.
    withThreads(threads, [&]() {
      return fitSequenceToTarget(
        framesInMemory(frames), reference, 0, FitParameters(), placement, callbacks);
    });
    EXPECT_EQ(elsewhere, 0) << threads << " threads";
    EXPECT_GT(refitProgress, 0) << threads << " threads";
    // Cancelled once the first refit starts.
    refining = false;
    callbacks.progress = [&](double, const std::string& message) {
      elsewhere += std::this_thread::get_id() != caller ? 1 : 0;
      cancelNow = cancelNow || message.rfind("refining", 0) == 0;
    };
    EXPECT_THROW(withThreads(threads,
                   [&]() {
                     return fitSequenceToTarget(framesInMemory(frames), reference, 0,
                       FitParameters(), placement, callbacks);
                   }),
      FitCancelled)
      << threads << " threads";
    EXPECT_EQ(elsewhere, 0) << threads << " threads";
  }
}

// Error-targeted refinement with one connectivity (issue 14, item 4): edge
// splits leave the envelope unchanged, the refined mesh is one connectivity
// in every frame, a reachable target is met on every frame, an unreachable
// one stops at the budget and says so.
#include "TestSupport.h"

#include "dmat/MaFile.h"
#include "dmat/MedialMesh.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"
#include "dmat/Refinement.h"
#include "dmat/SequenceFitter.h"
#include "dmat/SequencePlacement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using namespace dmat;

namespace
{
std::vector<TriangleSurface> tubeFrames()
{
  std::vector<TriangleSurface> frames;
  for (int k = 0; k < 12; ++k)
  {
    char name[64];
    std::snprintf(name, sizeof(name), "/Data/bending-tube/tube_%02d.obj", k);
    frames.push_back(readObjFile(std::string(DMAT_SOURCE_DIR) + name));
  }
  return frames;
}

MedialMesh tubeReference()
{
  return readMaFile(std::string(DMAT_SOURCE_DIR) + "/Data/bending-tube/tube_reference.ma");
}

double worstMax(const SequenceResult& fit)
{
  double worst = 0.0;
  for (const FrameResult& f : fit.frames)
  {
    worst = std::max(worst, f.errors.max);
  }
  return worst;
}
} // namespace

TEST(Refinement, SplittingAnEdgeLeavesTheEnvelopeUnchanged)
{
  // A slab side and a cone, each split off-centre: every point's distance to
  // the envelope is the same before and after (the new primitives'
  // interpolated spheres are the old ones').
  std::mt19937 rng(11);
  const MedialMesh mesh = dmat_test::randomMedialMesh(rng, 8, 3, 4);
  ASSERT_FALSE(mesh.triangles.empty());
  const auto& t = mesh.triangles.front();
  std::vector<EdgeSplit> splits = {{t[0], t[1], 0.3}};
  const MedialMesh once = splitEdges(mesh, splits);
  int slabsOverEdge = 0;
  for (const auto& tri : mesh.triangles)
  {
    int shared = 0;
    for (int v : tri)
    {
      shared += v == t[0] || v == t[1];
    }
    slabsOverEdge += shared == 2;
  }
  EXPECT_EQ(once.sphereCount(), mesh.sphereCount() + 1);
  EXPECT_EQ(once.triangles.size(), mesh.triangles.size() + slabsOverEdge);
  EXPECT_NO_THROW(validateMedialMesh(once));
  const Vec3 expected = 0.7 * mesh.centers[t[0]] + 0.3 * mesh.centers[t[1]];
  EXPECT_LT((once.centers.back() - expected).norm(), 1e-12);
  EXPECT_NEAR(once.radii.back(), 0.7 * mesh.radii[t[0]] + 0.3 * mesh.radii[t[1]], 1e-12);

  const std::vector<Vec3> points = dmat_test::randomPoints(rng, 2000, 2.0);
  const std::vector<double> before =
    envelopeDistancesBruteForce(points, mesh.centers, mesh.radii, medialPrimitives(mesh));
  const std::vector<double> after =
    envelopeDistancesBruteForce(points, once.centers, once.radii, medialPrimitives(once));
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    EXPECT_NEAR(before[i], after[i], 1e-9) << "point " << i;
  }

  // A cone of the tube's mesh; a sphere added by the first split split again.
  const MedialMesh tube = tubeReference();
  const MedialMesh twice = splitEdges(tube, {{0, 1, 0.5}, {0, 3, 0.25}});
  EXPECT_EQ(twice.sphereCount(), 5);
  EXPECT_EQ(twice.edges.size(), tube.edges.size() + 2);
  const std::vector<double> tubeBefore =
    envelopeDistancesBruteForce(points, tube.centers, tube.radii, medialPrimitives(tube));
  const std::vector<double> tubeAfter =
    envelopeDistancesBruteForce(points, twice.centers, twice.radii, medialPrimitives(twice));
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    EXPECT_NEAR(tubeBefore[i], tubeAfter[i], 1e-9) << "point " << i;
  }

  EXPECT_THROW(splitEdges(tube, {{0, 2, 0.5}}), std::invalid_argument); // no edge 0-2
  EXPECT_THROW(splitEdges(tube, {{0, 1, 0.0}}), std::invalid_argument);
  EXPECT_THROW(splitEdges(tube, {{0, 1, 1.0}}), std::invalid_argument);
}

TEST(Refinement, MeetsAReachableTargetOnEveryFrameWithOneConnectivity)
{
  // The bending tube from its 3-sphere mesh: worst max error 1.7e-2 of the
  // diagonal; a target of 1e-2 is met after a few splits.
  const std::vector<TriangleSurface> frames = tubeFrames();
  const MedialMesh reference = tubeReference();
  RefinementTarget target;
  target.maxError = 1e-2;
  target.maxSpheres = 16;
  const RefinedSequence r =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, target);
  std::printf("[ info     ] %s; spheres:", r.message.c_str());
  for (const RefinementStep& s : r.steps)
  {
    std::printf(" %d (worst max %.3e)", s.spheres, s.worstMax);
  }
  std::printf("\n");
  ASSERT_GE(r.steps.size(), 2u);
  EXPECT_GT(r.steps.front().worstMax, target.maxError); // refinement was needed
  EXPECT_TRUE(r.targetMet) << r.message;
  EXPECT_GT(r.reference.sphereCount(), reference.sphereCount());
  EXPECT_LE(r.reference.sphereCount(), target.maxSpheres);
  EXPECT_LE(worstMax(r.fit), target.maxError);
  EXPECT_NO_THROW(validateMedialMesh(r.reference));
  for (std::size_t s = 1; s < r.steps.size(); ++s)
  {
    EXPECT_GT(r.steps[s].spheres, r.steps[s - 1].spheres);
  }
  // One connectivity: every frame has the refined mesh's spheres, and its
  // errors are those of the refined mesh's primitives with the frame's spheres.
  const std::vector<Primitive> primitives = medialPrimitives(r.reference);
  ASSERT_EQ(r.fit.frames.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k)
  {
    const FrameResult& f = r.fit.frames[k];
    ASSERT_EQ(static_cast<int>(f.centers.size()), r.reference.sphereCount());
    ASSERT_EQ(static_cast<int>(f.radii.size()), r.reference.sphereCount());
    const std::vector<double> e =
      envelopeDistancesBruteForce(frames[k].vertices, f.centers, f.radii, primitives);
    double worst = 0.0;
    for (double d : e)
    {
      worst = std::max(worst, d / r.fit.referenceDiagonal);
    }
    EXPECT_NEAR(worst, f.errors.max, 1e-9) << "frame " << k;
  }
}

// After a refinement only the frames above the target are refitted; a frame
// within it keeps its fit with the new spheres on their edges, which has the
// same envelope, so its errors stay within the target (measured on
// horse-gallop, target max 1e-2: 225 spheres in 8.6 s against 234 in 33 s
// refitting every frame).
TEST(Refinement, FramesWithinTheTargetAreKeptNotRefitted)
{
  const std::vector<TriangleSurface> frames = tubeFrames();
  const MedialMesh reference = tubeReference();
  RefinementTarget target;
  target.maxError = 1e-2;
  target.maxSpheres = 16;
  const RefinedSequence kept =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, target);
  target.refitEveryFrame = true;
  const RefinedSequence all =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, target);
  ASSERT_TRUE(kept.targetMet) << kept.message;
  ASSERT_TRUE(all.targetMet) << all.message;
  int notRefitted = 0;
  for (const FrameResult& f : kept.fit.frames)
  {
    if (f.notRefitted)
    {
      ++notRefitted;
      EXPECT_LE(f.errors.max, target.maxError) << "frame " << f.frame;
      EXPECT_EQ(f.iterations, 0) << "frame " << f.frame;
      EXPECT_EQ(f.rounds, 0) << "frame " << f.frame;
    }
    else
    {
      EXPECT_GT(f.iterations, 0) << "frame " << f.frame;
    }
  }
  EXPECT_GT(notRefitted, 0); // some frame was within the target before the last refinement
  for (const FrameResult& f : all.fit.frames)
  {
    EXPECT_FALSE(f.notRefitted) << "frame " << f.frame;
  }
}

TEST(Refinement, AnUnreachableTargetStopsAtTheBudgetAndSaysSo)
{
  const std::vector<TriangleSurface> frames = tubeFrames();
  const MedialMesh reference = tubeReference();
  RefinementTarget target;
  target.maxError = 1e-6;
  target.maxSpheres = 5;
  const RefinedSequence r =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, target);
  EXPECT_FALSE(r.targetMet);
  EXPECT_LE(r.reference.sphereCount(), 5);
  EXPECT_NE(r.message.find("budget (5)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("above the target"), std::string::npos) << r.message;

  RefinementTarget bad;
  bad.maxError = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.maxError = 1e-3;
  bad.maxSpheres = 2; // below the reference mesh's 3
  EXPECT_THROW(
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, bad),
    std::invalid_argument);
}

// The spheres placed by the sequence (issue 14, item 6): from a reference
// medial mesh of N - K spheres, K more split in where the fit's squared error
// over every frame is, in rounds, each a refit of every frame.
TEST(Refinement, SpheresPlacedBySequenceGoWhereTheSequencesErrorIs)
{
  const std::vector<TriangleSurface> frames = tubeFrames();
  const MedialMesh reference = tubeReference();
  RefinementTarget placement;
  placement.sequencePlacedSpheres = 6;
  const RefinedSequence r =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, placement);
  const SequenceResult start = fitSequence(framesInMemory(frames), reference, 0, FitParameters{});
  EXPECT_EQ(r.placedSpheres, 6);
  EXPECT_EQ(r.reference.sphereCount(), reference.sphereCount() + 6);
  // Two rounds: the first splits both cones of the 3-sphere mesh (the
  // most it can), the second the rest.
  ASSERT_EQ(r.steps.size(), 1u + placement.placementRounds);
  EXPECT_GT(r.steps[1].spheres, reference.sphereCount());
  EXPECT_LT(r.steps[1].spheres, reference.sphereCount() + 6);
  EXPECT_TRUE(r.targetMet);
  EXPECT_EQ(r.message, "no target");
  EXPECT_NO_THROW(validateMedialMesh(r.reference));

  // One sphere in one round goes onto the cone with the most squared error
  // of the vertices nearest it, over every frame (brute force over the start
  // fit): the new sphere (index 3) is joined to both of its spheres.
  RefinementTarget one;
  one.sequencePlacedSpheres = 1;
  one.placementRounds = 1;
  const RefinedSequence single =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, one);
  ASSERT_EQ(single.reference.sphereCount(), 4);
  const std::vector<Primitive> primitives = medialPrimitives(reference);
  std::vector<double> score(primitives.size(), 0.0);
  for (const FrameResult& f : start.frames)
  {
    for (std::size_t i = 0; i < f.vertexErrors.size(); ++i)
    {
      score[f.vertexPrimitives[i]] += f.vertexErrors[i] * f.vertexErrors[i];
    }
  }
  int top = -1;
  for (std::size_t j = 0; j < primitives.size(); ++j)
  {
    if (primitives[j].size >= 2 && (top < 0 || score[j] > score[top]))
    {
      top = static_cast<int>(j);
    }
  }
  ASSERT_GE(top, 0);
  int joined = 0;
  for (const Edge& e : allEdges(single.reference))
  {
    const int other = e[0] == 3 ? e[1] : e[1] == 3 ? e[0] : -1;
    for (int s = 0; s < primitives[top].size && other >= 0; ++s)
    {
      joined += primitives[top].spheres[s] == other;
    }
  }
  EXPECT_EQ(joined, 2) << "the new sphere is not on the top carrier " << top;

  // One connectivity in every frame; each frame's fit no worse than before
  // (a refit starts from the previous fit with the same envelope), and the
  // sequence's squared error lower.
  double before = 0.0, after = 0.0;
  ASSERT_EQ(r.fit.frames.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k)
  {
    const FrameResult& f = r.fit.frames[k];
    ASSERT_EQ(static_cast<int>(f.centers.size()), r.reference.sphereCount());
    EXPECT_FALSE(f.notRefitted) << "frame " << k; // the placement refits every frame
    EXPECT_LE(f.errors.rms, start.frames[k].errors.rms * (1.0 + 1e-9)) << "frame " << k;
    before += start.frames[k].errors.rms * start.frames[k].errors.rms;
    after += f.errors.rms * f.errors.rms;
  }
  std::printf("[ info     ] tube from 3 spheres, 6 placed: sum of frames' rms^2 %.4e -> %.4e\n",
    before, after);
  EXPECT_LT(after, 0.8 * before);
}

TEST(Refinement, SpheresPlacedBySequenceStayWithinTheBudgetAndComeBeforeATarget)
{
  const std::vector<TriangleSurface> frames = tubeFrames();
  const MedialMesh reference = tubeReference();
  RefinementTarget small;
  small.sequencePlacedSpheres = 6;
  small.maxSpheres = 4;
  const RefinedSequence budgeted =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, small);
  EXPECT_EQ(budgeted.placedSpheres, 1);
  EXPECT_EQ(budgeted.reference.sphereCount(), 4);

  // Placed first, then refined to the target: the spheres are at least the
  // placed ones, and the target is met.
  RefinementTarget both;
  both.sequencePlacedSpheres = 2;
  both.placementRounds = 1;
  both.maxError = 1e-2;
  both.maxSpheres = 16;
  const RefinedSequence r =
    fitSequenceToTarget(framesInMemory(frames), reference, 0, FitParameters{}, both);
  EXPECT_EQ(r.placedSpheres, 2);
  ASSERT_GE(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[1].spheres, 5);
  EXPECT_TRUE(r.targetMet) << r.message;
  EXPECT_LE(worstMax(r.fit), both.maxError);

  EXPECT_EQ(sequencePlacedSpheres(200, 0.1), 20);
  EXPECT_EQ(sequencePlacedSpheres(25, 0.1), 3); // round(2.5) away from zero
  EXPECT_EQ(sequencePlacedSpheres(19, 0.5), 0); // a coarse mesh's spheres are its shape
  EXPECT_EQ(sequencePlacedSpheres(200, 0.0), 0);
  EXPECT_THROW(sequencePlacedSpheres(200, 0.6), std::invalid_argument);
  EXPECT_THROW(sequencePlacedSpheres(200, -0.1), std::invalid_argument);
  EXPECT_THROW(sequencePlacedSpheres(200, std::nan("")), std::invalid_argument);
  RefinementTarget bad;
  bad.sequencePlacedSpheres = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.sequencePlacedSpheres = 2;
  bad.placementRounds = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// The placement starts from the N - K sphere transform only where that keeps
// the N-sphere one's shape: horse-gallop frame 0 at 100 spheres loses a part
// at 90 (mean error 5.84e-3 against 3.44e-3 of the diagonal; the fit from 90
// spheres plus 10 placed was 23 % worse than from the 100-sphere transform),
// at 200 it does not at 180 (1.40e-3 against 1.33e-3).
TEST(Refinement, APlacementStartThatLostAPartOfTheShapeFallsBackToEverySphere)
{
  DMAT_REQUIRE_SHARED_DATA();
  const TriangleSurface horse = readObjFile(dmat_test::sharedDataPath("horse-gallop/0001.obj"));
  const double diagonal = boundingBoxDiagonal(horse.vertices);
  const auto meanError = [&](const MedialMesh& m) {
    return relativeErrorStats(
      envelopeDistances(horse.vertices, m.centers, m.radii, medialPrimitives(m)), diagonal)
      .mean;
  };
  MedialAxisParameters mat;
  mat.targetSpheres = 100;
  const PlacementReference coarse = placementReference(horse, mat, 0.1);
  std::printf("[ info     ] 100 spheres: 90 %.4e, 100 %.4e; 200 spheres: ", coarse.reducedError,
    coarse.fullError);
  EXPECT_TRUE(coarse.lostPart);
  EXPECT_GT(coarse.reducedError, kLostPartRatio * coarse.fullError);
  EXPECT_EQ(coarse.placedSpheres, 0);
  EXPECT_EQ(coarse.reducedSpheres, 90);
  EXPECT_EQ(coarse.mesh.sphereCount(), 100);
  EXPECT_NEAR(meanError(coarse.mesh), coarse.fullError, 1e-9);

  mat.targetSpheres = 200;
  const PlacementReference fine = placementReference(horse, mat, 0.1);
  std::printf("180 %.4e, 200 %.4e\n", fine.reducedError, fine.fullError);
  EXPECT_FALSE(fine.lostPart);
  EXPECT_LE(fine.reducedError, kLostPartRatio * fine.fullError);
  EXPECT_EQ(fine.placedSpheres, 20);
  EXPECT_EQ(fine.mesh.sphereCount(), 180);
  EXPECT_NEAR(meanError(fine.mesh), fine.reducedError, 1e-9);
  EXPECT_THROW(placementReference(horse, mat, 0.7), std::invalid_argument);
}

// The fit's footprint updates (FitParameters::footprintUpdates) and the
// starts of a frame (SphereTransfer.h): known answers, the definitions, and
// that they beat the appendix's fit on real sequences.
#include "TestSupport.h"
#include "dmat/Correspondence.h"
#include "dmat/EnvelopeQuery.h"
#include "dmat/FrameFitter.h"
#include "dmat/MaFile.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"
#include "dmat/SequenceFitter.h"
#include "dmat/SphereTransfer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

using namespace dmat;

namespace
{
/// Two capsules far apart: one medial mesh of two cones, its surface the two
/// capsule surfaces.
struct TwoCapsules
{
  MedialMesh medial;
  TriangleSurface surface;
  int firstVertexCount = 0; ///< the first capsule's vertices come first
};

TwoCapsules twoCapsules()
{
  TwoCapsules t;
  t.medial.centers = {Vec3(0, 0, 0), Vec3(2, 0.5, 0), Vec3(10, 0, 0), Vec3(10, 2, 0.5)};
  t.medial.radii = {0.6, 0.3, 0.5, 0.4};
  t.medial.edges = {{0, 1}, {2, 3}};
  const TriangleSurface a =
    dmat_test::capsuleSurface(t.medial.centers[0], 0.6, t.medial.centers[1], 0.3, 10, 24);
  const TriangleSurface b =
    dmat_test::capsuleSurface(t.medial.centers[2], 0.5, t.medial.centers[3], 0.4, 10, 24);
  t.surface = a;
  t.firstVertexCount = static_cast<int>(a.vertices.size());
  for (const Vec3& v : b.vertices)
  {
    t.surface.vertices.push_back(v);
  }
  for (Triangle f : b.triangles)
  {
    for (int& i : f)
    {
      i += t.firstVertexCount;
    }
    t.surface.triangles.push_back(f);
  }
  return t;
}

std::vector<TriangleSurface> readFrames(const std::string& folder, const std::string& pattern,
  int count)
{
  std::vector<TriangleSurface> frames;
  for (int k = 0; k < count; ++k)
  {
    char name[64];
    std::snprintf(name, sizeof(name), pattern.c_str(), k);
    frames.push_back(readObjFile(folder + "/" + name));
  }
  return frames;
}

/// The 9 poses of ../shared/data/cat-poses (cat-01.obj ... cat-09.obj).
std::vector<TriangleSurface> catPoses()
{
  std::vector<TriangleSurface> frames;
  for (int k = 1; k <= 9; ++k)
  {
    frames.push_back(
      readObjFile(dmat_test::sharedDataPath("cat-poses/cat-0" + std::to_string(k) + ".obj")));
  }
  return frames;
}

/// E never rises within a stage of the fit (it changes with the footprints
/// between stages): every step of energyHistory between two stageStarts.
void expectEnergyNeverRisesWithinAStage(const FrameFit& fit, const std::string& what)
{
  for (std::size_t s = 0; s < fit.stageStarts.size(); ++s)
  {
    const int begin = fit.stageStarts[s];
    const int end = s + 1 < fit.stageStarts.size() ? fit.stageStarts[s + 1]
                                                   : static_cast<int>(fit.energyHistory.size());
    for (int k = begin + 1; k < end; ++k)
    {
      EXPECT_LE(fit.energyHistory[k], fit.energyHistory[k - 1] * (1.0 + 1e-12))
        << what << ", stage " << s << " step " << k;
    }
  }
}

double sequenceMean(const SequenceResult& r)
{
  double sum = 0.0;
  for (const FrameResult& f : r.frames)
  {
    sum += f.errors.mean;
  }
  return sum / static_cast<double>(r.frames.size());
}
} // namespace

TEST(SphereTransfer, ARigidMotionOfTheSurfaceMovesEveryCentreRigidly)
{
  const TwoCapsules t = twoCapsules();
  const std::vector<Primitive> primitives = medialPrimitives(t.medial);
  const std::vector<Correspondence> correspondences = computeCorrespondences(
    t.surface.vertices, t.medial, primitives, CorrespondenceRule::SquaredDistance);
  const Mat3 q = dmat_test::rotationAbout(Vec3(0.3, -1.0, 0.4), 1.1);
  const Vec3 b(3.0, -2.0, 0.5);
  const TriangleSurface moved = dmat_test::movedRigidly(t.surface, q, b);
  const std::vector<Vec3> centers = transferredCenters(
    primitives, correspondences, t.surface.vertices, moved.vertices, t.medial.centers);
  for (int l = 0; l < t.medial.sphereCount(); ++l)
  {
    EXPECT_LT((centers[l] - (q * t.medial.centers[l] + b)).norm(), 1e-9) << "sphere " << l;
  }
}

TEST(SphereTransfer, EachPartFollowsItsOwnMotion)
{
  // The two capsules move by different rigid motions: each capsule's spheres
  // follow their own capsule, not the average motion.
  const TwoCapsules t = twoCapsules();
  const std::vector<Primitive> primitives = medialPrimitives(t.medial);
  const std::vector<Correspondence> correspondences = computeCorrespondences(
    t.surface.vertices, t.medial, primitives, CorrespondenceRule::SquaredDistance);
  const Mat3 q0 = dmat_test::rotationAbout(Vec3(0, 0, 1), 0.7);
  const Vec3 b0(0.5, 1.0, 0.0);
  const Mat3 q1 = dmat_test::rotationAbout(Vec3(1, 0, 0), -0.9);
  const Vec3 b1(-1.0, 0.0, 2.0);
  std::vector<Vec3> moved = t.surface.vertices;
  for (std::size_t i = 0; i < moved.size(); ++i)
  {
    moved[i] = static_cast<int>(i) < t.firstVertexCount ? Vec3(q0 * moved[i] + b0)
                                                        : Vec3(q1 * moved[i] + b1);
  }
  const std::vector<Vec3> centers =
    transferredCenters(primitives, correspondences, t.surface.vertices, moved, t.medial.centers);
  for (int l = 0; l < 4; ++l)
  {
    const Vec3 expected =
      l < 2 ? Vec3(q0 * t.medial.centers[l] + b0) : Vec3(q1 * t.medial.centers[l] + b1);
    EXPECT_LT((centers[l] - expected).norm(), 1e-9) << "sphere " << l;
  }
}

TEST(SphereTransfer, BadInputIsRejected)
{
  const TwoCapsules t = twoCapsules();
  const std::vector<Primitive> primitives = medialPrimitives(t.medial);
  const std::vector<Correspondence> correspondences = computeCorrespondences(
    t.surface.vertices, t.medial, primitives, CorrespondenceRule::SquaredDistance);
  std::vector<Vec3> fewer = t.surface.vertices;
  fewer.pop_back();
  EXPECT_THROW(transferredCenters(primitives, correspondences, t.surface.vertices, fewer,
                 t.medial.centers),
    std::invalid_argument);
  std::vector<Correspondence> bad = correspondences;
  bad[3].primitive = 99;
  EXPECT_THROW(transferredCenters(primitives, bad, t.surface.vertices, t.surface.vertices,
                 t.medial.centers),
    std::invalid_argument);
}

TEST(FrameCorrespondences, AreTheFootprintsOnTheEnvelopeInThePrimitivesReferenceOrientation)
{
  // By the signed rule: the primitive of the smallest signed distance (brute
  // force), its footprint, and u = R_j^T n, so that R_j u is the normal.
  std::mt19937 rng(11);
  const MedialMesh mesh = dmat_test::randomMedialMesh(rng, 30, 20, 10);
  const std::vector<Primitive> primitives = medialPrimitives(mesh);
  const std::vector<Vec3> points = dmat_test::randomPoints(rng, 400, 1.5);
  std::vector<Mat3> rotations;
  for (std::size_t j = 0; j < primitives.size(); ++j)
  {
    rotations.push_back(dmat_test::rotationAbout(dmat_test::randomPoints(rng, 1, 1.0)[0] +
        Vec3(0.01, 0, 0), 0.1 * static_cast<double>(j)));
  }
  const std::vector<Correspondence> c = frameCorrespondences(points, mesh.centers, mesh.radii,
    primitives, rotations, CorrespondenceRule::SignedDistance);
  ASSERT_EQ(c.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const PrimitiveHit hit =
      bruteForceMinSignedDistance(points[i], mesh.centers, mesh.radii, primitives);
    EXPECT_EQ(c[i].primitive, hit.primitive) << i;
    EXPECT_EQ(c[i].signedDistance, hit.footprint.signedDistance) << i;
    EXPECT_EQ(c[i].barycentric, hit.footprint.barycentric) << i;
    EXPECT_LT((rotations[hit.primitive] * c[i].normal - hit.footprint.normal).norm(), 1e-12) << i;
  }
  EXPECT_THROW(frameCorrespondences(points, mesh.centers, mesh.radii, primitives,
                 std::vector<Mat3>(2, Mat3::Identity()), CorrespondenceRule::SignedDistance),
    std::invalid_argument);
}

TEST(FootprintUpdates, EnergyNeverRisesWithinAStageAndTheBestRoundIsKept)
{
  const std::string folder = std::string(DMAT_SOURCE_DIR) + "/Data/bending-tube";
  const std::vector<TriangleSurface> frames = readFrames(folder, "tube_%02d.obj", 12);
  const MedialMesh reference = readMaFile(folder + "/tube_reference.ma");
  const std::vector<Primitive> primitives = medialPrimitives(reference);
  FitParameters parameters;
  parameters.updateTolerance = 0.0; // every round
  parameters.footprintUpdates = 6;
  FrameFitter fitter(reference, primitives,
    computeCorrespondences(frames[0].vertices, reference, primitives, parameters.correspondenceRule),
    parameters);
  const FrameFit fit = fitter.fit(frames[11].vertices, reference.centers, reference.radii);
  ASSERT_EQ(fit.rounds, 7);
  ASSERT_EQ(fit.roundErrors.size(), 7u);
  // Within each stage E never rises (it changes with the footprints between
  // stages).
  ASSERT_FALSE(fit.stageStarts.empty());
  expectEnergyNeverRisesWithinAStage(fit, "tube frame 11");
  // The kept round is the one of the lowest mean error, and the reported
  // errors are its spheres' distances to the envelope (brute force).
  const auto lowest = std::min_element(fit.roundErrors.begin(), fit.roundErrors.end());
  EXPECT_EQ(fit.keptRound, lowest - fit.roundErrors.begin());
  const std::vector<double> brute =
    envelopeDistancesBruteForce(frames[11].vertices, fit.centers, fit.radii, primitives);
  ASSERT_EQ(fit.vertexErrors.size(), brute.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < brute.size(); ++i)
  {
    EXPECT_NEAR(fit.vertexErrors[i], brute[i], 1e-12) << i;
    sum += brute[i];
  }
  EXPECT_NEAR(sum / brute.size(), *lowest, 1e-12);
  // Updating the footprints helps: the kept round is well below round 0 (the
  // reference frame's correspondences, 33 degrees of bend away).
  EXPECT_LT(*lowest, 0.8 * fit.roundErrors.front());
  EXPECT_FALSE(fit.stage2Rejected);
  for (int l = 0; l < reference.sphereCount(); ++l)
  {
    EXPECT_GE(fit.radii[l], fitter.radiusBounds()[l]);
  }
}

// A stage 2 that runs away is run again with more damping, up to three
// times (FrameFitter::runRadiiStage): every such run is one more stage in
// the energy history, and dampingRetries counts each of them (it used to
// count at most one a round: each retry restarted from stage 1's counts).
// A weak prior after the updates (0.001) on the 626-vertex tube at 200
// spheres makes stage 2 run away (measured with dmat-fit: 3 retries on
// frames 1, 2, 6 and 8).
TEST(FootprintUpdates, EveryDampingRetryIsCountedAndItsStageKeepsEnergyFalling)
{
  const std::string folder = std::string(DMAT_SOURCE_DIR) + "/Data/bending-tube";
  const std::vector<TriangleSurface> frames = readFrames(folder, "tube_%02d.obj", 12);
  MedialAxisParameters mat;
  mat.targetSpheres = 200;
  const MedialMesh reference = medialAxisTransform(frames[0], mat).mesh;
  const std::vector<Primitive> primitives = medialPrimitives(reference);
  FitParameters parameters;
  parameters.updateArapWeight = 0.001;
  FrameFitter fitter(reference, primitives,
    computeCorrespondences(frames[0].vertices, reference, primitives, parameters.correspondenceRule),
    parameters);
  int retried = 0;
  for (int k = 1; k < 12; ++k)
  {
    const std::vector<Vec3> start = transferredCenters(primitives,
      fitter.model().correspondences, frames[0].vertices, frames[k].vertices, reference.centers);
    const FrameFit fit = fitter.fit(frames[k].vertices, start, reference.radii);
    if (fit.strongPriorRefit)
    {
      continue; // the counts add both fits' work; the history is the refit's
    }
    // Round 0 runs stage 1 only (its footprints are the reference frame's);
    // every later round one stage 1 and one stage 2, plus one stage 2 a retry.
    const int stages = fit.rounds + (fit.rounds - 1) + fit.dampingRetries;
    EXPECT_EQ(static_cast<int>(fit.stageStarts.size()), stages) << "frame " << k;
    retried += fit.dampingRetries > 1;
    expectEnergyNeverRisesWithinAStage(fit, "frame " + std::to_string(k));
  }
  // Some frame's stage 2 was repeated more than once, so the count above was
  // put to the test (the old one gave 0 or 1 a round: 3 stages against 6).
  EXPECT_GT(retried, 0);
}

TEST(FootprintUpdates, TheSequenceFitBeatsTheAppendixFitOnTheBendingTube)
{
  const std::string folder = std::string(DMAT_SOURCE_DIR) + "/Data/bending-tube";
  const std::vector<TriangleSurface> frames = readFrames(folder, "tube_%02d.obj", 12);
  const MedialMesh reference = readMaFile(folder + "/tube_reference.ma");
  FitParameters appendix;
  appendix.footprintUpdates = 0;
  const SequenceResult before = fitSequence(framesInMemory(frames), reference, 0, appendix);
  const SequenceResult after = fitSequence(framesInMemory(frames), reference, 0, FitParameters{});
  // Measured: 7.95e-4 against 5.44e-4 of the diagonal.
  EXPECT_LT(sequenceMean(after), 0.8 * sequenceMean(before));
  for (const FrameResult& f : after.frames)
  {
    EXPECT_FALSE(f.stage2Rejected) << "frame " << f.frame;
    EXPECT_LT(f.errors.mean, before.frames[f.frame].errors.mean * 1.05) << "frame " << f.frame;
  }
}

// A segment of the chain started on its own (a rank fitting frames 6..11
// while another fits 0..5): frame 6 fitted independently is, bit for bit,
// the chain's frame 6 with every frame started from the carried reference
// mesh, without frames 1..5 fitted; the chain then goes on from it.
TEST(FootprintUpdates, AFrameFittedIndependentlyNeedsNoOtherFrame)
{
  const std::string folder = std::string(DMAT_SOURCE_DIR) + "/Data/bending-tube";
  const std::vector<TriangleSurface> frames = readFrames(folder, "tube_%02d.obj", 12);
  const MedialMesh reference = readMaFile(folder + "/tube_reference.ma");
  FitParameters carried;
  carried.frameStart = FrameStart::Transferred;
  const SequenceResult chain = fitSequence(framesInMemory(frames), reference, 0, carried);

  SequenceFit segment(reference, frames[0], 0, 12, carried);
  const FrameResult& six = segment.fitFrameIndependently(6, frames[6]);
  EXPECT_FALSE(segment.isFitted(0));
  EXPECT_FALSE(segment.isFitted(5));
  EXPECT_EQ(six.start, FrameStart::Transferred);
  ASSERT_EQ(six.centers.size(), chain.frames[6].centers.size());
  for (std::size_t l = 0; l < six.centers.size(); ++l)
  {
    EXPECT_EQ(six.centers[l], chain.frames[6].centers[l]) << "sphere " << l;
    EXPECT_EQ(six.radii[l], chain.frames[6].radii[l]) << "sphere " << l;
  }
  // Frame 7 chains from frame 6 (its neighbour towards the reference frame).
  const FrameResult& seven = segment.fitFrame(7, frames[7]);
  EXPECT_TRUE(std::isfinite(seven.errors.mean));
  EXPECT_LT(seven.errors.max, 2.0 * chain.frames[7].errors.max);
  // The reference frame itself is the chain's.
  SequenceFit own(reference, frames[0], 0, 12, carried);
  EXPECT_EQ(own.fitFrameIndependently(0, frames[0]).centers, chain.frames[0].centers);
}

TEST(FootprintUpdates, CatPosesFarApartFitCloseToQmatPerPose)
{
  // cat-poses is a pose set, not an animation: with the appendix's fit the
  // sequence mean is 4.9e-3 of the reference pose's diagonal (Q-MAT's mesh of
  // cat-01 as the reference), 8 of 9 stage 2s dropped. With footprint
  // updates, transferred starts and the damped stage 2: 2.3e-3 (Q-MAT run on
  // every pose independently: 2.87e-3), no drop, and below stage 1 alone.
  DMAT_REQUIRE_SHARED_DATA();
  const std::vector<TriangleSurface> frames = catPoses();
  const MedialMesh reference =
    readMaFile(dmat_test::sharedDataPath("medial/cat-poses_qmat_n200/cat-01.ma"));
  const SequenceResult full = fitSequence(framesInMemory(frames), reference, 0, FitParameters{});
  FitParameters centresOnly;
  centresOnly.optimizeRadii = false;
  const SequenceResult stage1 = fitSequence(framesInMemory(frames), reference, 0, centresOnly);
  for (const FrameResult& f : full.frames)
  {
    EXPECT_FALSE(f.stage2Rejected) << "pose " << f.frame;
    EXPECT_LT(f.errors.mean, 4.0e-3) << "pose " << f.frame;
  }
  EXPECT_LT(sequenceMean(full), 2.5e-3);
  EXPECT_LT(sequenceMean(full), sequenceMean(stage1));
}

// The weaker ARAP prior once a frame's footprints are its own
// (updateArapWeight) against one w for every round: on the cat from its
// compact pose 0, with its own 200-sphere medial mesh (measured: sequence
// mean 2.18e-3 against 2.90e-3 of the diagonal; the goal is 2.5e-3).
// Weaker still (0.003, 0.02) it lets spheres the data hardly holds drift out
// of the frame or stage 2 run away: those frames are fitted again with the
// strong prior, or from their other start (the neighbour's fit or the
// carried reference mesh) when the fit is still not clean, so that no frame
// drops stage 2 and no sphere is left outside its frame at any of these
// weights, nor with one w = 0.1 (where two spheres of pose 4 ended outside
// it, from the carried reference mesh, before such a frame was fitted from
// its other start too).
TEST(FootprintUpdates, TheWeakerPriorAfterUpdatesFitsTheCatsFarPosesCloserWithNoDrop)
{
  DMAT_REQUIRE_SHARED_DATA();
  const std::vector<TriangleSurface> frames = catPoses();
  MedialAxisParameters mat;
  mat.targetSpheres = 200;
  const MedialMesh reference = medialAxisTransform(frames[0], mat).mesh;
  std::vector<double> bounds = reference.radii;
  for (double& r : bounds)
  {
    r *= FitParameters{}.minRadiusRatio;
  }
  int strongRefits = 0, restarts = 0;
  const auto fitWith = [&](double updateWeight) {
    FitParameters p;
    p.updateArapWeight = updateWeight;
    const SequenceResult r = fitSequence(framesInMemory(frames), reference, 0, p);
    for (const FrameResult& f : r.frames)
    {
      EXPECT_FALSE(f.stage2Rejected) << "w " << updateWeight << ", pose " << f.frame;
      EXPECT_EQ(spheresOutsideFrame(frames[f.frame].vertices, f.centers, f.radii, bounds),
        std::vector<int>()) << "w " << updateWeight << ", pose " << f.frame;
      strongRefits += f.strongPriorRefit;
      restarts += f.otherStartTaken;
    }
    return sequenceMean(r);
  };
  const double weaker = fitWith(FitParameters{}.updateArapWeight);
  const double one = fitWith(FitParameters{}.arapWeight);
  EXPECT_LT(weaker, 2.5e-3);
  EXPECT_LT(weaker, 0.9 * one);
  fitWith(0.003);
  fitWith(0.02);
  // Both safeguards were needed at some weight (measured: 3 and 3).
  EXPECT_GT(strongRefits, 0);
  EXPECT_GT(restarts, 0);
}

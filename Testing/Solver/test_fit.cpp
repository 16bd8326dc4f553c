// The whole fit: energy never rises, the known answers of METHOD.md (a capsule
// on its envelope, rigid motions), radii positivity, warm starts in both
// directions, progress and cancel, and bad input.
#include "TestSupport.h"
#include "dmat/Footprint.h"
#include "dmat/FrameFitter.h"
#include "dmat/MaFile.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/SequenceFitter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace dmat;

namespace
{
const Vec3 kC0(0.0, 0.0, 0.0);
const Vec3 kC1(2.0, 0.5, 0.0);
constexpr double kR0 = 0.6;
constexpr double kR1 = 0.3;

MedialMesh capsuleMedialMesh()
{
  MedialMesh m;
  m.centers = {kC0, kC1};
  m.radii = {kR0, kR1};
  m.edges = {{0, 1}};
  return m;
}

/// A bent tube: three spheres, two cones, sampled on its envelope, then
/// deformed non-rigidly (bent further) frame by frame.
struct Tube
{
  MedialMesh medial;
  std::vector<TriangleSurface> frames;
};

Tube bendingTube(int frameCount)
{
  Tube t;
  t.medial.centers = {Vec3(-1.5, 0, 0), Vec3(0, 0, 0), Vec3(1.5, 0.3, 0)};
  t.medial.radii = {0.4, 0.5, 0.35};
  t.medial.edges = {{0, 1}, {1, 2}};
  // The surface: two capsule surfaces merged, without the vertices (and
  // triangles) of each that lie inside the other, so every vertex is on the
  // envelope of the two cones.
  const TriangleSurface parts[2] = {
    dmat_test::capsuleSurface(t.medial.centers[0], 0.4, t.medial.centers[1], 0.5, 8, 16),
    dmat_test::capsuleSurface(t.medial.centers[1], 0.5, t.medial.centers[2], 0.35, 8, 16)};
  TriangleSurface a;
  for (int part = 0; part < 2; ++part)
  {
    const int other = 1 - part;
    std::vector<int> index(parts[part].vertices.size(), -1);
    for (std::size_t i = 0; i < parts[part].vertices.size(); ++i)
    {
      const Vec3& v = parts[part].vertices[i];
      const double inside = coneFootprint(v, t.medial.centers[other], t.medial.radii[other],
        t.medial.centers[other + 1], t.medial.radii[other + 1]).signedDistance;
      if (inside > -1e-9)
      {
        index[i] = static_cast<int>(a.vertices.size());
        a.vertices.push_back(v);
      }
    }
    for (const Triangle& tri : parts[part].triangles)
    {
      if (index[tri[0]] >= 0 && index[tri[1]] >= 0 && index[tri[2]] >= 0)
      {
        a.triangles.push_back({index[tri[0]], index[tri[1]], index[tri[2]]});
      }
    }
  }
  for (int k = 0; k < frameCount; ++k)
  {
    TriangleSurface f = a;
    const double bend = 0.15 * k;
    for (Vec3& v : f.vertices)
    {
      if (v.x() > 0.0)
      {
        // Rotate the right half about the z axis through the middle sphere,
        // more the farther out: a bend with some stretch.
        const double angle = bend * std::min(1.0, v.x() / 1.5);
        v = dmat_test::rotationAbout(Vec3::UnitZ(), angle) * v * (1.0 + 0.02 * k);
      }
    }
    t.frames.push_back(f);
  }
  return t;
}

void expectNonIncreasing(const std::vector<double>& history)
{
  ASSERT_FALSE(history.empty());
  for (std::size_t k = 1; k < history.size(); ++k)
  {
    EXPECT_LE(history[k], history[k - 1] * (1.0 + 1e-12) + 1e-300) << "step " << k;
  }
}

/// E never rises within a stage (the footprints, and with them E, change
/// only between stages: FrameFit::stageStarts).
void expectNonIncreasingWithinStages(const FrameFit& fit)
{
  ASSERT_FALSE(fit.stageStarts.empty());
  ASSERT_EQ(fit.stageStarts.front(), 0);
  for (std::size_t s = 0; s < fit.stageStarts.size(); ++s)
  {
    const std::size_t begin = fit.stageStarts[s];
    const std::size_t end =
      s + 1 < fit.stageStarts.size() ? fit.stageStarts[s + 1] : fit.energyHistory.size();
    ASSERT_LT(begin, end) << "stage " << s;
    expectNonIncreasing(
      std::vector<double>(fit.energyHistory.begin() + begin, fit.energyHistory.begin() + end));
  }
}

/// The appendix's fit exactly: no footprint updates.
FitParameters appendixParameters()
{
  FitParameters p;
  p.footprintUpdates = 0;
  return p;
}
} // namespace

TEST(Fit, CapsuleOnItsEnvelopeHasZeroErrorUnderRigidMotion)
{
  const TriangleSurface surface = dmat_test::capsuleSurface(kC0, kR0, kC1, kR1, 10, 24);
  const MedialMesh medial = capsuleMedialMesh();
  std::vector<TriangleSurface> frames;
  for (int k = 0; k < 6; ++k)
  {
    frames.push_back(dmat_test::movedRigidly(surface,
      dmat_test::rotationAbout(Vec3(1.0, 2.0, -0.5), 0.25 * k), Vec3(0.3 * k, -0.1 * k, 0.05 * k)));
  }
  FitParameters parameters;
  parameters.tolerance = 1e-12;
  parameters.maxIterations = 200;
  const SequenceResult result = fitSequence(framesInMemory(frames), medial, 0, parameters);
  EXPECT_LT(result.unfittedReferenceErrors.max, 1e-12);
  for (int k = 0; k < 6; ++k)
  {
    const FrameResult& f = result.frames[k];
    EXPECT_LT(f.errors.max, 1e-7) << "frame " << k;
    // The medial mesh moved with the surface, radii unchanged.
    const Mat3 q = dmat_test::rotationAbout(Vec3(1.0, 2.0, -0.5), 0.25 * k);
    const Vec3 b(0.3 * k, -0.1 * k, 0.05 * k);
    EXPECT_LT((f.centers[0] - (q * kC0 + b)).norm(), 1e-6);
    EXPECT_LT((f.centers[1] - (q * kC1 + b)).norm(), 1e-6);
    EXPECT_NEAR(f.radii[0], kR0, 1e-6);
    EXPECT_NEAR(f.radii[1], kR1, 1e-6);
  }
}

TEST(Fit, EnergyNeverIncreases)
{
  const Tube tube = bendingTube(6);
  const std::vector<Primitive> primitives = medialPrimitives(tube.medial);
  FitParameters parameters = appendixParameters();
  parameters.tolerance = 0.0; // run every iteration of the cap
  parameters.maxIterations = 40;
  FrameFitter fitter(tube.medial, primitives,
    computeCorrespondences(tube.frames[0].vertices, tube.medial, primitives,
      CorrespondenceRule::SquaredDistance),
    parameters);
  const FrameFit fit = fitter.fit(tube.frames[5].vertices, tube.medial.centers, tube.medial.radii);
  // With tolerance 0 a stage ends only when E stops decreasing at all.
  EXPECT_GT(fit.stage1Iterations, 5);
  EXPECT_GT(fit.stage2Iterations, 5);
  ASSERT_EQ(fit.energyHistory.size(),
    2u * static_cast<std::size_t>(fit.stage1Iterations + fit.stage2Iterations));
  expectNonIncreasing(fit.energyHistory);
  EXPECT_LT(fit.energyHistory.back(), 0.5 * fit.energyHistory.front());
}

TEST(Fit, FittingBendingTubeReducesTheErrorOfTheUnfittedMesh)
{
  const Tube tube = bendingTube(6);
  const SequenceResult result = fitSequence(framesInMemory(tube.frames), tube.medial, 0, FitParameters{});
  const std::vector<Primitive> primitives = medialPrimitives(tube.medial);
  for (int k = 1; k < 6; ++k)
  {
    const ErrorStats unfitted = relativeErrorStats(
      envelopeDistances(tube.frames[k].vertices, tube.medial.centers, tube.medial.radii, primitives),
      result.referenceDiagonal);
    EXPECT_LT(result.frames[k].errors.mean, 0.5 * unfitted.mean) << "frame " << k;
    EXPECT_LT(result.frames[k].errors.max, unfitted.max) << "frame " << k;
  }
}

TEST(Fit, RadiiStayAboveTheirBoundAndTheBoundIsReported)
{
  // The target shrinks to 5% of its size: the radii want to go far below 10%
  // of their reference values.
  const Tube tube = bendingTube(1);
  TriangleSurface small = tube.frames[0];
  for (Vec3& v : small.vertices)
  {
    v *= 0.05;
  }
  const std::vector<Primitive> primitives = medialPrimitives(tube.medial);
  // The appendix's undamped stage 2 from the start (with footprint updates,
  // stage 2 waits a round and its damped steps need more rounds to get there).
  FitParameters parameters = appendixParameters();
  parameters.minRadiusRatio = 0.1;
  parameters.arapWeight = 1e-3;
  parameters.tolerance = 0.0;
  parameters.maxIterations = 30;
  FrameFitter fitter(tube.medial, primitives,
    computeCorrespondences(tube.frames[0].vertices, tube.medial, primitives,
      CorrespondenceRule::SquaredDistance),
    parameters);
  const FrameFit fit = fitter.fit(small.vertices, tube.medial.centers, tube.medial.radii);
  expectNonIncreasingWithinStages(fit);
  EXPECT_GT(fit.boundedSteps, 0);
  EXPECT_GT(fit.radiiAtBound, 0);
  for (int l = 0; l < 3; ++l)
  {
    EXPECT_GE(fit.radii[l], fitter.radiusBounds()[l]);
    EXPECT_EQ(fitter.radiusBounds()[l], 0.1 * tube.medial.radii[l]);
  }
}

TEST(Fit, FramesAreFittedForwardsAndBackwardsFromTheReference)
{
  // The appendix's fit: every frame from its neighbour's fit towards the
  // reference frame, with the reference frame's correspondences.
  const Tube tube = bendingTube(5);
  const int reference = 2;
  const FitParameters parameters = appendixParameters();
  const SequenceResult result = fitSequence(framesInMemory(tube.frames), tube.medial, reference, parameters);
  FrameFitter fitter(tube.medial, result.primitives, result.correspondences, parameters);
  const auto same = [&](int k, const FrameFit& fit) {
    EXPECT_EQ(result.frames[k].centers, fit.centers) << "frame " << k;
    EXPECT_EQ(result.frames[k].radii, fit.radii) << "frame " << k;
  };
  // Correspondences come from the reference frame.
  EXPECT_EQ(result.correspondences.size(), tube.frames[reference].vertices.size());
  same(2, fitter.fit(tube.frames[2].vertices, tube.medial.centers, tube.medial.radii));
  same(3, fitter.fit(tube.frames[3].vertices, result.frames[2].centers, result.frames[2].radii));
  same(4, fitter.fit(tube.frames[4].vertices, result.frames[3].centers, result.frames[3].radii));
  same(1, fitter.fit(tube.frames[1].vertices, result.frames[2].centers, result.frames[2].radii));
  same(0, fitter.fit(tube.frames[0].vertices, result.frames[1].centers, result.frames[1].radii));
}

TEST(Fit, ProgressReachesOneAndCancelStops)
{
  const Tube tube = bendingTube(4);
  std::vector<double> fractions;
  SequenceCallbacks callbacks;
  callbacks.progress = [&](double f, const std::string&) { fractions.push_back(f); };
  fitSequence(framesInMemory(tube.frames), tube.medial, 0, FitParameters{}, callbacks);
  ASSERT_FALSE(fractions.empty());
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
  for (std::size_t k = 1; k < fractions.size(); ++k)
  {
    EXPECT_GE(fractions[k], fractions[k - 1]);
  }
  int polls = 0;
  callbacks.cancelled = [&]() { return ++polls > 3; };
  EXPECT_THROW(fitSequence(framesInMemory(tube.frames), tube.medial, 0, FitParameters{}, callbacks),
    FitCancelled);
}

TEST(Fit, BadInputGetsAClearError)
{
  const Tube tube = bendingTube(3);
  const auto expectError = [&](std::vector<TriangleSurface> frames, const MedialMesh& medial,
                             int reference, const FitParameters& parameters, const std::string& phrase) {
    try
    {
      fitSequence(framesInMemory(frames), medial, reference, parameters);
      ADD_FAILURE() << "expected an error mentioning '" << phrase << "'";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(phrase), std::string::npos) << e.what();
    }
  };
  const FitParameters ok;
  {
    auto frames = tube.frames;
    frames[2].vertices.pop_back();
    expectError(frames, tube.medial, 0, ok, "frame 2 has");
  }
  {
    auto frames = tube.frames;
    std::swap(frames[1].triangles[0][0], frames[1].triangles[0][1]);
    expectError(frames, tube.medial, 0, ok, "frame 1 has different triangles");
  }
  {
    auto frames = tube.frames;
    frames[2].vertices[7].x() = std::numeric_limits<double>::quiet_NaN();
    expectError(frames, tube.medial, 0, ok, "frame 2: vertex 7 is not finite");
  }
  {
    auto frames = tube.frames;
    frames[0].vertices.clear();
    expectError(frames, tube.medial, 0, ok, "frame 0 has no vertices");
  }
  expectError({}, tube.medial, 0, ok, "no frames");
  expectError(tube.frames, tube.medial, 3, ok, "reference frame 3 is out of range");
  expectError(tube.frames, tube.medial, -1, ok, "reference frame -1 is out of range");
  {
    MedialMesh bad = tube.medial;
    bad.radii[1] = -0.1;
    expectError(tube.frames, bad, 0, ok, "non-positive radius");
  }
  {
    FitParameters p;
    p.arapWeight = 0.0;
    expectError(tube.frames, tube.medial, 0, p, "ARAP weight must be positive");
  }
  {
    FitParameters p;
    p.updateArapWeight = -0.01;
    expectError(tube.frames, tube.medial, 0, p, "ARAP weight after footprint updates");
  }
  {
    FitParameters p;
    p.maxIterations = 0;
    expectError(tube.frames, tube.medial, 0, p, "max iterations");
  }
  {
    FitParameters p;
    p.tolerance = -1.0;
    expectError(tube.frames, tube.medial, 0, p, "tolerance");
  }
  {
    FitParameters p;
    p.minRadiusRatio = 1.5;
    expectError(tube.frames, tube.medial, 0, p, "minimum radius ratio");
  }
}

TEST(Fit, RigidMotionOfTheHorseGivesTheReferenceFramesFitInEveryFrame)
{
  DMAT_REQUIRE_SHARED_DATA();
  const TriangleSurface surface = readObjFile(dmat_test::sharedDataPath("horse-gallop/0001.obj"));
  const MedialMesh medial =
    readMaFile(dmat_test::sharedDataPath("medial/horse-gallop_0001_qmat_n200.ma"));
  std::vector<TriangleSurface> frames{surface};
  std::vector<Mat3> rotations{Mat3::Identity()};
  std::vector<Vec3> translations{Vec3::Zero()};
  for (int k = 1; k < 4; ++k)
  {
    rotations.push_back(dmat_test::rotationAbout(Vec3(0.2, 1.0, 0.3), 0.2 * k));
    translations.push_back(Vec3(0.1 * k, 0.05 * k, -0.2 * k));
    frames.push_back(dmat_test::movedRigidly(surface, rotations.back(), translations.back()));
  }
  // Every frame from the reference mesh carried to it (a rigid motion here),
  // so that each frame's fit is the reference frame's fit moved, footprint
  // updates included; from the neighbour, a frame would continue the
  // neighbour's rounds and end nearer the optimum than the frame before.
  FitParameters parameters;
  parameters.tolerance = 1e-10;
  parameters.maxIterations = 500;
  parameters.frameStart = FrameStart::Transferred;
  const SequenceResult result = fitSequence(framesInMemory(frames), medial, 0, parameters);
  const double diagonal = result.referenceDiagonal;
  const FrameResult& first = result.frames[0];
  for (int k = 1; k < 4; ++k)
  {
    const FrameResult& f = result.frames[k];
    double worstCenter = 0.0;
    double worstRadius = 0.0;
    for (int l = 0; l < medial.sphereCount(); ++l)
    {
      worstCenter = std::max(worstCenter,
        (f.centers[l] - (rotations[k] * first.centers[l] + translations[k])).norm());
      worstRadius = std::max(worstRadius, std::abs(f.radii[l] - first.radii[l]));
    }
    EXPECT_LT(worstCenter / diagonal, 1e-5) << "frame " << k;
    EXPECT_LT(worstRadius / diagonal, 1e-5) << "frame " << k;
    EXPECT_NEAR(f.errors.mean, first.errors.mean, 1e-6) << "frame " << k;
    EXPECT_NEAR(f.errors.max, first.errors.max, 1e-5) << "frame " << k;
  }
}

TEST(Fit, TheSequenceDoesNotDependOnTheThreadCount)
{
#ifndef _OPENMP
  GTEST_SKIP() << "built without OpenMP";
#else
  const Tube tube = bendingTube(4);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const SequenceResult one = fitSequence(framesInMemory(tube.frames), tube.medial, 1, FitParameters{});
  omp_set_num_threads(2);
  const SequenceResult two = fitSequence(framesInMemory(tube.frames), tube.medial, 1, FitParameters{});
  omp_set_num_threads(threads);
  for (int k = 0; k < 4; ++k)
  {
    EXPECT_EQ(one.frames[k].centers, two.frames[k].centers);
    EXPECT_EQ(one.frames[k].radii, two.frames[k].radii);
    EXPECT_EQ(one.frames[k].vertexErrors, two.frames[k].vertexErrors);
    EXPECT_EQ(one.frames[k].energy, two.frames[k].energy);
  }
#endif
}

TEST(Fit, AVeryLargeArapWeightMovesEachPrimitiveRigidly)
{
  // With w -> infinity W_j dominates: each primitive's spheres keep their
  // reference distances, while with w = 1 the stretched tube stretches them.
  const Tube tube = bendingTube(6);
  const auto edgeStretch = [&](double weight) {
    FitParameters p;
    p.arapWeight = weight; // in every round
    p.updateArapWeight = weight;
    p.maxIterations = 200;
    const SequenceResult r = fitSequence(framesInMemory(tube.frames), tube.medial, 0, p);
    double worst = 0.0;
    for (const Edge& e : tube.medial.edges)
    {
      const double rest = (tube.medial.centers[e[0]] - tube.medial.centers[e[1]]).norm();
      const double now = (r.frames[5].centers[e[0]] - r.frames[5].centers[e[1]]).norm();
      worst = std::max(worst, std::abs(now - rest) / rest);
    }
    return worst;
  };
  const double loose = edgeStretch(1.0);
  const double rigid = edgeStretch(1e6);
  EXPECT_GT(loose, 0.02);
  EXPECT_LT(rigid, 1e-4);
}

TEST(Fit, Stage2OnACoarseSurfaceDoesNotRunAwayAndBeatsStage1)
{
  // 200 spheres on the 626-vertex Data/bending-tube, built on frame 7: many
  // slabs have few corresponding vertices, and the appendix's stage 2 once
  // inflated spheres along their tangent planes at no cost in E (radii up to
  // 5.4 on a diagonal of 4, errors of 140% of the diagonal), so such frames
  // kept stage 1's fit. With footprint updates and the damped stage 2 no
  // frame is dropped, and the radii earn their place: every frame's error is
  // below the stage-1-only fit's (measured: 1.6e-4 against 6.6e-4 of the
  // diagonal on average).
  std::vector<std::string> paths;
  for (int k = 0; k < 12; ++k)
  {
    char name[64];
    std::snprintf(name, sizeof(name), "/Data/bending-tube/tube_%02d.obj", k);
    paths.push_back(std::string(DMAT_SOURCE_DIR) + name);
  }
  std::vector<TriangleSurface> frames;
  for (const std::string& p : paths)
  {
    frames.push_back(readObjFile(p));
  }
  MedialAxisParameters mat;
  mat.targetSpheres = 200;
  const MedialMesh reference = medialAxisTransform(frames[7], mat).mesh;
  FitParameters both;
  FitParameters stage1;
  stage1.optimizeRadii = false;
  const SequenceResult withRadii = fitSequence(framesInMemory(frames), reference, 7, both);
  const SequenceResult centresOnly = fitSequence(framesInMemory(frames), reference, 7, stage1);
  int dropped = 0;
  double meanWith = 0.0, meanWithout = 0.0;
  for (int k = 0; k < 12; ++k)
  {
    const FrameResult& f = withRadii.frames[k];
    dropped += f.stage2Rejected;
    meanWith += f.errors.mean / 12.0;
    meanWithout += centresOnly.frames[k].errors.mean / 12.0;
    // Frames fitted to within 1e-5 of the diagonal either way (next to the
    // reference frame) may come out a few 1e-6 apart in either order.
    EXPECT_LT(f.errors.mean, centresOnly.frames[k].errors.mean + 1e-5) << "frame " << k;
    EXPECT_LT(f.errors.max, 0.05) << "frame " << k;
    EXPECT_FALSE(envelopeRanAway(frames[k].vertices, fittedMedialMesh(reference, f).centers,
      fittedMedialMesh(reference, f).radii)) << "frame " << k;
  }
  EXPECT_EQ(dropped, 0);
  EXPECT_LT(meanWith, meanWithout);
}

TEST(Fit, EnvelopeRanAwayKnownAnswers)
{
  const std::vector<Vec3> box = {Vec3(0, 0, 0), Vec3(1, 1, 1)}; // diagonal sqrt(3)
  EXPECT_FALSE(envelopeRanAway(box, {Vec3(0.5, 0.5, 0.5)}, {0.6}));
  EXPECT_FALSE(envelopeRanAway(box, {Vec3(0.5, 0.5, 0.5)}, {0.5 + 0.17}));
  EXPECT_TRUE(envelopeRanAway(box, {Vec3(0.5, 0.5, 0.5)}, {0.5 + 0.18}));
  EXPECT_TRUE(envelopeRanAway(box, {Vec3(0.5, 0.5, 0.5), Vec3(-0.1, 0.5, 0.5)}, {0.1, 0.1}));
}

TEST(Fit, ExtentsWhoseSquaresLeaveTheDoublesAreRefused)
{
  // The bending tube and its 3-sphere mesh scaled: at 1e-90 and 1e90 the fit
  // is the unit fit's, scaled; at 1e-160 and 1e130 (squared distances
  // underflow or near overflow) it is refused with a message (issue 11).
  const std::string dir = std::string(DMAT_SOURCE_DIR) + "/Data/bending-tube/";
  const TriangleSurface frame = readObjFile(dir + "tube_00.obj");
  const MedialMesh medial = readMaFile(dir + "tube_reference.ma");
  const SequenceResult unit = fitSequence(framesInMemory({frame}), medial, 0, FitParameters{});
  for (double scale : {1e-90, 1e90, 1e-160, 1e130})
  {
    TriangleSurface s = frame;
    for (Vec3& v : s.vertices)
    {
      v *= scale;
    }
    MedialMesh m = medial;
    for (Vec3& c : m.centers)
    {
      c *= scale;
    }
    for (double& r : m.radii)
    {
      r *= scale;
    }
    if (scale == 1e-90 || scale == 1e90)
    {
      const SequenceResult r = fitSequence(framesInMemory({s}), m, 0, FitParameters{});
      EXPECT_NEAR(r.frames[0].errors.mean, unit.frames[0].errors.mean,
        1e-6 * unit.frames[0].errors.mean) << scale;
      EXPECT_NEAR(r.frames[0].errors.rms, unit.frames[0].errors.rms,
        1e-6 * unit.frames[0].errors.rms) << scale;
      continue;
    }
    try
    {
      fitSequence(framesInMemory({s}), m, 0, FitParameters{});
      ADD_FAILURE() << "no error at scale " << scale;
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find("rescale the input"), std::string::npos) << e.what();
    }
  }
}

// dmat-fit: fit one consistent medial mesh to an animated triangle-mesh
// sequence (OBJ frames) from the command line, like TTK's standalone programs.
#include "dmat/CachedFrames.h"
#include "dmat/FileIO.h"
#include "dmat/MaFile.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/ReferenceFrameChoice.h"
#include "dmat/Refinement.h"
#include "dmat/SequencePlacement.h"
#include "dmat/SequenceFitter.h"
#include "dmat/Threads.h"
#include "dmat/UnreferencedVertices.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;

/// Parsed frames kept in memory, at most (horse-gallop's 48 take 19 MB; a
/// 539k-vertex frame 26 MB): past it, frames are parsed at each pass.
constexpr std::size_t kFrameCacheBytes = std::size_t(1) << 30;

const char* const kUsage =
  "usage: dmat-fit (--frames F1.obj F2.obj ... | --frames-dir DIR) [--medial REF.ma | --spheres N]\n"
  "                [--reference-frame K|auto] [--arap-weight W] [--update-arap-weight W]\n"
  "                [--max-iterations N] [--tolerance T] [--no-radii]\n"
  "                [--correspondence squared|signed]\n"
  "                [--out DIR] [--threads N] [--quiet]\n"
  "Fits the reference medial mesh REF.ma (Q-MAT .ma, made on frame K) to every frame;\n"
  "without --medial, the medial axis transform of frame K with N spheres (default 200).\n"
  "  --frames F...          OBJ frames in order (same vertices and faces in each)\n"
  "  --frames-dir DIR       every .obj in DIR, ordered by the digits in their names\n"
  "  --spheres N            spheres of the computed reference medial mesh (default 200)\n"
  "  --sequence-spheres F   the fraction of those N spheres placed by the sequence\n"
  "                         (default 0.1; 0: all N from the reference frame): the reference\n"
  "                         frame's medial axis transform with N - round(F N) spheres, a fit,\n"
  "                         then the rest split in where the error of all frames is, and a\n"
  "                         refit (none below 20 spheres)\n"
  "  --reference-frame K    0-based reference frame (default 0), or 'auto': the most\n"
  "                         extended pose (largest principal-axes box diagonal)\n"
  "  --arap-weight W        ARAP weight w of Eq. (8), > 0, with the reference frame's\n"
  "                         footprints (default 0.1; the appendix's fit throughout)\n"
  "  --update-arap-weight W  w once a frame's footprints are its own (after an update,\n"
  "                         or from a neighbour's fit), > 0 (default 0.01)\n"
  "  --max-iterations N     iteration cap of each stage (default 50)\n"
  "  --tolerance T          relative energy decrease that ends a stage (default 1e-6)\n"
  "  --no-radii             stage 1 only: radii stay those of the reference mesh\n"
  "  --correspondence R     'squared' (smallest E_d, the appendix) or 'signed'\n"
  "  --footprint-updates N  rounds of footprint updates per frame, at most (default 10;\n"
  "                         0: the appendix's fit, the reference frame's footprints\n"
  "                         throughout, undamped radii)\n"
  "  --update-tolerance T   a round must lower the mean error by this fraction to go on\n"
  "                         (default 0.01)\n"
  "  --update-patience N    rounds without that gain before the updates stop (default 0)\n"
  "  --iterations-per-update N  iterations of each stage in an update round (default 3)\n"
  "  --update-rule R        footprint rule of the updates: 'signed' (default) or 'squared'\n"
  "  --radius-damping D     damping of the stage-2 solve (default 0.1; 0: undamped)\n"
  "  --frame-start S        'neighbour', 'transferred' or 'better' (default): where the\n"
  "                         fit of a frame other than the reference frame starts\n"
  "  --target-error E       refine the medial mesh (one connectivity for every frame) until\n"
  "                         every frame's max error is at most E (fraction of the diagonal)\n"
  "  --target-mean E        the same for every frame's mean error\n"
  "  --max-spheres N        the sphere budget of the refinement (default: twice the start)\n"
  "  --out DIR              write frame_0000.ma ... and errors.csv to DIR (frame files of\n"
  "                         an earlier run that this run does not write are removed)\n"
  "  --threads N            threads of the parallel loops, 0 = all cores (default:\n"
  "                         OMP_NUM_THREADS or all cores; never more than the cores)\n"
  "  --quiet                print only the timing lines\n";

struct Options
{
  std::vector<std::string> frames;
  std::string medial;
  int spheres = 200;
  bool spheresGiven = false;
  double sequenceFraction = 0.1; ///< --sequence-spheres
  bool sequenceFractionGiven = false;
  std::string out;
  int referenceFrame = 0;
  bool referenceAuto = false; ///< --reference-frame auto
  int threads = dmat::kThreadsFromEnvironment;
  bool quiet = false;
  dmat::FitParameters parameters;
  dmat::RefinementTarget target;
};

[[noreturn]] void usageError(const std::string& message)
{
  throw std::invalid_argument(message + " (run dmat-fit --help for usage)");
}

double parseNumber(const std::string& flag, const std::string& text)
{
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0')
  {
    usageError(flag + " expects a number, got '" + text + "'");
  }
  return value;
}

int parseInteger(const std::string& flag, const std::string& text)
{
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < -1000000000L || value > 1000000000L)
  {
    usageError(flag + " expects an integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

/// The frames of --frames-dir in frame-number order. Refused: a folder with
/// no .obj, a name without digits among numbered ones (it would sort first
/// and silently become frame 0, the default reference frame), and two names
/// with the same number (their order would be a guess).
std::vector<std::string> objFilesIn(const std::string& dir)
{
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
  {
    usageError("--frames-dir: '" + dir + "' is not a directory");
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir, ec))
  {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    std::error_code typeError;
    if (entry.is_regular_file(typeError) && ext == ".obj")
    {
      files.push_back(entry.path().string());
    }
  }
  if (ec)
  {
    usageError("--frames-dir: cannot list '" + dir + "': " + ec.message());
  }
  if (files.empty())
  {
    usageError("--frames-dir: no .obj file in '" + dir + "'");
  }
  files = dmat::sortedNumerically(files);
  std::vector<std::string> unnumbered;
  std::map<std::string, std::string> byNumber;
  for (const std::string& file : files)
  {
    const std::optional<std::string> number = dmat::frameNumberOf(file);
    if (!number)
    {
      unnumbered.push_back(fs::path(file).filename().string());
      continue;
    }
    const auto [it, inserted] = byNumber.emplace(*number, file);
    if (!inserted)
    {
      usageError("--frames-dir: '" + fs::path(it->second).filename().string() + "' and '" +
        fs::path(file).filename().string() + "' have the same frame number " + *number +
        ": their order is ambiguous (move one out, or list the frames with --frames)");
    }
  }
  if (!unnumbered.empty() && !byNumber.empty())
  {
    usageError("--frames-dir: '" + unnumbered.front() +
      "' has no frame number in its name, unlike the other .obj files in '" + dir +
      "' (move it out, or list the frames with --frames)");
  }
  if (!unnumbered.empty() && unnumbered.size() > 1)
  {
    std::fprintf(stderr,
      "dmat-fit: note: no .obj file in '%s' has a frame number in its name: frames in "
      "alphabetical order, frame 0 = %s\n",
      dir.c_str(), unnumbered.front().c_str());
  }
  return files;
}

/// Each frame must be a readable file: checked before the fit, so a typo in
/// the last frame does not cost the whole computation.
void checkFramesExist(const std::vector<std::string>& frames)
{
  for (const std::string& frame : frames)
  {
    std::error_code ec;
    const fs::file_status status = fs::status(frame, ec);
    if (!fs::exists(status))
    {
      usageError("frame '" + frame + "' does not exist");
    }
    if (fs::is_directory(status))
    {
      usageError("frame '" + frame + "' is a folder, not an OBJ file");
    }
  }
}

/// The options of the fit and of the refinement (FitParameters,
/// RefinementTarget): true when `arg` is one of them, its value taken by
/// `value()`.
bool parseFitOption(const std::string& arg, const std::function<std::string()>& value,
  dmat::FitParameters& p, dmat::RefinementTarget& target)
{
  if (arg == "--arap-weight")
  {
    p.arapWeight = parseNumber(arg, value());
  }
  else if (arg == "--update-arap-weight")
  {
    p.updateArapWeight = parseNumber(arg, value());
  }
  else if (arg == "--max-iterations")
  {
    p.maxIterations = parseInteger(arg, value());
  }
  else if (arg == "--tolerance")
  {
    p.tolerance = parseNumber(arg, value());
  }
  else if (arg == "--no-radii")
  {
    p.optimizeRadii = false;
  }
  else if (arg == "--correspondence")
  {
    p.correspondenceRule = dmat::parseCorrespondenceRule(value());
  }
  else if (arg == "--footprint-updates")
  {
    p.footprintUpdates = parseInteger(arg, value());
  }
  else if (arg == "--iterations-per-update")
  {
    p.iterationsPerUpdate = parseInteger(arg, value());
  }
  else if (arg == "--update-patience")
  {
    p.updatePatience = parseInteger(arg, value());
  }
  else if (arg == "--update-tolerance")
  {
    p.updateTolerance = parseNumber(arg, value());
  }
  else if (arg == "--radius-damping")
  {
    p.radiusDamping = parseNumber(arg, value());
  }
  else if (arg == "--target-error")
  {
    target.maxError = parseNumber(arg, value());
  }
  else if (arg == "--target-mean")
  {
    target.meanError = parseNumber(arg, value());
  }
  else if (arg == "--max-spheres")
  {
    target.maxSpheres = parseInteger(arg, value());
  }
  else if (arg == "--update-rule")
  {
    p.updateRule = dmat::parseCorrespondenceRule(value());
  }
  else if (arg == "--frame-start")
  {
    p.frameStart = dmat::parseFrameStart(value());
  }
  else
  {
    return false;
  }
  return true;
}

Options parseOptions(int argc, char** argv)
{
  Options o;
  bool framesGiven = false;
  // A value that starts with "--" is the next option, forgotten value
  // (`--out --quiet` would otherwise make a folder named "--quiet").
  const auto value = [&](int& i) -> std::string {
    if (i + 1 >= argc)
    {
      usageError(std::string(argv[i]) + " expects a value");
    }
    const std::string next = argv[i + 1];
    if (next.rfind("--", 0) == 0)
    {
      usageError(std::string(argv[i]) + " expects a value, got the option '" + next +
        "' (a file name that starts with '--' can be given as ./" + next + ")");
    }
    return argv[++i];
  };
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h")
    {
      std::cout << kUsage;
      std::exit(0);
    }
    else if (arg == "--frames")
    {
      if (framesGiven)
      {
        usageError("give --frames or --frames-dir once");
      }
      framesGiven = true;
      while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0)
      {
        o.frames.push_back(argv[++i]);
      }
      if (o.frames.empty())
      {
        usageError("--frames expects at least one file");
      }
    }
    else if (arg == "--frames-dir")
    {
      if (framesGiven)
      {
        usageError("give --frames or --frames-dir once");
      }
      framesGiven = true;
      o.frames = objFilesIn(value(i));
    }
    else if (arg == "--medial")
    {
      o.medial = value(i);
    }
    else if (arg == "--spheres")
    {
      o.spheres = parseInteger(arg, value(i));
      o.spheresGiven = true;
    }
    else if (arg == "--sequence-spheres")
    {
      o.sequenceFraction = parseNumber(arg, value(i));
      o.sequenceFractionGiven = true;
    }
    else if (arg == "--reference-frame")
    {
      const std::string k = value(i);
      o.referenceAuto = k == "auto";
      o.referenceFrame = o.referenceAuto ? 0 : parseInteger(arg, k);
    }
    else if (arg == "--out")
    {
      o.out = value(i);
    }
    else if (arg == "--threads")
    {
      o.threads = parseInteger(arg, value(i));
      if (o.threads < 0)
      {
        usageError("--threads must be 0 (all cores) or positive");
      }
    }
    else if (arg == "--quiet")
    {
      o.quiet = true;
    }
    else if (!parseFitOption(arg, [&]() { return value(i); }, o.parameters, o.target))
    {
      usageError("unknown argument '" + arg + "'");
    }
  }
  if (!framesGiven)
  {
    usageError("no frames: give --frames or --frames-dir");
  }
  if (!o.medial.empty() && o.spheresGiven)
  {
    usageError("give --medial or --spheres, not both");
  }
  if (!o.medial.empty() && o.sequenceFractionGiven)
  {
    usageError("--sequence-spheres places spheres of the computed reference medial mesh: give "
               "--spheres, not --medial");
  }
  if (!(o.sequenceFraction >= 0.0) || !(o.sequenceFraction <= 0.5))
  {
    usageError("--sequence-spheres must be in [0, 0.5]");
  }
  if (!dmat::targetSpheresError(o.spheres).empty())
  {
    usageError("--spheres must be " + dmat::targetSpheresError(o.spheres));
  }
  if (o.referenceAuto && !o.medial.empty())
  {
    usageError("--reference-frame auto chooses the frame the medial mesh is built on: give "
               "--spheres, not --medial (a .ma is tied to the frame it was made on)");
  }
  if (o.referenceFrame < 0 || o.referenceFrame >= static_cast<int>(o.frames.size()))
  {
    usageError("--reference-frame " + std::to_string(o.referenceFrame) + " is out of range (" +
      std::to_string(o.frames.size()) + " frames)");
  }
  o.parameters.validate();
  checkFramesExist(o.frames);
  return o;
}

double median(std::vector<double> values)
{
  if (values.empty())
  {
    return 0.0;
  }
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

/// frame_0000.ma, frame_0001.ma, ...: the names dmat-fit writes.
bool isFrameFileName(const std::string& name)
{
  static const std::regex pattern("frame_[0-9]+\\.ma");
  return std::regex_match(name, pattern);
}

/// Writes every frame's medial mesh and errors.csv so that a failure leaves
/// the folder as it was: every file is first written in full under a
/// temporary name (PendingFile), and only then are they renamed into place,
/// errors.csv last. Frame files of an earlier run that this run does not
/// write (a longer sequence) are removed before errors.csv appears, and
/// stderr says so.
void writeOutputs(const Options& o, const dmat::MedialMesh& reference,
  const dmat::SequenceResult& result)
{
  const fs::path dir(o.out);
  dmat::ensureWritableFolder(o.out);
  std::vector<dmat::PendingFile> pending;
  std::set<std::string> written;
  std::string csv = "frame,mean,rms,max,iterations,energy,stage2_dropped,start,rounds,"
                    "kept_round,strong_prior_refit,other_start,damping_retries\n";
  char line[256];
  for (const dmat::FrameResult& f : result.frames)
  {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d.ma", f.frame);
    pending.emplace_back((dir / name).string(), dmat::maText(dmat::fittedMedialMesh(reference, f)));
    written.insert(name);
    // How the frame was fitted: its start, the footprint rounds run and the
    // one kept (1-based, 0 for the start itself), and the safeguards taken.
    std::snprintf(line, sizeof(line), "%d,%.9g,%.9g,%.9g,%d,%.12g,%d,%s,%d,%d,%d,%d,%d\n", f.frame,
      f.errors.mean, f.errors.rms, f.errors.max, f.iterations, f.energy, f.stage2Rejected ? 1 : 0,
      dmat::frameStartName(f.start), f.rounds, f.keptRound + 1, f.strongPriorRefit ? 1 : 0,
      f.otherStartTaken ? 1 : 0, f.dampingRetries);
    csv += line;
  }
  dmat::PendingFile errors((dir / "errors.csv").string(), csv);

  std::vector<std::string> stale;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
  {
    const std::string name = entry.path().filename().string();
    std::error_code typeError;
    if (isFrameFileName(name) && !written.count(name) && !entry.is_directory(typeError))
    {
      stale.push_back(name);
    }
  }
  std::sort(stale.begin(), stale.end());
  for (dmat::PendingFile& file : pending)
  {
    file.commit();
  }
  for (const std::string& name : stale)
  {
    std::error_code removeError;
    fs::remove(dir / name, removeError);
    if (removeError)
    {
      throw dmat::FileError((dir / name).string(),
        "cannot remove this frame file of an earlier run: " + removeError.message());
    }
  }
  if (!stale.empty())
  {
    std::fprintf(stderr, "dmat-fit: removed %zu frame file%s of an earlier run from '%s' (%s%s)\n",
      stale.size(), stale.size() == 1 ? "" : "s", o.out.c_str(), stale.front().c_str(),
      stale.size() > 1 ? (" ... " + stale.back()).c_str() : "");
  }
  errors.commit();
}

/// The human-readable report of a fit (without --quiet): the reference
/// medial mesh, the per-frame table and, with a target, the refinement's.
void printReport(const Options& o, int frameCount, const dmat::RefinedSequence& refined)
{
  const dmat::MedialMesh& reference = refined.reference;
  const dmat::SequenceResult& result = refined.fit;
  std::printf("reference medial mesh: %d spheres, %zu primitives; %zu vertices, %d frames, "
              "reference frame %d, bounding-box diagonal %.6g\n",
    reference.sphereCount(), result.primitives.size(), result.correspondences.size(),
    frameCount, o.referenceFrame, result.referenceDiagonal);
  std::printf("unfitted reference mesh on frame %d: mean %.4e rms %.4e max %.4e\n",
    o.referenceFrame, result.unfittedReferenceErrors.mean, result.unfittedReferenceErrors.rms,
    result.unfittedReferenceErrors.max);
  std::printf("%6s %12s %12s %12s %6s %6s %14s %6s %8s %6s %11s\n", "frame", "mean", "rms",
    "max", "it1", "it2", "energy", "bound", "stage2", "rounds", "start");
  int dropped = 0, strong = 0, restarted = 0, retries = 0, retried = 0;
  for (const dmat::FrameResult& f : result.frames)
  {
    strong += f.strongPriorRefit;
    restarted += f.otherStartTaken;
    retries += f.dampingRetries;
    retried += f.dampingRetries > 0;
    std::printf("%6d %12.4e %12.4e %12.4e %6d %6d %14.6e %6d %8s %3d/%-2d %11s\n", f.frame,
      f.errors.mean, f.errors.rms, f.errors.max, f.stage1Iterations, f.stage2Iterations,
      f.energy, f.radiiAtBound, f.stage2Rejected ? "dropped" : "kept", f.keptRound + 1,
      f.rounds, dmat::frameStartName(f.start));
    dropped += f.stage2Rejected;
  }
  if (retries > 0)
  {
    std::printf("stage 2 ran away and was repeated with more damping %d times on %d frames\n",
      retries, retried);
  }
  if (dropped > 0)
  {
    std::printf("stage 2 ran away on %d frames, which keep their stage-1 fit\n", dropped);
  }
  if (strong > 0)
  {
    std::printf("%d frames fitted again with --arap-weight throughout (with "
                "--update-arap-weight a sphere left the frame or stage 2 ran away)\n",
      strong);
  }
  if (restarted > 0)
  {
    std::printf("%d frames fitted again from their other start (the neighbour's fit or the "
                "carried reference mesh: stage 2 ran away or a sphere left the frame)\n",
      restarted);
  }
  if (refined.steps.size() > 1)
  {
    if (refined.placedSpheres > 0)
    {
      std::printf("spheres placed by the sequence: %d of %d (the reference frame's medial axis "
                  "transform had %d)\n",
        refined.placedSpheres, o.spheres, refined.steps[0].spheres);
    }
    std::printf("refinement (errors: fractions of the diagonal, over the frames):\n");
    std::printf("%8s %12s %12s %12s %12s %9s\n", "spheres", "mean avg", "mean worst",
      "max avg", "max worst", "fit_s");
    for (const dmat::RefinementStep& step : refined.steps)
    {
      std::printf("%8d %12.4e %12.4e %12.4e %12.4e %9.3f\n", step.spheres, step.averageMean,
        step.worstMean, step.averageMax, step.worstMax, step.seconds);
    }
    std::printf("refinement: %s\n", refined.message.c_str());
  }
}

int run(int argc, char** argv)
{
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  Options o = parseOptions(argc, argv);
  // Before any parallel loop: OMP_NUM_THREADS=100000 would crash libgomp.
  const dmat::ThreadChoice threads = dmat::applyThreadCount(o.threads);
  if (!threads.note.empty())
  {
    std::fprintf(stderr, "dmat-fit: note: %s\n", threads.note.c_str());
  }
  // Before the computation, not after it: a folder that cannot take the
  // results fails now.
  if (!o.out.empty())
  {
    dmat::ensureWritableFolder(o.out);
  }

  // Each file is parsed once (within the cache's budget): the extents of
  // --reference-frame auto, the fit and each refit load every frame.
  double readSeconds = 0.0;
  dmat::FrameSource files;
  files.frameCount = static_cast<int>(o.frames.size());
  files.load = [&](int k) {
    const auto t0 = Clock::now();
    dmat::TriangleSurface s = dmat::readObjFile(o.frames[k]);
    readSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
    return s;
  };
  dmat::FrameSource source = dmat::cachedFrames(std::move(files), kFrameCacheBytes);
  const auto readFrame = source.load;
  if (o.referenceAuto)
  {
    std::vector<double> extents(o.frames.size());
    for (std::size_t k = 0; k < o.frames.size(); ++k)
    {
      extents[k] = dmat::principalExtent(readFrame(static_cast<int>(k)));
    }
    o.referenceFrame = dmat::mostExtendedFrame(extents);
    if (!o.quiet)
    {
      std::printf("automatic reference frame: %d (%s), the most extended pose: principal-axes "
                "box diagonal %.6g (frames: %.6g to %.6g)\n",
      o.referenceFrame, o.frames[o.referenceFrame].c_str(), extents[o.referenceFrame],
      *std::min_element(extents.begin(), extents.end()), extents[o.referenceFrame]);
    }
  }
  // The reference frame is read once: for the medial mesh's check or its
  // computation, and then for the fit.
  std::optional<dmat::TriangleSurface> referenceSurface = readFrame(o.referenceFrame);
  const std::vector<dmat::Vec3> referencedPoints = dmat::selectedPoints(referenceSurface->vertices,
    dmat::referencedVertices(referenceSurface->triangles, referenceSurface->vertices.size()));
  if (referencedPoints.size() < referenceSurface->vertices.size())
  {
    std::fprintf(stderr,
      "dmat-fit: note: %zu of the %zu vertices of %s are in no triangle: they are left out of "
      "the fit, the bounding box and the errors\n",
      referenceSurface->vertices.size() - referencedPoints.size(),
      referenceSurface->vertices.size(), o.frames[o.referenceFrame].c_str());
  }
  double matSeconds = 0.0;
  const dmat::MedialMesh startReference = [&]() {
    if (!o.medial.empty())
    {
      dmat::MaFileContents contents = dmat::readMaFileContents(o.medial);
      dmat::checkSpheresFitSurface(contents, o.medial, referencedPoints);
      return std::move(contents.mesh);
    }
    const auto t0 = Clock::now();
    dmat::MedialAxisParameters mat;
    // The last spheres are placed by the sequence (the refinement's first
    // rounds); the budget of a target counts from all N (the refinement's
    // default: twice the reference's spheres and the placed ones).
    mat.targetSpheres = o.spheres;
    dmat::PlacementReference placement =
      dmat::placementReference(*referenceSurface, mat, o.sequenceFraction);
    o.target.sequencePlacedSpheres = placement.placedSpheres;
    if (placement.lostPart && !o.quiet)
    {
      std::printf("spheres placed by the sequence: none: the %d-sphere medial axis transform "
                  "lost a part of the shape (mean error %.4e, %.2fx the %d-sphere one's %.4e); "
                  "all %d from the reference frame\n",
        placement.reducedSpheres, placement.reducedError,
        placement.reducedError / placement.fullError, o.spheres, placement.fullError, o.spheres);
    }
    dmat::MedialMesh m = std::move(placement.mesh);
    matSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return m;
  }();

  referenceSurface.reset();
  for (const std::string& frame : o.frames)
  {
    source.names.push_back(fs::path(frame).filename().string());
  }
  dmat::SequenceCallbacks callbacks;
  const dmat::RefinedSequence refined = dmat::fitSequenceToTarget(
    source, startReference, o.referenceFrame, o.parameters, o.target, callbacks);
  const dmat::MedialMesh& reference = refined.reference;
  const dmat::SequenceResult& result = refined.fit;
  if (!o.out.empty())
  {
    writeOutputs(o, reference, result);
  }
  const double total = std::chrono::duration<double>(Clock::now() - start).count();

  std::vector<double> fitTimes, errorTimes;
  for (const dmat::FrameResult& f : result.frames)
  {
    fitTimes.push_back(f.fitSeconds);
    errorTimes.push_back(f.errorSeconds);
  }
  if (!o.quiet)
  {
    printReport(o, source.frameCount, refined);
  }
  if (o.target.any() && !refined.targetMet)
  {
    std::fprintf(stderr, "dmat-fit: warning: %s\n", refined.message.c_str());
  }
  std::printf("threads %d\n", threads.threads);
  if (o.medial.empty())
  {
    std::printf("time_medial_axis_s %.4f\n", matSeconds);
  }
  std::printf("time_read_s %.4f\n", readSeconds);
  std::printf("time_correspondence_s %.4f\n", result.correspondenceSeconds);
  std::printf("time_fit_frame_median_s %.5f\n", median(fitTimes));
  std::printf("time_error_frame_median_s %.5f\n", median(errorTimes));
  std::printf("time_total_s %.4f\n", total);
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  try
  {
    return run(argc, argv);
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "dmat-fit: error: %s\n", e.what());
    return 1;
  }
}

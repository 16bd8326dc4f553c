// dmat-mat: the medial mesh of a surface (OBJ) with N spheres, as a .ma file.
#include "dmat/EnvelopeSampling.h"
#include "dmat/FileIO.h"
#include "dmat/MaFile.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"
#include "dmat/Threads.h"
#include "dmat/UnreferencedVertices.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace
{
const char* const kUsage =
  "usage: dmat-mat --surface X.obj --spheres N --out Y.ma [--max-samples M] [--extra-samples R]\n"
  "                [--stability-offset K] [--no-refine] [--no-envelope-check] [--threads N]\n"
  "       dmat-mat --surface X.obj --evaluate Y.ma [--threads N]\n"
  "Computes a medial mesh (spheres, cones, slabs) of the surface with N spheres and writes\n"
  "it in Q-MAT's .ma format, then reports its errors as fractions of the surface's\n"
  "bounding-box diagonal: surface-to-envelope (from the vertices) and envelope-to-surface\n"
  "(from samples on the envelope; 'outside' is where the envelope pokes out of the\n"
  "surface). --evaluate only reports the errors of an existing .ma (e.g. Q-MAT's).\n"
  "--max-samples M: at most M of the vertices (spread evenly) are the Voronoi step's samples\n"
  "(default 12000, 0 = every vertex): a dense mesh's medial mesh then does not depend on its\n"
  "resolution, and takes about the time of a 12000-vertex one plus its fit to every vertex.\n"
  "--extra-samples R adds R times the vertex count of area-weighted surface samples\n"
  "(default 0: the vertices alone; the memory and time this takes are estimated first:\n"
  "a note above 2 GB or 60 s, an error above the machine's memory). --stability-offset K\n"
  "is Q-MAT's k relative to the squared bounding-box diagonal (default 1e-7). --threads N:\n"
  "threads of the parallel loops, 0 = all cores (default: OMP_NUM_THREADS or all cores;\n"
  "never more than the cores). time_total_s covers reading the OBJ and the transform,\n"
  "not the error report. Y.ma is written under a temporary name and renamed when\n"
  "complete, so a failed write leaves an earlier Y.ma as it was.\n";

[[noreturn]] void usageError(const std::string& message)
{
  throw std::invalid_argument(message + " (run dmat-mat --help for usage)");
}

double number(const std::string& flag, const std::string& text)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0')
  {
    usageError(flag + " expects a number, got '" + text + "'");
  }
  return v;
}

int integer(const std::string& flag, const std::string& text)
{
  const double n = number(flag, text);
  if (!(n >= -1e9 && n <= 1e9) || n != static_cast<int>(n))
  {
    usageError(flag + " expects an integer, got '" + text + "'");
  }
  return static_cast<int>(n);
}

struct Options
{
  std::string surfacePath;
  std::string outPath;
  std::string evaluatePath;
  dmat::MedialAxisParameters parameters;
  bool spheresGiven = false;
  bool envelopeCheck = true;
  int threads = dmat::kThreadsFromEnvironment;
};

Options parseOptions(int argc, char** argv)
{
  Options o;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    // A value that starts with "--" is the next option: its value was
    // forgotten (`--out --no-refine` must not write a file "--no-refine").
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc)
      {
        usageError(arg + " expects a value");
      }
      const std::string next = argv[i + 1];
      if (next.rfind("--", 0) == 0)
      {
        usageError(arg + " expects a value, got the option '" + next +
          "' (a file name that starts with '--' can be given as ./" + next + ")");
      }
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h")
    {
      std::printf("%s", kUsage);
      std::exit(0);
    }
    else if (arg == "--surface") o.surfacePath = value();
    else if (arg == "--out") o.outPath = value();
    else if (arg == "--spheres")
    {
      o.parameters.targetSpheres = integer(arg, value());
      o.spheresGiven = true;
    }
    else if (arg == "--extra-samples") o.parameters.extraSampleRatio = number(arg, value());
    else if (arg == "--max-samples") o.parameters.maxSamples = integer(arg, value());
    else if (arg == "--no-refine") o.parameters.refine = false;
    else if (arg == "--no-envelope-check") o.envelopeCheck = false;
    else if (arg == "--evaluate") o.evaluatePath = value();
    else if (arg == "--stability-offset") o.parameters.relativeStabilityOffset = number(arg, value());
    else if (arg == "--threads")
    {
      o.threads = integer(arg, value());
      if (o.threads < 0)
      {
        usageError("--threads must be 0 (all cores) or positive");
      }
    }
    else usageError("unknown argument '" + arg + "'");
  }
  const bool evaluating = !o.evaluatePath.empty();
  if (o.surfacePath.empty() || (!evaluating && (o.outPath.empty() || !o.spheresGiven)))
  {
    usageError("give --surface, --spheres and --out, or --surface and --evaluate");
  }
  if (!evaluating && !dmat::targetSpheresError(o.parameters.targetSpheres).empty())
  {
    usageError("--spheres must be " + dmat::targetSpheresError(o.parameters.targetSpheres));
  }
  return o;
}

/// What the transform's samples cost, from the vertex count alone: the
/// Delaunay tetrahedralization, the Voronoi medial mesh and the
/// simplifications grow about linearly with the samples (vertices x (1 + R)).
struct SampleCost
{
  double samples = 0.0;
  double bytes = 0.0;
  double seconds = 0.0;
};

SampleCost estimateSampleCost(std::size_t vertices, double extraRatio)
{
  // Horse-gallop frame 0 (8431 vertices), 200 spheres: peak resident memory
  // 65 MB at R = 0 and 302 MB at R = 5 (5.6 kB per added sample), 4.5 GB and
  // 187 s at R = 100 (852k samples, 5.3 kB and 0.22 ms per sample) on the
  // 2-core machine.
  constexpr double bytesPerSample = 5.3e3;
  constexpr double secondsPerSample = 2.2e-4;
  SampleCost cost;
  cost.samples = static_cast<double>(vertices) * (1.0 + extraRatio);
  cost.bytes = bytesPerSample * cost.samples;
  cost.seconds = secondsPerSample * cost.samples;
  return cost;
}

double physicalMemoryBytes()
{
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && pageSize > 0 ? static_cast<double>(pages) * static_cast<double>(pageSize) : 0.0;
}

/// --extra-samples is bounded by what the machine can take: an error when
/// the estimate exceeds its memory, a note when it is large or slow.
void checkSampleBudget(std::size_t vertices, double extraRatio)
{
  if (!(extraRatio > 0.0))
  {
    return; // the vertices alone: no extra cost to warn about
  }
  const SampleCost cost = estimateSampleCost(vertices, extraRatio);
  const double memory = physicalMemoryBytes();
  char text[320];
  if (memory > 0.0 && cost.bytes > memory)
  {
    std::snprintf(text, sizeof text,
      "--extra-samples %g: %.3g samples would need about %.1f GB, more than this machine's "
      "%.1f GB; use a smaller ratio",
      extraRatio, cost.samples, cost.bytes / 1e9, memory / 1e9);
    throw std::invalid_argument(text);
  }
  if (cost.bytes > 2e9 || cost.seconds > 60.0)
  {
    std::fprintf(stderr,
      "dmat-mat: note: --extra-samples %g: %.3g samples, estimated %.1f GB and %.0f s on 2 cores\n",
      extraRatio, cost.samples, cost.bytes / 1e9, cost.seconds);
  }
}

int run(int argc, char** argv)
{
  const Options o = parseOptions(argc, argv);
  // Before any parallel loop: OMP_NUM_THREADS=100000 would crash libgomp.
  const dmat::ThreadChoice threads = dmat::applyThreadCount(o.threads);
  if (!threads.note.empty())
  {
    std::fprintf(stderr, "dmat-mat: note: %s\n", threads.note.c_str());
  }
  const bool evaluating = !o.evaluatePath.empty();
  if (!evaluating)
  {
    // Before the transform, not after it.
    dmat::checkWritableFile(o.outPath);
  }
  const auto start = std::chrono::steady_clock::now();
  const dmat::TriangleSurface read = dmat::readObjFile(o.surfacePath);
  // (The reader guarantees indices in range.)
  const dmat::TriangleSurface surface = dmat::withoutUnreferencedVertices(read);
  if (surface.vertices.size() < read.vertices.size())
  {
    std::fprintf(stderr,
      "dmat-mat: note: %zu of the %zu vertices of %s are in no triangle: they are left out of "
      "the transform, the bounding box and the errors\n",
      read.vertices.size() - surface.vertices.size(), read.vertices.size(),
      o.surfacePath.c_str());
  }
  dmat::MedialMesh mesh;
  if (evaluating)
  {
    dmat::MaFileContents contents = dmat::readMaFileContents(o.evaluatePath);
    dmat::checkSpheresFitSurface(contents, o.evaluatePath, surface.vertices);
    mesh = std::move(contents.mesh);
  }
  else
  {
    checkSampleBudget(surface.vertices.size(), o.parameters.extraSampleRatio);
    const dmat::MedialAxisResult result = dmat::medialAxisTransform(surface, o.parameters);
    const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    dmat::writeMaFile(o.outPath, result.mesh);
    mesh = result.mesh;
    std::printf("samples %d; initial spheres %d, edges %d, triangles %d\n", result.sampleCount,
      result.initialSpheres, result.initialEdges, result.initialTriangles);
    if (result.mesh.sphereCount() < o.parameters.targetSpheres)
    {
      std::printf("note: %d spheres, fewer than the %d asked for: %s\n", result.mesh.sphereCount(),
        o.parameters.targetSpheres,
        result.initialSpheres <= o.parameters.targetSpheres
          ? "the initial Voronoi medial mesh has no more"
          : "no edge was left to collapse (separate parts)");
    }
    std::printf("forced collapses %d, refined %s, contact weight %g, lone spheres replaced %d\n",
      result.forcedCollapses, result.refined ? "yes" : "no", result.contactWeight,
      result.loneSpheresReplaced);
    std::printf("threads %d\ntime_voronoi_s %.3f\ntime_simplify_s %.3f\ntime_total_s %.3f\n",
      threads.threads, result.voronoiSeconds, result.simplifySeconds, total);
  }
  const std::vector<dmat::Primitive> primitives = dmat::medialPrimitives(mesh);
  int cones = 0, slabs = 0, lone = 0;
  for (const dmat::Primitive& p : primitives)
  {
    lone += p.size == 1;
    cones += p.size == 2;
    slabs += p.size == 3;
  }
  std::printf("spheres %d cones %d slabs %d lone_spheres %d\n", mesh.sphereCount(), cones, slabs,
    lone);
  const dmat::ErrorStats errors = dmat::relativeErrorStats(
    dmat::envelopeDistances(surface.vertices, mesh.centers, mesh.radii, primitives),
    dmat::boundingBoxDiagonal(surface.vertices));
  std::printf("surface_to_envelope mean %.4e rms %.4e max %.4e\n", errors.mean, errors.rms,
    errors.max);
  if (o.envelopeCheck)
  {
    const auto checkStart = std::chrono::steady_clock::now();
    const dmat::EnvelopeToSurfaceErrors back = dmat::envelopeToSurfaceErrors(surface, mesh);
    std::printf("envelope_to_surface mean %.4e rms %.4e max %.4e outside_max %.4e "
                "outside_fraction %.4f samples %d\n",
      back.mean, back.rms, back.max, back.outsideMax, back.outsideFraction, back.samples);
    std::printf("time_envelope_check_s %.3f\n",
      std::chrono::duration<double>(std::chrono::steady_clock::now() - checkStart).count());
  }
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
    std::fprintf(stderr, "dmat-mat: error: %s\n", e.what());
    return 1;
  }
}

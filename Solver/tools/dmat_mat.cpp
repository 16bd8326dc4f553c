// dmat-mat: the medial mesh of a surface (OBJ) with N spheres, as a .ma file.
#include "dmat/MaFile.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/ReconstructionError.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace
{
const char* const kUsage =
  "usage: dmat-mat --surface X.obj --spheres N --out Y.ma [--extra-samples R]\n"
  "                [--stability-offset K] [--no-refine]\n"
  "Computes a medial mesh (spheres, cones, slabs) of the surface with N spheres and writes\n"
  "it in Q-MAT's .ma format. --extra-samples R adds R times the vertex count of\n"
  "area-weighted surface samples (default 0: the vertices alone). --stability-offset K\n"
  "is Q-MAT's k relative to the squared bounding-box diagonal (default 1e-7).\n";

double number(const std::string& flag, const std::string& text)
{
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0')
  {
    throw std::invalid_argument(flag + " expects a number, got '" + text + "'");
  }
  return v;
}
} // namespace

int main(int argc, char** argv)
{
  try
  {
    std::string surfacePath, outPath;
    dmat::MedialAxisParameters parameters;
    bool spheresGiven = false;
    for (int i = 1; i < argc; ++i)
    {
      const std::string arg = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc)
        {
          throw std::invalid_argument(arg + " expects a value");
        }
        return argv[++i];
      };
      if (arg == "--help" || arg == "-h")
      {
        std::printf("%s", kUsage);
        return 0;
      }
      else if (arg == "--surface") surfacePath = value();
      else if (arg == "--out") outPath = value();
      else if (arg == "--spheres")
      {
        const double n = number(arg, value());
        if (n != static_cast<int>(n))
        {
          throw std::invalid_argument("--spheres expects an integer");
        }
        parameters.targetSpheres = static_cast<int>(n);
        spheresGiven = true;
      }
      else if (arg == "--extra-samples") parameters.extraSampleRatio = number(arg, value());
      else if (arg == "--no-refine") parameters.refine = false;
      else if (arg == "--stability-offset") parameters.relativeStabilityOffset = number(arg, value());
      else throw std::invalid_argument("unknown argument '" + arg + "'");
    }
    if (surfacePath.empty() || outPath.empty() || !spheresGiven)
    {
      throw std::invalid_argument("give --surface, --spheres and --out (see --help)");
    }
    const auto start = std::chrono::steady_clock::now();
    const dmat::TriangleSurface surface = dmat::readObjFile(surfacePath);
    const dmat::MedialAxisResult result = dmat::medialAxisTransform(surface, parameters);
    const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    dmat::writeMaFile(outPath, result.mesh);
    const std::vector<dmat::Primitive> primitives = dmat::medialPrimitives(result.mesh);
    int cones = 0, slabs = 0;
    for (const dmat::Primitive& p : primitives)
    {
      cones += p.size == 2;
      slabs += p.size == 3;
    }
    const dmat::ErrorStats errors = dmat::relativeErrorStats(
      dmat::envelopeDistances(surface.vertices, result.mesh.centers, result.mesh.radii, primitives),
      dmat::boundingBoxDiagonal(surface.vertices));
    std::printf("samples %d; initial spheres %d, edges %d, triangles %d\n", result.sampleCount,
      result.initialSpheres, result.initialEdges, result.initialTriangles);
    std::printf("spheres %d cones %d slabs %d (forced collapses %d, refined %s)\n",
      result.mesh.sphereCount(), cones, slabs, result.forcedCollapses,
      result.refined ? "yes" : "no");
    std::printf("surface_to_envelope mean %.4e rms %.4e max %.4e\n", errors.mean, errors.rms,
      errors.max);
    std::printf("time_voronoi_s %.3f\ntime_simplify_s %.3f\ntime_refine_s %.3f\ntime_total_s %.3f\n",
      result.voronoiSeconds, result.simplifySeconds, result.refineSeconds, total);
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "dmat-mat: error: %s\n", e.what());
    return 1;
  }
}

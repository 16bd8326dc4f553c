// dmat-mat: the medial mesh of a surface (OBJ) with N spheres, as a .ma file.
#include "dmat/EnvelopeSampling.h"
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
  "                [--stability-offset K] [--no-refine] [--no-envelope-check]\n"
  "       dmat-mat --surface X.obj --evaluate Y.ma\n"
  "Computes a medial mesh (spheres, cones, slabs) of the surface with N spheres and writes\n"
  "it in Q-MAT's .ma format, then reports its errors as fractions of the surface's\n"
  "bounding-box diagonal: surface-to-envelope (from the vertices) and envelope-to-surface\n"
  "(from samples on the envelope; 'outside' is where the envelope pokes out of the\n"
  "surface). --evaluate only reports the errors of an existing .ma (e.g. Q-MAT's).\n"
  "--extra-samples R adds R times the vertex count of area-weighted surface samples\n"
  "(default 0: the vertices alone). --stability-offset K is Q-MAT's k relative to the\n"
  "squared bounding-box diagonal (default 1e-7). time_total_s covers reading the OBJ and\n"
  "the transform, not the error report.\n";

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
    std::string evaluatePath;
    bool spheresGiven = false;
    bool envelopeCheck = true;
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
      else if (arg == "--no-envelope-check") envelopeCheck = false;
      else if (arg == "--evaluate") evaluatePath = value();
      else if (arg == "--stability-offset") parameters.relativeStabilityOffset = number(arg, value());
      else throw std::invalid_argument("unknown argument '" + arg + "'");
    }
    const bool evaluating = !evaluatePath.empty();
    if (surfacePath.empty() || (!evaluating && (outPath.empty() || !spheresGiven)))
    {
      throw std::invalid_argument("give --surface, --spheres and --out, or --surface and --evaluate (see --help)");
    }
    const auto start = std::chrono::steady_clock::now();
    const dmat::TriangleSurface surface = dmat::readObjFile(surfacePath);
    dmat::MedialMesh mesh;
    if (evaluating)
    {
      mesh = dmat::readMaFile(evaluatePath);
    }
    else
    {
      const dmat::MedialAxisResult result = dmat::medialAxisTransform(surface, parameters);
      const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      dmat::writeMaFile(outPath, result.mesh);
      mesh = result.mesh;
      std::printf("samples %d; initial spheres %d, edges %d, triangles %d\n", result.sampleCount,
        result.initialSpheres, result.initialEdges, result.initialTriangles);
      if (result.mesh.sphereCount() < parameters.targetSpheres)
      {
        std::printf("note: %d spheres, fewer than the %d asked for: %s\n", result.mesh.sphereCount(),
          parameters.targetSpheres,
          result.initialSpheres <= parameters.targetSpheres
            ? "the initial Voronoi medial mesh has no more"
            : "no edge was left to collapse (separate parts)");
      }
      std::printf("forced collapses %d, refined %s, contact weight %g\n", result.forcedCollapses,
        result.refined ? "yes" : "no", result.contactWeight);
      std::printf("time_voronoi_s %.3f\ntime_simplify_s %.3f\ntime_total_s %.3f\n",
        result.voronoiSeconds, result.simplifySeconds, total);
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
    if (envelopeCheck)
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
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "dmat-mat: error: %s\n", e.what());
    return 1;
  }
}

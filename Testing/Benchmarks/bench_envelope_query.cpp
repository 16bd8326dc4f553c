// Benchmark of the nearest-primitive queries (EnvelopeQuery) that the
// correspondences, the footprint updates and every error evaluation make:
// one query per surface vertex against a medial mesh. Not a test: it prints
// medians over the repeats, single-threaded, and checks the answers against
// brute force on every 61st vertex.
//
//   dmat-bench-envelope-query --surface X.obj --medial Y.ma [--repeats N]
//
// "cold" queries have no hint; "hinted" ones get each vertex's own answer as
// the hint (what the fit's footprint updates pass: the previous round's
// primitive), so they measure the pruning once a good candidate is known.
#include "dmat/EnvelopeQuery.h"
#include "dmat/MaFile.h"
#include "dmat/ObjFile.h"
#include "dmat/Timing.h"

#include "BenchmarkMedian.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using dmat::Clock;
using dmat::secondsSince;
using dmat_bench::median;
} // namespace

int main(int argc, char** argv)
{
  std::string surfacePath, medialPath;
  int repeats = 5;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--surface" && i + 1 < argc)
    {
      surfacePath = argv[++i];
    }
    else if (a == "--medial" && i + 1 < argc)
    {
      medialPath = argv[++i];
    }
    else if (a == "--repeats" && i + 1 < argc)
    {
      repeats = std::atoi(argv[++i]);
    }
    else
    {
      std::fprintf(stderr,
        "usage: dmat-bench-envelope-query --surface X.obj --medial Y.ma [--repeats N]\n");
      return 2;
    }
  }
  if (surfacePath.empty() || medialPath.empty() || repeats < 1)
  {
    std::fprintf(stderr,
      "usage: dmat-bench-envelope-query --surface X.obj --medial Y.ma [--repeats N]\n");
    return 2;
  }
  try
  {
    const dmat::TriangleSurface surface = dmat::readObjFile(surfacePath);
    const dmat::MedialMesh mesh = dmat::readMaFile(medialPath);
    const std::vector<dmat::Primitive> primitives = dmat::medialPrimitives(mesh);
    const int n = static_cast<int>(surface.vertices.size());
    std::vector<double> build, cold, hinted, squared;
    std::vector<int> hints(n, -1);
    double checksum = 0.0;
    for (int r = 0; r < repeats; ++r)
    {
      auto start = Clock::now();
      const dmat::EnvelopeQuery query(mesh.centers, mesh.radii, primitives);
      build.push_back(secondsSince(start));
      start = Clock::now();
      for (int i = 0; i < n; ++i)
      {
        hints[i] = query.minSignedDistance(surface.vertices[i]).primitive;
      }
      cold.push_back(secondsSince(start));
      start = Clock::now();
      double sum = 0.0;
      for (int i = 0; i < n; ++i)
      {
        sum += query.minSignedDistance(surface.vertices[i], hints[i]).footprint.signedDistance;
      }
      hinted.push_back(secondsSince(start));
      start = Clock::now();
      for (int i = 0; i < n; ++i)
      {
        sum += query.minSquaredDistance(surface.vertices[i], hints[i]).footprint.signedDistance;
      }
      squared.push_back(secondsSince(start));
      checksum = sum;
    }
    const dmat::EnvelopeQuery query(mesh.centers, mesh.radii, primitives);
    int checked = 0, wrong = 0;
    for (int i = 0; i < n; i += 61)
    {
      const dmat::PrimitiveHit fast = query.minSignedDistance(surface.vertices[i]);
      const dmat::PrimitiveHit slow =
        dmat::bruteForceMinSignedDistance(surface.vertices[i], mesh.centers, mesh.radii, primitives);
      const dmat::PrimitiveHit fastSquared = query.minSquaredDistance(surface.vertices[i]);
      const dmat::PrimitiveHit slowSquared =
        dmat::bruteForceMinSquaredDistance(surface.vertices[i], mesh.centers, mesh.radii, primitives);
      ++checked;
      wrong += fast.primitive != slow.primitive ||
          fast.footprint.signedDistance != slow.footprint.signedDistance ||
          fastSquared.primitive != slowSquared.primitive
        ? 1
        : 0;
    }
    std::printf("%s: %d vertices, %zu primitives (%d spheres), medians of %d, one thread\n",
      surfacePath.c_str(), n, primitives.size(), mesh.sphereCount(), repeats);
    std::printf("  build %.2f ms; signed cold %.1f ms (%.2f us/query), hinted %.1f ms (%.2f us), "
                "squared hinted %.1f ms (%.2f us)\n",
      1e3 * median(build), 1e3 * median(cold), 1e6 * median(cold) / n, 1e3 * median(hinted),
      1e6 * median(hinted) / n, 1e3 * median(squared), 1e6 * median(squared) / n);
    std::printf("  brute force agrees on %d of %d checked vertices; checksum %.17g\n",
      checked - wrong, checked, checksum);
    return wrong == 0 ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "dmat-bench-envelope-query: error: %s\n", e.what());
    return 1;
  }
}

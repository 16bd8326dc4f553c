// A fit spread over frames (issue 12, item 3), measured: the chain of frames
// (each started from its neighbour, the reference frame first) against the
// same sequence cut into K contiguous segments, each started from the
// reference medial mesh carried to its frame nearest the reference frame
// (SequenceFit::fitFrameIndependently) and chained from there, as K ranks
// would fit them side by side. Not a test: it prints, per K, the sequence
// mean and max error against the chain's and the longest segment's fitting
// time (the wall time K ranks would need) against the chain's.
//
//   dmat-bench-segments --frames-dir DIR [--medial REF.ma | --spheres N]
//                       [--reference-frame R] [--segments 2,4,8]
#include "dmat/MaFile.h"
#include "dmat/MedialAxisTransform.h"
#include "dmat/ObjFile.h"
#include "dmat/SequenceFitter.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

struct Outcome
{
  double mean = 0.0;    ///< the frames' mean errors, averaged
  double max = 0.0;     ///< the frames' max errors, averaged
  double longest = 0.0; ///< seconds of the slowest segment's fits
};

/// The frames [first, last] of segment s of K over n frames.
std::pair<int, int> segmentBounds(int s, int segments, int frames)
{
  const int first = static_cast<int>(static_cast<long long>(s) * frames / segments);
  const int last = static_cast<int>(static_cast<long long>(s + 1) * frames / segments) - 1;
  return {first, last};
}

/// The frames of one segment in the order a rank fits them: from the one
/// nearest the reference frame (the reference frame itself in its own
/// segment) outwards.
std::vector<int> segmentOrder(int first, int last, int referenceFrame)
{
  std::vector<int> order;
  if (referenceFrame >= first && referenceFrame <= last)
  {
    for (int k : dmat::fitOrder(referenceFrame - first, last - first + 1))
    {
      order.push_back(first + k);
    }
  }
  else if (first > referenceFrame)
  {
    for (int k = first; k <= last; ++k)
    {
      order.push_back(k);
    }
  }
  else
  {
    for (int k = last; k >= first; --k)
    {
      order.push_back(k);
    }
  }
  return order;
}

Outcome fitInSegments(const std::vector<dmat::TriangleSurface>& frames,
  const dmat::MedialMesh& reference, int referenceFrame, int segments)
{
  const int n = static_cast<int>(frames.size());
  Outcome out;
  std::vector<dmat::ErrorStats> errors(frames.size());
  for (int s = 0; s < segments; ++s)
  {
    // One SequenceFit per segment: what a rank of its own would hold.
    dmat::SequenceFit fit(reference, frames[referenceFrame], referenceFrame, n, {});
    const auto [first, last] = segmentBounds(s, segments, n);
    const std::vector<int> order = segmentOrder(first, last, referenceFrame);
    double seconds = 0.0;
    for (std::size_t i = 0; i < order.size(); ++i)
    {
      const int k = order[i];
      const bool start = i == 0 && k != referenceFrame;
      const dmat::FrameResult& r = start ? fit.fitFrameIndependently(k, frames[k])
                                         : fit.fitFrame(k, frames[k]);
      seconds += r.fitSeconds;
      errors[k] = r.errors;
    }
    out.longest = std::max(out.longest, seconds);
  }
  for (const dmat::ErrorStats& e : errors)
  {
    out.mean += e.mean / n;
    out.max += e.max / n;
  }
  return out;
}

std::vector<int> parseCounts(const std::string& text)
{
  std::vector<int> counts;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
  {
    counts.push_back(std::stoi(item));
  }
  return counts;
}
} // namespace

int main(int argc, char** argv)
{
  std::string folder, medialPath;
  int spheres = 200, referenceFrame = 0;
  std::vector<int> counts = {2, 4, 8};
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc)
      {
        throw std::invalid_argument(arg + " needs a value");
      }
      return argv[++i];
    };
    if (arg == "--frames-dir")
      folder = value();
    else if (arg == "--medial")
      medialPath = value();
    else if (arg == "--spheres")
      spheres = std::stoi(value());
    else if (arg == "--reference-frame")
      referenceFrame = std::stoi(value());
    else if (arg == "--segments")
      counts = parseCounts(value());
    else
    {
      std::fprintf(stderr, "usage: dmat-bench-segments --frames-dir DIR [--medial REF.ma | "
                           "--spheres N] [--reference-frame R] [--segments 2,4,8]\n");
      return 2;
    }
  }
  try
  {
    std::vector<std::string> paths;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
    {
      if (entry.path().extension() == ".obj")
      {
        paths.push_back(entry.path().string());
      }
    }
    paths = dmat::sortedNumerically(paths);
    std::vector<dmat::TriangleSurface> frames;
    for (const std::string& p : paths)
    {
      frames.push_back(dmat::readObjFile(p));
    }
    if (frames.empty() || referenceFrame < 0 || referenceFrame >= static_cast<int>(frames.size()))
    {
      throw std::invalid_argument("no frames in " + folder + ", or the reference frame is not one");
    }
    dmat::MedialMesh reference;
    if (!medialPath.empty())
    {
      reference = dmat::readMaFile(medialPath);
    }
    else
    {
      dmat::MedialAxisParameters mat;
      mat.targetSpheres = spheres;
      reference = dmat::medialAxisTransform(frames[referenceFrame], mat).mesh;
    }
    const Outcome chain = fitInSegments(frames, reference, referenceFrame, 1);
    std::printf("%zu frames, %d spheres, reference frame %d\n", frames.size(),
      reference.sphereCount(), referenceFrame);
    std::printf("%9s %12s %12s %10s %10s %12s\n", "segments", "mean", "max", "mean/chain",
      "max/chain", "wall_s");
    std::printf("%9d %12.5e %12.5e %10.4f %10.4f %12.3f\n", 1, chain.mean, chain.max, 1.0, 1.0,
      chain.longest);
    for (int k : counts)
    {
      if (k < 2 || k > static_cast<int>(frames.size()))
      {
        continue;
      }
      const Outcome cut = fitInSegments(frames, reference, referenceFrame, k);
      std::printf("%9d %12.5e %12.5e %10.4f %10.4f %12.3f\n", k, cut.mean, cut.max,
        cut.mean / chain.mean, cut.max / chain.max, cut.longest);
    }
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "dmat-bench-segments: %s\n", e.what());
    return 1;
  }
  return 0;
}

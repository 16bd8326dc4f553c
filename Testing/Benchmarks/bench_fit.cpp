// Benchmark and parameter sweep of the sequence fit on an OBJ sequence
// (horse-gallop by default). Not a test: it prints medians and tables.
//
//   dmat-bench-fit --frames-dir DIR --medial REF.ma [--repeats N]
//                  [--weights W1,W2,...] [--tolerances T1,...] [--max-iterations N]
//
// Timing: the sequence is read once into memory, then fitted `repeats` times;
// the medians over the repeats of the per-run totals and of the per-frame
// medians are printed. Sweep: for every (weight, tolerance), the mean over the
// frames of the mean and max error, the iterations, and the temporal jitter:
// the mean over spheres and frames of ||c_{k+1} - 2 c_k + c_{k-1}|| (centre
// acceleration between frames) divided by the same quantity of the surface's
// vertices, so 1 means the spheres move as smoothly as the surface does; and
// the radius swing: the mean over spheres of (max - min radius over the
// frames) / reference radius.
#include "dmat/MaFile.h"
#include "dmat/ObjFile.h"
#include "dmat/SequenceFitter.h"

#include "BenchmarkMedian.h"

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

using dmat_bench::median;

std::vector<double> parseList(const std::string& text)
{
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
  {
    values.push_back(std::stod(item));
  }
  return values;
}

/// Mean second difference of a sequence of point sets over interior frames.
double meanAcceleration(const std::vector<std::vector<dmat::Vec3>>& frames)
{
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 1; k + 1 < frames.size(); ++k)
  {
    for (std::size_t i = 0; i < frames[k].size(); ++i)
    {
      sum += (frames[k + 1][i] - 2.0 * frames[k][i] + frames[k - 1][i]).norm();
      ++count;
    }
  }
  return count ? sum / count : 0.0;
}
} // namespace

int main(int argc, char** argv)
{
  try
  {
    std::string dir, medialPath;
    int repeats = 5;
    int maxIterations = dmat::FitParameters{}.maxIterations;
    bool appendix = false; // --appendix: the appendix's fit (no footprint updates, w = 1)
    std::vector<double> weights, tolerances{dmat::FitParameters{}.tolerance};
    for (int i = 1; i < argc; ++i)
    {
      const std::string arg = argv[i];
      const auto next = [&]() -> std::string {
        if (i + 1 >= argc)
        {
          throw std::invalid_argument(arg + " expects a value");
        }
        return argv[++i];
      };
      if (arg == "--frames-dir") dir = next();
      else if (arg == "--medial") medialPath = next();
      else if (arg == "--repeats") repeats = std::stoi(next());
      else if (arg == "--weights") weights = parseList(next());
      else if (arg == "--tolerances") tolerances = parseList(next());
      else if (arg == "--max-iterations") maxIterations = std::stoi(next());
      else if (arg == "--appendix") appendix = true;
      else throw std::invalid_argument("unknown argument " + arg);
    }
    if (dir.empty() || medialPath.empty())
    {
      throw std::invalid_argument("usage: dmat-bench-fit --frames-dir DIR --medial REF.ma ...");
    }
    std::vector<std::string> paths;
    for (const auto& e : std::filesystem::directory_iterator(dir))
    {
      if (e.path().extension() == ".obj")
      {
        paths.push_back(e.path().string());
      }
    }
    paths = dmat::sortedNumerically(paths);
    const auto readStart = Clock::now();
    std::vector<dmat::TriangleSurface> frames;
    for (const std::string& p : paths)
    {
      frames.push_back(dmat::readObjFile(p));
    }
    const double readSeconds = std::chrono::duration<double>(Clock::now() - readStart).count();
    const dmat::MedialMesh medial = dmat::readMaFile(medialPath);
    std::printf("frames %zu, vertices %zu, spheres %d; reading all frames took %.3f s\n",
      frames.size(), frames[0].vertices.size(), medial.sphereCount(), readSeconds);

    std::vector<double> totals, fitMedians, errorMedians, correspondence;
    dmat::FitParameters defaults;
    defaults.maxIterations = maxIterations;
    if (appendix)
    {
      defaults.footprintUpdates = 0;
      defaults.arapWeight = 1.0;
    }
    for (int r = 0; r < repeats; ++r)
    {
      const dmat::SequenceResult result =
        dmat::fitSequence(dmat::framesInMemory(frames), medial, 0, defaults);
      std::vector<double> fit, error;
      for (const auto& f : result.frames)
      {
        fit.push_back(f.fitSeconds);
        error.push_back(f.errorSeconds);
      }
      totals.push_back(result.totalSeconds);
      fitMedians.push_back(median(fit));
      errorMedians.push_back(median(error));
      correspondence.push_back(result.correspondenceSeconds);
    }
    std::printf("defaults (w %.3g, tol %.1e, cap %d), %d repeats, medians:\n", defaults.arapWeight,
      defaults.tolerance, defaults.maxIterations, repeats);
    std::printf("  time_total_s %.4f  (all frames fitted, with errors, frames in memory)\n", median(totals));
    std::printf("  time_correspondence_s %.4f\n", median(correspondence));
    std::printf("  time_fit_frame_median_s %.5f\n", median(fitMedians));
    std::printf("  time_error_frame_median_s %.5f\n", median(errorMedians));

    if (!weights.empty())
    {
      std::vector<std::vector<dmat::Vec3>> surfaceFrames;
      for (const auto& f : frames)
      {
        surfaceFrames.push_back(f.vertices);
      }
      const double surfaceAcceleration = meanAcceleration(surfaceFrames);
      std::printf("\n%8s %8s %11s %11s %9s %9s %8s %8s %7s %7s\n", "weight", "tol", "mean_err",
        "max_err", "it1_mean", "it2_mean", "jitter", "r_swing", "bound", "time_s");
      for (double w : weights)
      {
        for (double tol : tolerances)
        {
          dmat::FitParameters p = defaults;
          p.arapWeight = w;
          p.tolerance = tol;
          const dmat::SequenceResult result =
            dmat::fitSequence(dmat::framesInMemory(frames), medial, 0, p);
          double mean = 0.0, max = 0.0, it1 = 0.0, it2 = 0.0;
          int bound = 0;
          std::vector<std::vector<dmat::Vec3>> centers;
          for (const auto& f : result.frames)
          {
            mean += f.errors.mean / result.frames.size();
            max += f.errors.max / result.frames.size();
            it1 += static_cast<double>(f.stage1Iterations) / result.frames.size();
            it2 += static_cast<double>(f.stage2Iterations) / result.frames.size();
            bound = std::max(bound, f.radiiAtBound);
            centers.push_back(f.centers);
          }
          double swing = 0.0;
          for (int l = 0; l < medial.sphereCount(); ++l)
          {
            double lo = medial.radii[l], hi = medial.radii[l];
            for (const auto& f : result.frames)
            {
              lo = std::min(lo, f.radii[l]);
              hi = std::max(hi, f.radii[l]);
            }
            swing += (hi - lo) / medial.radii[l] / medial.sphereCount();
          }
          std::printf("%8.3g %8.1e %11.4e %11.4e %9.1f %9.1f %8.3f %8.3f %7d %7.2f\n", w, tol, mean,
            max, it1, it2, meanAcceleration(centers) / surfaceAcceleration, swing, bound,
            result.totalSeconds);
        }
      }
    }
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "dmat-bench-fit: error: %s\n", e.what());
    return 1;
  }
}

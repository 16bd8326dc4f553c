// The dmat-mat command: option values, the output file written atomically
// and checked before the transform, the sample budget, threads, and the
// --evaluate check of a .ma against the surface.
#include "TestSupport.h"
#include "ToolRunner.h"
#include "dmat/MaFile.h"
#include "dmat/ObjFile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

using namespace dmat;
using dmat_test::fileBytes;
using dmat_test::lineCount;
using dmat_test::ToolRun;

namespace
{
ToolRun runMat(const std::string& arguments, const std::string& prelude = "")
{
  return dmat_test::runTool("dmat-mat", arguments, prelude);
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

/// A capsule fine enough for a medial mesh of over 1 KiB at 20 spheres.
std::string writeCapsule(const std::string& dir)
{
  const std::string path = dir + "/capsule.obj";
  writeObjFile(path, dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, 12, 24));
  return path;
}

/// Two triangles in a plane: the transform fails on it (no inside).
std::string writeFlatSquare(const std::string& dir)
{
  TriangleSurface s;
  s.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::string path = dir + "/flat.obj";
  writeObjFile(path, s);
  return path;
}

bool noHiddenFiles(const std::string& dir)
{
  for (const auto& entry : std::filesystem::directory_iterator(dir))
  {
    if (entry.path().filename().string()[0] == '.')
    {
      return false;
    }
  }
  return true;
}
} // namespace

TEST(DmatMatCli, WritesTheMedialMeshAndReportsItsErrors)
{
  const dmat_test::TempDir tmp("mat-cli");
  const std::string surface = writeCapsule(tmp.path());
  const ToolRun run = runMat("--surface " + surface + " --spheres 20 --out " + tmp.path() + "/y.ma");
  ASSERT_EQ(run.status, 0) << run.output;
  // A capsule's Voronoi medial mesh lies on its axis: it may have fewer
  // spheres than asked for, which the tool reports.
  const int spheres = readMaFile(tmp.path() + "/y.ma").sphereCount();
  EXPECT_GE(spheres, 2);
  EXPECT_LE(spheres, 20);
  EXPECT_TRUE(contains(run.output, "spheres " + std::to_string(spheres) + " cones ")) << run.output;
  for (const char* key : {"threads ", "time_total_s ", "surface_to_envelope mean ", "envelope_to_surface mean "})
  {
    EXPECT_TRUE(contains(run.output, key)) << key << "\n" << run.output;
  }
  EXPECT_TRUE(noHiddenFiles(tmp.path()));
}

// Issue 11 item 4: `--out --quiet`-style values; "--no-refine" became a file.
TEST(DmatMatCli, AnOptionIsNotTakenAsTheValueOfTheOptionBefore)
{
  const dmat_test::TempDir tmp("mat-dashes");
  const std::string surface = writeCapsule(tmp.path());
  const ToolRun run = runMat("--surface " + surface + " --spheres 20 --out --no-refine", "cd " + tmp.path() + " &&");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_EQ(lineCount(run.output), 1) << run.output;
  EXPECT_TRUE(contains(run.output, "dmat-mat: error: --out expects a value, got the option '--no-refine'")) << run.output;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/--no-refine"));
}

// Issue 11 item 4: the output was checked only after the transform. The
// transform fails on a flat square: the output's error must come first.
TEST(DmatMatCli, TheOutputIsCheckedBeforeTheTransform)
{
  const dmat_test::TempDir tmp("mat-outcheck");
  const std::string flat = writeFlatSquare(tmp.path());
  std::filesystem::create_directories(tmp.path() + "/folder.ma");
  const std::pair<std::string, std::string> cases[] = {
    {tmp.path() + "/missing/y.ma", "y.ma: cannot write: the folder '" + tmp.path() + "/missing' does not exist"},
    {tmp.path() + "/folder.ma", "folder.ma: cannot write: it is a folder"},
  };
  for (const auto& [out, phrase] : cases)
  {
    const ToolRun run = runMat("--surface " + flat + " --spheres 20 --out " + out);
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_TRUE(contains(run.output, phrase)) << phrase << "\n" << run.output;
  }
  const ToolRun limited = runMat("--surface " + flat + " --spheres 20 --out " + tmp.path() + "/y.ma", "ulimit -f 0; trap '' XFSZ;");
  EXPECT_EQ(limited.status, 1) << limited.output;
  EXPECT_TRUE(contains(limited.output, "y.ma: cannot write: File too large")) << limited.output;
  EXPECT_TRUE(noHiddenFiles(tmp.path()));
}

// Issue 11 item 4: on a full disk dmat-mat truncated a good .ma in place.
// With files limited to 1 KiB the new 20-sphere .ma cannot be written
// (the 1-byte probe can): the earlier, smaller file must stay as it was.
TEST(DmatMatCli, AFailedWriteLeavesTheEarlierFileIntact)
{
  const dmat_test::TempDir tmp("mat-atomic");
  const std::string surface = writeCapsule(tmp.path());
  const std::string out = tmp.path() + "/y.ma";
  ASSERT_EQ(runMat("--surface " + surface + " --spheres 4 --out " + out).status, 0);
  const std::string before = fileBytes(out);
  ASSERT_LT(before.size(), 1024u);
  const ToolRun run = runMat("--surface " + surface + " --spheres 20 --out " + out, "ulimit -f 1; trap '' XFSZ;");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "y.ma: cannot write: File too large")) << run.output;
  EXPECT_EQ(fileBytes(out), before);
  EXPECT_TRUE(noHiddenFiles(tmp.path()));
  // A device that is full: written in place (never renamed over), and the
  // error says why.
  if (std::filesystem::exists("/dev/full"))
  {
    const ToolRun full = runMat("--surface " + surface + " --spheres 20 --out /dev/full");
    EXPECT_EQ(full.status, 1) << full.output;
    EXPECT_TRUE(contains(full.output, "/dev/full: cannot write: No space left on device")) << full.output;
    EXPECT_TRUE(std::filesystem::is_character_file("/dev/full"));
  }
}

// Issue 11 item 5: --extra-samples 100 took 187 s and 4.5 GB on the 8431-vertex
// horse. The cost is estimated from the vertex count before the transform;
// beyond the machine's memory the run is refused at once.
TEST(DmatMatCli, ExtraSamplesBeyondTheMachinesMemoryAreRefused)
{
  const dmat_test::TempDir tmp("mat-budget");
  const std::string path = tmp.path() + "/fine.obj";
  const TriangleSurface sphere = dmat_test::sphereSurface(Vec3(0, 0, 0), 1.0, 7); // 163842 vertices
  ASSERT_EQ(sphere.vertices.size(), 163842u);
  // 163842 x 101 samples at about 5.3 kB each: 88 GB.
  const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
  if (memory > 80e9)
  {
    GTEST_SKIP() << "this machine has " << memory / 1e9 << " GB: the estimate would fit";
  }
  writeObjFile(path, sphere);
  const ToolRun run = runMat("--surface " + path + " --spheres 20 --extra-samples 100 --out " + tmp.path() + "/y.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "--extra-samples 100: 1.65e+07 samples would need about 87.7 GB, more than this machine's")) << run.output;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/y.ma"));
}

// Issue 11 item 5: OMP_NUM_THREADS=100000 segfaulted inside libgomp. Any
// --threads gives the same bytes.
TEST(DmatMatCli, ThreadCountsAreClampedAndGiveIdenticalOutputs)
{
  const dmat_test::TempDir tmp("mat-threads");
  const std::string surface = writeCapsule(tmp.path());
  std::string first;
  for (const char* threads : {"1", "2", "3"})
  {
    const std::string out = tmp.path() + "/y" + threads + ".ma";
    const ToolRun run = runMat("--surface " + surface + " --spheres 20 --no-envelope-check --threads " + std::string(threads) + " --out " + out);
    ASSERT_EQ(run.status, 0) << run.output;
    const std::string bytes = fileBytes(out);
    ASSERT_FALSE(bytes.empty());
    if (first.empty())
    {
      first = bytes;
    }
    EXPECT_EQ(bytes, first) << threads << " threads";
  }
  const ToolRun crowded = runMat("--surface " + surface + " --spheres 20 --out " + tmp.path() + "/y.ma", "OMP_NUM_THREADS=100000");
  ASSERT_EQ(crowded.status, 0) << crowded.output;
  EXPECT_TRUE(contains(crowded.output, "dmat-mat: note: OMP_NUM_THREADS asks for 100000 threads")) << crowded.output;
  EXPECT_EQ(fileBytes(tmp.path() + "/y.ma"), first);
}

// Issue 11 items 3 and 6: --evaluate of a .ma far from the surface, and a
// folder given as the surface.
TEST(DmatMatCli, EvaluateChecksTheSpheresAgainstTheSurfaceAndFoldersSaySo)
{
  const dmat_test::TempDir tmp("mat-evaluate");
  const std::string surface = writeCapsule(tmp.path());
  std::ofstream(tmp.path() + "/far.ma") << "2 1 0\nv 0 0 0 0.5\nv 2 0 500 0.3\ne 0 1\n";
  ToolRun run = runMat("--surface " + surface + " --evaluate " + tmp.path() + "/far.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "far.ma:3: sphere 1's centre lies ")) << run.output;
  std::filesystem::create_directories(tmp.path() + "/shape.obj");
  run = runMat("--surface " + tmp.path() + "/shape.obj --evaluate " + tmp.path() + "/far.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "shape.obj: is a folder, not a file")) << run.output;
}

TEST(DmatMatCli, VerticesInNoTriangleAreLeftOutWithANote)
{
  // A stray vertex at 1e10 once failed with "no Voronoi vertex ... is inside
  // the shape" (issue 11); now the clean surface's medial mesh and errors.
  const dmat_test::TempDir tmp("mat-cli");
  const std::string surface = writeCapsule(tmp.path());
  const std::string stray = tmp.path() + "/stray.obj";
  std::ofstream(stray) << "v 1e10 0 0\n" << fileBytes(surface);
  const ToolRun a = runMat("--surface " + surface + " --spheres 20 --out " + tmp.path() + "/a.ma");
  // The stray vertex is the first: every face index of the file is shifted.
  std::string shifted;
  {
    std::istringstream in(fileBytes(surface));
    for (std::string line; std::getline(in, line);)
    {
      if (line.rfind("f ", 0) == 0)
      {
        std::istringstream face(line.substr(2));
        shifted += "f";
        for (int i; face >> i;)
        {
          shifted += " " + std::to_string(i + 1);
        }
        shifted += "\n";
      }
      else
      {
        shifted += line + "\n";
      }
    }
  }
  std::ofstream(stray) << "v 1e10 0 0\n" << shifted;
  const ToolRun b = runMat("--surface " + stray + " --spheres 20 --out " + tmp.path() + "/b.ma");
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_TRUE(contains(b.output, "in no triangle: they are left out")) << b.output;
  EXPECT_FALSE(contains(a.output, "in no triangle")) << a.output;
  EXPECT_EQ(fileBytes(tmp.path() + "/b.ma"), fileBytes(tmp.path() + "/a.ma"));
  const auto errorLine = [](const std::string& output) {
    const std::size_t at = output.find("surface_to_envelope");
    return output.substr(at, output.find('\n', at) - at);
  };
  EXPECT_EQ(errorLine(b.output), errorLine(a.output));
}

TEST(DmatMatCli, SphereCountsFollowTheOneRuleOfEveryFrontEnd)
{
  // 2 to 100000 in both tools and both filters (MedialAxisTransform once
  // turned 0 and -5 into 2 silently).
  const dmat_test::TempDir tmp("mat-spheres");
  const std::string surface = writeCapsule(tmp.path());
  for (const char* bad : {"1", "0", "-5", "100001"})
  {
    const ToolRun run =
      runMat("--surface " + surface + " --spheres " + bad + " --out " + tmp.path() + "/y.ma");
    EXPECT_EQ(run.status, 1) << bad << "\n" << run.output;
    EXPECT_TRUE(contains(run.output,
      std::string("--spheres must be at least 2 and at most 100000 spheres, got ") + bad))
      << run.output;
    EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/y.ma"));
  }
}

TEST(DmatMatCli, FailuresOfTheTransformSayWhatIsWrongWithoutInternalNames)
{
  // Issue 11 item 6: "innerVoronoiMedialMesh: no Voronoi vertex ..." named
  // a function a user has never heard of.
  const dmat_test::TempDir tmp("mat-flat");
  const ToolRun run = runMat(
    "--surface " + writeFlatSquare(tmp.path()) + " --spheres 4 --out " + tmp.path() + "/y.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "the surface encloses no volume")) << run.output;
  // No camelCase identifier followed by a colon (a function name).
  const std::regex functionName("[a-z]+[A-Z][A-Za-z]*:");
  EXPECT_FALSE(std::regex_search(run.output, functionName)) << run.output;
  EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/y.ma"));
}

// The dmat-fit command: outputs, timing lines, and one-line errors.
#include "TestSupport.h"
#include "dmat/MaFile.h"
#include "dmat/ObjFile.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace dmat;

namespace
{
struct CommandResult
{
  int status = -1;
  std::string output; ///< stdout and stderr
};

CommandResult runFit(const std::string& arguments)
{
  const std::string command =
    std::string(DMAT_BINARY_DIR) + "/bin/dmat-fit " + arguments + " 2>&1";
  CommandResult run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
  {
    return run;
  }
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
  {
    run.output.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

/// Three capsule frames (moved rigidly) as OBJ files named so that string
/// order and numeric order differ, plus the capsule's .ma in frame 1's pose.
void writeCapsuleSequence(const std::string& dir)
{
  const TriangleSurface s = dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, 6, 12);
  const char* names[] = {"f9.obj", "f10.obj", "f11.obj"};
  for (int k = 0; k < 3; ++k)
  {
    writeObjFile(dir + "/" + names[k],
      dmat_test::movedRigidly(s, dmat_test::rotationAbout(Vec3(0, 0, 1), 0.2 * k), Vec3(0.1 * k, 0, 0)));
  }
  MedialMesh m;
  const Mat3 q = dmat_test::rotationAbout(Vec3(0, 0, 1), 0.2);
  m.centers = {q * Vec3(0, 0, 0) + Vec3(0.1, 0, 0), q * Vec3(2, 0, 0) + Vec3(0.1, 0, 0)};
  m.radii = {0.5, 0.3};
  m.edges = {{0, 1}};
  writeMaFile(dir + "/capsule.ma", m);
}

int lineCount(const std::string& text)
{
  int n = 0;
  for (char c : text)
  {
    n += c == '\n';
  }
  return n;
}
} // namespace

TEST(DmatFitCli, WritesEveryFrameAndTheErrorTable)
{
  const dmat_test::TempDir tmp("cli");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const CommandResult run = runFit("--frames-dir " + dir + " --medial " + dir + "/capsule.ma --reference-frame 1 --tolerance 1e-12 --max-iterations 200 --out " + dir + "/out");
  ASSERT_EQ(run.status, 0) << run.output;
  for (const char* key : {"time_correspondence_s ", "time_fit_frame_median_s ",
         "time_error_frame_median_s ", "time_total_s "})
  {
    EXPECT_NE(run.output.find(key), std::string::npos) << key;
  }
  std::ifstream csv(dir + "/out/errors.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "frame,mean,rms,max,iterations,energy,stage2_dropped");
  int rows = 0;
  for (std::string line; std::getline(csv, line); ++rows)
  {
    int frame, iterations;
    double mean, rms, max, energy;
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%d,%lf", &frame, &mean, &rms, &max,
                &iterations, &energy), 6) << line;
    EXPECT_EQ(frame, rows);
    EXPECT_LE(mean, rms);
    EXPECT_LE(rms, max);
    EXPECT_LT(max, 1e-6); // the capsule is exact in every frame
    EXPECT_GT(iterations, 0);
  }
  EXPECT_EQ(rows, 3);
  // Frames are ordered numerically (f9, f10, f11): frame 2 is the one rotated
  // by 0.4 about z, so its first sphere sits at (0.2, 0, 0).
  const MedialMesh last = readMaFile(dir + "/out/frame_0002.ma");
  EXPECT_LT((last.centers[0] - Vec3(0.2, 0, 0)).norm(), 1e-6);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/frame_0000.ma"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/frame_0001.ma"));
}

TEST(DmatFitCli, BadArgumentsGiveAOneLineErrorAndANonZeroExit)
{
  const dmat_test::TempDir tmp("cli");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const std::string ma = " --medial " + dir + "/capsule.ma";
  std::ofstream(dir + "/broken.ma") << "2 1 0\nv 0 0 0 1\nv 1 0 0 x\ne 0 1\n";
  const std::pair<std::string, std::string> cases[] = {
    {"", "no frames"},
    {"--frames-dir " + dir + ma + " --spheres 10", "give --medial or --spheres, not both"},
    {"--frames-dir " + dir + " --spheres 1", "--spheres must be at least 2"},
    {"--frames-dir " + dir + ma + " --reference-frame 3", "--reference-frame 3 is out of range"},
    {"--frames-dir " + dir + ma + " --arap-weight 0", "ARAP weight must be positive"},
    {"--frames-dir " + dir + ma + " --arap-weight abc", "--arap-weight expects a number"},
    {"--frames-dir " + dir + ma + " --max-iterations 1.5", "--max-iterations expects an integer"},
    {"--frames-dir " + dir + ma + " --correspondence nearest", "unknown correspondence rule"},
    {"--frames-dir " + dir + ma + " --bogus", "unknown argument '--bogus'"},
    {"--frames-dir " + dir + "/nowhere" + ma, "is not a directory"},
    {"--frames " + dir + "/f9.obj " + dir + "/missing.obj" + ma, "missing.obj"},
    {"--frames-dir " + dir + " --medial " + dir + "/broken.ma", "broken.ma:3:"},
    {"--frames-dir " + dir + " --medial", "--medial expects a value"},
  };
  for (const auto& [arguments, phrase] : cases)
  {
    const CommandResult run = runFit(arguments);
    EXPECT_NE(run.status, 0) << arguments;
    EXPECT_EQ(lineCount(run.output), 1) << arguments << "\n" << run.output;
    EXPECT_EQ(run.output.rfind("dmat-fit: error: ", 0), 0u) << run.output;
    EXPECT_NE(run.output.find(phrase), std::string::npos) << arguments << "\n" << run.output;
  }
}

TEST(DmatFitCli, WithoutAReferenceMeshItComputesOneOnTheReferenceFrame)
{
  const dmat_test::TempDir tmp("cli-mat");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const CommandResult run = runFit("--frames-dir " + dir + " --spheres 6 --out " + dir + "/out");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("time_medial_axis_s "), std::string::npos);
  const MedialMesh first = readMaFile(dir + "/out/frame_0000.ma");
  EXPECT_EQ(first.sphereCount(), 6);
}

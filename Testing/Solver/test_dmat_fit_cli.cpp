// The dmat-fit command: outputs, timing lines, and one-line errors.
#include "TestSupport.h"
#include "dmat/MaFile.h"
#include "dmat/ObjFile.h"

#include <gtest/gtest.h>

#include "ToolRunner.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

using namespace dmat;

namespace
{
using dmat_test::fileBytes;
using dmat_test::lineCount;
using dmat_test::ToolRun;

ToolRun runFit(const std::string& arguments, const std::string& prelude = "")
{
  return dmat_test::runTool("dmat-fit", arguments, prelude);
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

/// `count` capsule frames f0.obj ... (a slow rotation about z) and the
/// capsule's .ma in frame 0's pose, for runs whose outputs must be compared.
void writeCapsuleFrames(const std::string& dir, int count, int rings = 6, int segments = 12)
{
  const TriangleSurface s =
    dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, rings, segments);
  for (int k = 0; k < count; ++k)
  {
    writeObjFile(dir + "/f" + std::to_string(k) + ".obj",
      dmat_test::movedRigidly(s, dmat_test::rotationAbout(Vec3(0, 0, 1), 0.05 * k), Vec3(0.02 * k, 0, 0)));
  }
  MedialMesh m;
  m.centers = {Vec3(0, 0, 0), Vec3(2, 0, 0)};
  m.radii = {0.5, 0.3};
  m.edges = {{0, 1}};
  writeMaFile(dir + "/capsule.ma", m);
}

/// The regular files of a folder by name, with their bytes.
std::map<std::string, std::string> folderContents(const std::string& dir)
{
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
  {
    files[entry.path().filename().string()] = fileBytes(entry.path().string());
  }
  return files;
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}
} // namespace

TEST(DmatFitCli, WritesEveryFrameAndTheErrorTable)
{
  const dmat_test::TempDir tmp("cli");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const ToolRun run = runFit("--frames-dir " + dir + " --medial " + dir + "/capsule.ma --reference-frame 1 --tolerance 1e-12 --max-iterations 200 --out " + dir + "/out");
  ASSERT_EQ(run.status, 0) << run.output;
  for (const char* key : {"time_correspondence_s ", "time_fit_frame_median_s ",
         "time_error_frame_median_s ", "time_total_s "})
  {
    EXPECT_NE(run.output.find(key), std::string::npos) << key;
  }
  std::ifstream csv(dir + "/out/errors.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "frame,mean,rms,max,iterations,energy,stage2_dropped,start,rounds,"
                    "kept_round,strong_prior_refit,other_start,damping_retries");
  int rows = 0;
  for (std::string line; std::getline(csv, line); ++rows)
  {
    int frame, iterations, dropped, rounds, kept, strong, other, retries;
    double mean, rms, max, energy;
    char start[16] = {};
    ASSERT_EQ(std::sscanf(line.c_str(), "%d,%lf,%lf,%lf,%d,%lf,%d,%15[a-z],%d,%d,%d,%d,%d", &frame,
                &mean, &rms, &max, &iterations, &energy, &dropped, start, &rounds, &kept, &strong,
                &other, &retries), 13) << line;
    // The reference frame (1) starts from the reference mesh, the others from
    // a neighbour's fit or the carried reference mesh; the kept round is one
    // of those run (0: the start itself); the capsule needs no safeguard.
    EXPECT_EQ(std::string(start) == "transferred" || std::string(start) == "neighbour", true)
      << line;
    if (frame == 1)
    {
      EXPECT_EQ(std::string(start), "transferred");
    }
    EXPECT_GE(rounds, 1);
    EXPECT_LE(rounds, 11);
    EXPECT_GE(kept, 0);
    EXPECT_LE(kept, rounds);
    EXPECT_EQ(dropped + strong + other + retries, 0) << line;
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
    {"--frames-dir " + dir + ma + " --update-arap-weight 0",
      "ARAP weight after footprint updates must be positive"},
    {"--frames-dir " + dir + ma + " --update-arap-weight x", "--update-arap-weight expects a number"},
    {"--frames-dir " + dir + ma + " --max-iterations 1.5", "--max-iterations expects an integer"},
    {"--frames-dir " + dir + ma + " --correspondence nearest", "unknown correspondence rule"},
    {"--frames-dir " + dir + ma + " --bogus", "unknown argument '--bogus'"},
    {"--frames-dir " + dir + "/nowhere" + ma, "is not a directory"},
    {"--frames " + dir + "/f9.obj " + dir + "/missing.obj" + ma, "missing.obj"},
    {"--frames-dir " + dir + " --medial " + dir + "/broken.ma", "broken.ma:3:"},
    {"--frames-dir " + dir + " --medial", "--medial expects a value"},
    {"--frames-dir " + dir + ma + " --threads -1", "--threads must be 0 (all cores) or positive"},
    {"--frames-dir " + dir + ma + " --threads two", "--threads expects an integer"},
    {"--frames-dir " + dir + ma + " --sequence-spheres 0.1",
      "--sequence-spheres places spheres of the computed reference medial mesh"},
    {"--frames-dir " + dir + " --sequence-spheres 0.6", "--sequence-spheres must be in [0, 0.5]"},
    {"--frames-dir " + dir + " --sequence-spheres x", "--sequence-spheres expects a number"},
  };
  for (const auto& [arguments, phrase] : cases)
  {
    const ToolRun run = runFit(arguments);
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
  const ToolRun run = runFit("--frames-dir " + dir + " --spheres 6 --out " + dir + "/out");
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("time_medial_axis_s "), std::string::npos);
  const MedialMesh first = readMaFile(dir + "/out/frame_0000.ma");
  EXPECT_EQ(first.sphereCount(), 6);
  EXPECT_FALSE(contains(run.output, "placed by the sequence")) << run.output; // none below 20
}

// The last tenth of the spheres is placed by the sequence (its two rounds in
// the refinement table); --sequence-spheres 0 makes all of them on the
// reference frame. Both have the asked-for spheres in every frame.
TEST(DmatFitCli, ATenthOfTheSpheresIsPlacedByTheSequence)
{
  const dmat_test::TempDir tmp("cli-placed");
  const std::string dir = tmp.path();
  std::string frames = " --frames";
  for (const char* k : {"00", "05", "11"})
  {
    frames += " " + std::string(DMAT_SOURCE_DIR) + "/Data/bending-tube/tube_" + k + ".obj";
  }
  const ToolRun placed = runFit(frames + " --spheres 30 --out " + dir + "/placed");
  ASSERT_EQ(placed.status, 0) << placed.output;
  EXPECT_TRUE(contains(placed.output,
    "spheres placed by the sequence: 3 of 30 (the reference frame's medial axis transform had 27)"))
    << placed.output;
  EXPECT_TRUE(contains(placed.output, "refinement: no target")) << placed.output;
  const ToolRun all = runFit(frames + " --spheres 30 --sequence-spheres 0 --out " + dir + "/all");
  ASSERT_EQ(all.status, 0) << all.output;
  EXPECT_FALSE(contains(all.output, "placed by the sequence")) << all.output;
  for (const char* out : {"/placed/frame_", "/all/frame_"})
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(readMaFile(dir + out + "000" + std::to_string(k) + ".ma").sphereCount(), 30)
        << out << k;
    }
  }
}

// Issue 11 item 4: `--out --quiet` made a folder named "--quiet".
TEST(DmatFitCli, AnOptionIsNotTakenAsTheValueOfTheOptionBefore)
{
  const dmat_test::TempDir tmp("cli-dashes");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const std::string ma = " --medial " + dir + "/capsule.ma";
  for (const std::string& arguments :
    {"--frames-dir " + dir + ma + " --out --quiet", "--frames-dir " + dir + " --medial --quiet",
      "--frames-dir --out" + ma})
  {
    const ToolRun run = runFit(arguments, "cd " + dir + " &&");
    EXPECT_EQ(run.status, 1) << arguments << "\n" << run.output;
    EXPECT_EQ(lineCount(run.output), 1) << run.output;
    EXPECT_TRUE(contains(run.output, "expects a value, got the option '--")) << run.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/--quiet"));
}

// Issue 11 item 4: the output folder was checked only after the whole fit.
// Here the fit itself would fail (frame 1 has other triangles): the folder's
// error must come first, so it is checked before anything is computed.
TEST(DmatFitCli, TheOutputFolderIsCheckedBeforeTheFit)
{
  const dmat_test::TempDir tmp("cli-outcheck");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const TriangleSurface other = dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, 5, 12);
  writeObjFile(dir + "/f10.obj", other);
  std::ofstream(dir + "/plain-file") << "x";
  const std::string ma = " --medial " + dir + "/capsule.ma";
  {
    const ToolRun run = runFit("--frames-dir " + dir + ma + " --out " + dir + "/plain-file/out");
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_TRUE(contains(run.output, dir + "/plain-file/out: cannot create the folder")) << run.output;
    EXPECT_FALSE(contains(run.output, "triangles")) << run.output;
  }
  {
    const ToolRun run = runFit("--frames-dir " + dir + ma + " --out " + dir + "/plain-file");
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_TRUE(contains(run.output, "plain-file: is a file, not a folder")) << run.output;
  }
  {
    // No file may grow at all: even the probe byte fails, with the OS's reason.
    const ToolRun run = runFit("--frames-dir " + dir + ma + " --out " + dir + "/out", "ulimit -f 0; trap '' XFSZ;");
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_TRUE(contains(run.output, "cannot write in this folder: File too large")) << run.output;
    EXPECT_FALSE(contains(run.output, "triangles")) << run.output;
  }
}

// Issue 11 item 4: a shorter run into an old folder left the old run's frame
// files beside the new errors.csv.
TEST(DmatFitCli, FrameFilesOfAnEarlierLongerRunAreRemovedAndReported)
{
  const dmat_test::TempDir tmp("cli-stale");
  const std::string dir = tmp.path();
  std::filesystem::create_directories(dir + "/long");
  std::filesystem::create_directories(dir + "/short");
  writeCapsuleFrames(dir + "/long", 5);
  writeCapsuleFrames(dir + "/short", 3);
  const std::string out = dir + "/out";
  ASSERT_EQ(runFit("--frames-dir " + dir + "/long --medial " + dir + "/long/capsule.ma --out " + out).status, 0);
  std::ofstream(out + "/notes.txt") << "mine";
  ASSERT_TRUE(std::filesystem::exists(out + "/frame_0004.ma"));
  const ToolRun run = runFit("--frames-dir " + dir + "/short --medial " + dir + "/short/capsule.ma --out " + out);
  ASSERT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(contains(run.output, "removed 2 frame files of an earlier run")) << run.output;
  EXPECT_TRUE(contains(run.output, "frame_0003.ma ... frame_0004.ma")) << run.output;
  const std::map<std::string, std::string> files = folderContents(out);
  std::vector<std::string> names;
  for (const auto& [name, bytes] : files)
  {
    names.push_back(name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"errors.csv", "frame_0000.ma", "frame_0001.ma",
                     "frame_0002.ma", "notes.txt"}));
  EXPECT_EQ(lineCount(files.at("errors.csv")), 4); // header + 3 frames
  EXPECT_EQ(files.at("notes.txt"), "mine");        // not a frame file: left alone
}

// Issue 11 item 4: a write failure half-way left two runs mixed and a
// truncated errors.csv. Here every frame file (under 1 KiB) can be written
// but errors.csv (over 1 KiB with 24 frames) cannot, so the failure comes
// after 24 files were written: the earlier run's files must all be intact,
// with no temporary file left, and the error must give the OS's reason.
TEST(DmatFitCli, AFailedWriteLeavesTheEarlierOutputIntact)
{
  const dmat_test::TempDir tmp("cli-atomic");
  const std::string dir = tmp.path();
  writeCapsuleFrames(dir, 24);
  const std::string out = dir + "/out";
  const std::string base = "--frames-dir " + dir + " --medial " + dir + "/capsule.ma --out " + out;
  ASSERT_EQ(runFit(base).status, 0);
  const std::map<std::string, std::string> before = folderContents(out);
  ASSERT_EQ(before.size(), 25u);
  ASSERT_GT(before.at("errors.csv").size(), 1024u);
  for (const auto& [name, bytes] : before)
  {
    if (name != "errors.csv")
    {
      ASSERT_LT(bytes.size(), 1024u) << name;
    }
  }
  // Another fit (other spheres in every frame), with files limited to 1 KiB.
  const ToolRun run =
    runFit(base + " --footprint-updates 0 --max-iterations 1 --no-radii", "ulimit -f 1; trap '' XFSZ;");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, out + "/errors.csv: cannot write: File too large")) << run.output;
  EXPECT_EQ(folderContents(out), before);
  // Without the limit, the same run replaces every file.
  ASSERT_EQ(runFit(base + " --footprint-updates 0 --max-iterations 1 --no-radii").status, 0);
  const std::map<std::string, std::string> after = folderContents(out);
  EXPECT_EQ(after.size(), before.size());
  EXPECT_NE(after.at("frame_0023.ma"), before.at("frame_0023.ma"));
}

// Issue 11 item 5: OMP_NUM_THREADS=100000 crashed inside libgomp; --threads
// is new. The outputs must be byte-identical for any thread count (on a
// machine with fewer cores than asked for, the count is clamped, and says so).
TEST(DmatFitCli, ThreadCountsAreClampedAndGiveIdenticalOutputs)
{
  const dmat_test::TempDir tmp("cli-threads");
  const std::string dir = tmp.path();
  // 1.1k vertices: the parallel loops (correspondences, errors) split the
  // work. The medial axis transform's threads are dmat-mat's test.
  writeCapsuleFrames(dir, 4, 24, 48);
  std::map<std::string, std::string> first;
  for (const char* threads : {"1", "2", "3"})
  {
    const std::string out = dir + "/out" + threads;
    const ToolRun run = runFit("--frames-dir " + dir + " --medial " + dir + "/capsule.ma --threads " + threads + " --out " + out);
    ASSERT_EQ(run.status, 0) << run.output;
    const int used = std::stoi(run.output.substr(run.output.find("\nthreads ") + 9));
    EXPECT_GE(used, 1);
    EXPECT_LE(used, std::stoi(threads));
    const std::map<std::string, std::string> files = folderContents(out);
    EXPECT_EQ(files.size(), 5u);
    if (first.empty())
    {
      first = files;
    }
    else
    {
      EXPECT_EQ(files, first) << threads << " threads";
    }
  }
  const ToolRun crowded = runFit("--frames-dir " + dir + " --medial " + dir + "/capsule.ma", "OMP_NUM_THREADS=100000");
  ASSERT_EQ(crowded.status, 0) << crowded.output;
  EXPECT_TRUE(contains(crowded.output, "dmat-fit: note: OMP_NUM_THREADS asks for 100000 threads, more than the")) << crowded.output;
}

// Issue 11 item 6: "frame 30 has different triangles" for 0031.obj.
TEST(DmatFitCli, FrameErrorsNameTheFile)
{
  const dmat_test::TempDir tmp("cli-names");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const TriangleSurface other = dmat_test::capsuleSurface(Vec3(0, 0, 0), 0.5, Vec3(2, 0, 0), 0.3, 5, 12);
  writeObjFile(dir + "/f10.obj", other);
  const ToolRun run = runFit("--frames-dir " + dir + " --medial " + dir + "/capsule.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "frame 1 (f10.obj) has ")) << run.output;
}

// Issue 11 item 6: a name without digits sorted first and silently became
// frame 0 (the default reference frame); equal numbers were ordered by text.
TEST(DmatFitCli, FramesDirRefusesNamesWithoutOrWithTheSameNumber)
{
  const dmat_test::TempDir tmp("cli-unnumbered");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const std::string ma = " --medial " + dir + "/capsule.ma";
  std::filesystem::copy_file(dir + "/f9.obj", dir + "/rest.obj");
  ToolRun run = runFit("--frames-dir " + dir + ma);
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "'rest.obj' has no frame number in its name")) << run.output;
  std::filesystem::remove(dir + "/rest.obj");
  std::filesystem::copy_file(dir + "/f9.obj", dir + "/f09.obj");
  run = runFit("--frames-dir " + dir + ma);
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "'f09.obj' and 'f9.obj' have the same frame number 9")) << run.output;
  // Names without any digits: alphabetical, with a note.
  const dmat_test::TempDir plain("cli-plain");
  for (const char* name : {"b.obj", "a.obj"})
  {
    std::filesystem::copy_file(dir + "/f10.obj", plain.path() + "/" + name);
  }
  run = runFit("--frames-dir " + plain.path() + ma);
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_TRUE(contains(run.output, "frames in alphabetical order, frame 0 = a.obj")) << run.output;
}

// Issue 11 item 6: a folder given as a file reported "no vertices" or "read
// error"; the fit also ran up to a missing last frame before saying so.
TEST(DmatFitCli, AFolderGivenAsAFileSaysSo)
{
  const dmat_test::TempDir tmp("cli-folder");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  std::filesystem::create_directories(dir + "/sub.obj");
  std::filesystem::create_directories(dir + "/sub.ma");
  const std::string frames = "--frames " + dir + "/f9.obj " + dir + "/f10.obj ";
  ToolRun run = runFit(frames + dir + "/sub.obj --medial " + dir + "/capsule.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "sub.obj' is a folder, not an OBJ file")) << run.output;
  run = runFit(frames + "--medial " + dir + "/sub.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, dir + "/sub.ma: is a folder, not a file")) << run.output;
  run = runFit(frames + dir + "/absent.obj --medial " + dir + "/capsule.ma");
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_TRUE(contains(run.output, "absent.obj' does not exist")) << run.output;
  EXPECT_FALSE(contains(run.output, "time_")) << run.output;
}

// Issue 11 item 3: a .ma with a centre at 1e300 gave NaN errors and exit 0,
// a radius of 1e300 errors of 3.9e299 and inf. The parser rejects what cannot
// be squared; dmat-fit rejects spheres far outside the surface's box; both
// name the file and the line.
TEST(DmatFitCli, AbsurdSpheresAreRejectedWithFileAndLine)
{
  const dmat_test::TempDir tmp("cli-absurd");
  const std::string dir = tmp.path();
  writeCapsuleSequence(dir);
  const std::pair<std::string, std::string> cases[] = {
    {"2 1 0\nv 0 0 0 0.5\nv 1e300 0 0 0.3\ne 0 1\n", "huge.ma:3: coordinate '1e300' is too large"},
    {"2 1 0\nv 0 0 0 1e300\nv 2 0 0 0.3\ne 0 1\n", "huge.ma:2: radius '1e300' is too large"},
    {"# far\n2 1 0\nv 0 0 0 0.5\nv 2 0 1e6 0.3\ne 0 1\n",
      "huge.ma:4: sphere 1's centre lies 3.19e+05 bounding-box diagonals outside the surface's box"},
    {"2 1 0\nv 0 0 0 1e4\nv 2 0 0 0.3\ne 0 1\n",
      "huge.ma:2: sphere 0's radius is 3.19e+03 bounding-box diagonals of the surface"},
  };
  for (const auto& [text, phrase] : cases)
  {
    std::ofstream(dir + "/huge.ma") << text;
    const ToolRun run = runFit("--frames-dir " + dir + " --medial " + dir + "/huge.ma");
    EXPECT_EQ(run.status, 1) << run.output;
    EXPECT_EQ(lineCount(run.output), 1) << run.output;
    EXPECT_TRUE(contains(run.output, phrase)) << phrase << "\n" << run.output;
  }
}

TEST(DmatFitCli, VerticesInNoTriangleAreLeftOutWithANote)
{
  // A stray `v` line once counted as surface: it inflated the diagonal, so
  // the errors looked better than the clean run's (issue 11).
  const dmat_test::TempDir tmp("cli");
  const std::string dir = tmp.path();
  std::filesystem::create_directories(dir + "/clean");
  std::filesystem::create_directories(dir + "/stray");
  writeCapsuleFrames(dir + "/clean", 3);
  for (int k = 0; k < 3; ++k)
  {
    const std::string name = "/f" + std::to_string(k) + ".obj";
    std::ofstream(dir + "/stray" + name) << fileBytes(dir + "/clean" + name) << "v 10 0 0\n";
  }
  // Both without --medial: the medial axis transform too must ignore it.
  const std::string common = " --spheres 8 --arap-weight 0.1";
  const ToolRun clean = runFit("--frames-dir " + dir + "/clean" + common + " --out " + dir + "/a");
  const ToolRun stray = runFit("--frames-dir " + dir + "/stray" + common + " --out " + dir + "/b");
  ASSERT_EQ(clean.status, 0) << clean.output;
  ASSERT_EQ(stray.status, 0) << stray.output;
  EXPECT_FALSE(contains(clean.output, "in no triangle")) << clean.output;
  EXPECT_TRUE(contains(stray.output,
    "note: 1 of the 207 vertices of " + dir + "/stray/f0.obj are in no triangle"))
    << stray.output;
  // The same fit: the same table and the same medial meshes, byte for byte.
  EXPECT_EQ(fileBytes(dir + "/b/errors.csv"), fileBytes(dir + "/a/errors.csv"));
  EXPECT_EQ(fileBytes(dir + "/b/frame_0002.ma"), fileBytes(dir + "/a/frame_0002.ma"));
  EXPECT_FALSE(fileBytes(dir + "/a/errors.csv").empty());
}

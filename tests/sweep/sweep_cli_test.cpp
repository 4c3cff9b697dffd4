// omnisim sweep and merge as a user runs them (docs/sweeps.md): the local process pool and GNU
// parallel give the same per-job metrics and the same merged files, a killed sweep resumes
// with only its unfinished jobs, a failing job is retried then reported with its stderr.
#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_runner.h"

namespace omnisim::sweep {
namespace {

namespace fs = std::filesystem;
using omnisim::testing::RunOmnisim;

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_sweep_cli" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// metrics.json without its wall-clock lines (docs/scenarios.md, Determinism).
std::string WithoutWallClock(const std::string& json) {
  std::istringstream in(json);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("\"timing.") == std::string::npos && line.find("time_ms") == std::string::npos) out += line + "\n";
  }
  return out;
}

std::string SweepFile(const std::string& name, const std::string& extra = "") {
  return omnisim::testing::WriteTempFile(
      name, "scenario: waypoint_odometry\nseeds: [1, 2]\naxes:\n  duration: [2, 3]\n" + extra);
}

std::string Q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(SweepCli, LocalAndParallelGiveTheSameJobsAndMergedFiles) {
  const std::string sweep = SweepFile("same.yaml");
  const fs::path local = Fresh("local"), parallel = Fresh("parallel");
  const auto l = RunOmnisim("sweep " + sweep + " --out " + Q(local) + " --jobs 2 --no-progress");
  ASSERT_EQ(l.exit_code, 0) << l.out << l.err;
  EXPECT_NE(l.out.find("4 of 4 jobs done (0 before this run), 0 failed"), std::string::npos) << l.out;
  const auto p = RunOmnisim("sweep " + sweep + " --out " + Q(parallel) + " --engine parallel --jobs 2 --no-progress");
  ASSERT_EQ(p.exit_code, 0) << p.out << p.err;
  EXPECT_TRUE(fs::exists(parallel / "parallel.joblog"));

  std::istringstream lines(Read(local / "jobs.txt"));
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    EXPECT_NE(line.find(" sweep-job " + (local / "jobs" / ("0000" + std::to_string(count))).string()), std::string::npos)
        << line;
    ++count;
  }
  EXPECT_EQ(count, 4);
  for (const char* job : {"00000", "00001", "00002", "00003"}) {
    const std::string a = Read(local / "jobs" / job / "out" / "metrics.json");
    ASSERT_FALSE(a.empty()) << job;
    EXPECT_EQ(WithoutWallClock(a), WithoutWallClock(Read(parallel / "jobs" / job / "out" / "metrics.json"))) << job;
    EXPECT_EQ(Read(local / "jobs" / job / "out" / "truth.csv"), Read(parallel / "jobs" / job / "out" / "truth.csv"));
    EXPECT_EQ(Read(local / "jobs" / job / "scenario.yaml"), Read(parallel / "jobs" / job / "scenario.yaml"));
  }
  EXPECT_NE(Read(local / "jobs" / "00003" / "scenario.yaml").find("duration: 3\n"), std::string::npos);
  EXPECT_NE(Read(local / "jobs" / "00003" / "scenario.yaml").find("seed: 2\n"), std::string::npos);

  // The job's scenario is one `omnisim run` takes as it is, with the same result.
  const fs::path again = Fresh("run_again");
  const auto r = RunOmnisim("run " + Q(local / "jobs" / "00002" / "scenario.yaml") + " --out " + Q(again));
  // 3 s is too short for the course: `omnisim run` says so with exit 1, `sweep-job` took it as a result.
  ASSERT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("expectation missed: control.courses_done = 0"), std::string::npos) << r.err;
  EXPECT_EQ(WithoutWallClock(Read(again / "metrics.json")),
            WithoutWallClock(Read(local / "jobs" / "00002" / "out" / "metrics.json")));

  for (const fs::path& dir : {local, parallel}) {
    const auto m = RunOmnisim("merge " + Q(dir) + " --no-wall-clock");
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_NE(m.out.find("(4 jobs, 4 with output"), std::string::npos) << m.out;
  }
  const std::string csv = Read(local / "sweep.csv");
  EXPECT_EQ(csv.rfind("job,cell,seed,duration,status,", 0), 0u) << csv;
  EXPECT_NE(csv.find("\n00003,1,2,3,ok,"), std::string::npos) << csv;
  EXPECT_EQ(csv, Read(parallel / "sweep.csv"));
  EXPECT_EQ(Read(local / "summary.csv"), Read(parallel / "summary.csv"));
  EXPECT_NE(Read(local / "summary.csv").find("\n1,3,run.duration_s,2,3,0,3,3,3,3\n"), std::string::npos)
      << Read(local / "summary.csv");
}

TEST(SweepCli, TheSameCommandResumesWithOnlyTheUnfinishedJobs) {
  const std::string sweep = SweepFile("resume.yaml");
  const fs::path dir = Fresh("resume");
  const std::string command = "sweep " + sweep + " --out " + Q(dir) + " --jobs 2 --no-progress";
  ASSERT_EQ(RunOmnisim(command).exit_code, 0);
  // A job killed half-way: no output, its staging folder left behind.
  fs::remove_all(dir / "jobs" / "00001" / "out");
  fs::create_directories(dir / "jobs" / "00001" / ".out.tmp-99999-0");
  struct stat before {};
  ASSERT_EQ(::stat((dir / "jobs" / "00002" / "out" / "metrics.json").c_str(), &before), 0);
  const auto r = RunOmnisim(command);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("4 of 4 jobs done (3 before this run), 0 failed"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "jobs" / "00001" / "out" / "metrics.json"));
  EXPECT_FALSE(fs::exists(dir / "jobs" / "00001" / ".out.tmp-99999-0"));
  struct stat after {};
  ASSERT_EQ(::stat((dir / "jobs" / "00002" / "out" / "metrics.json").c_str(), &after), 0);
  EXPECT_EQ(before.st_mtim.tv_nsec, after.st_mtim.tv_nsec);
  EXPECT_EQ(before.st_mtim.tv_sec, after.st_mtim.tv_sec);

  // Another sweep into the same folder is refused, leaving it as it was.
  const auto other = RunOmnisim("sweep " + SweepFile("other.yaml", "  robots.r1.controller.speed: [1.0]\n") + " --out " +
                                Q(dir) + " --no-progress");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("holds another sweep's jobs (jobs.csv differs"), std::string::npos) << other.err;
}

TEST(SweepCli, AFailingJobIsRetriedThenReportedWithItsStderrAndTheOthersRun) {
  const std::string sweep = SweepFile("failing.yaml");
  const fs::path dir = Fresh("failing");
  const std::string command = "sweep " + sweep + " --out " + Q(dir) + " --jobs 2 --retries 1 --no-progress";
  ASSERT_EQ(RunOmnisim(command).exit_code, 0);
  // A user's file in a job's output: omnisim run refuses to replace that folder (exit 2).
  fs::remove_all(dir / "jobs" / "00002" / "out");
  fs::create_directories(dir / "jobs" / "00002" / "out");
  std::ofstream(dir / "jobs" / "00002" / "out" / "notes.txt") << "mine\n";
  fs::remove_all(dir / "jobs" / "00003" / "out");
  for (const char* engine : {"local", "parallel"}) {
    const auto r = RunOmnisim(command + " --engine " + engine);
    EXPECT_EQ(r.exit_code, 3) << engine << r.out << r.err;
    EXPECT_NE(r.err.find("job " + (dir / "jobs" / "00002").string() + " failed (exit 2) after 2 tries"),
              std::string::npos)
        << engine << r.err;
    EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << engine << r.err;
    EXPECT_NE(r.out.find("3 of 4 jobs done"), std::string::npos) << engine << r.out;
    EXPECT_TRUE(fs::exists(dir / "jobs" / "00003" / "out" / "metrics.json")) << engine;
    EXPECT_TRUE(fs::exists(dir / "jobs" / "00002" / "out" / "notes.txt")) << engine;
    fs::remove_all(dir / "jobs" / "00003" / "out");
  }
  const auto m = RunOmnisim("merge " + Q(dir));
  EXPECT_EQ(m.exit_code, 0);
  EXPECT_NE(m.err.find("2 jobs have no output yet"), std::string::npos) << m.err;
}

TEST(SweepCli, ABadAxisIsExit2NamingTheSweepFileLineAndKeyAndWritesNothing) {
  const std::string sweep = omnisim::testing::WriteTempFile(
      "bad_axis.yaml", "scenario: waypoint_odometry\naxes:\n  robots.r1.odometry.translation_variance: [1]\n");
  const fs::path dir = Fresh("bad_axis");
  const auto r = RunOmnisim("sweep " + sweep + " --out " + Q(dir));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(sweep + ":3: axes.robots.r1.odometry.translation_variance: names no key of the scenario"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir));
  // A value the scenario's rules refuse: the job is named, nothing is written.
  const std::string refused = omnisim::testing::WriteTempFile(
      "refused.yaml", "scenario: waypoint_odometry\naxes:\n  duration: [2, -1]\n");
  const auto e = RunOmnisim("sweep " + refused + " --out " + Q(dir));
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("job 00001 (duration = -1, the scenario's seed): the job's scenario.yaml is refused: duration:"),
            std::string::npos)
      << e.err;
  EXPECT_FALSE(fs::exists(dir));
}

// Each slurm script's jobs: offset + every index of its --array line.
std::vector<std::size_t> ScriptJobs(const std::string& script, std::size_t max_array_size) {
  const std::size_t a = script.find("#SBATCH --array=");
  const std::size_t o = script.find("$((");
  EXPECT_NE(a, std::string::npos) << script;
  EXPECT_NE(o, std::string::npos) << script;
  if (a == std::string::npos || o == std::string::npos) return {};
  const std::size_t offset = std::stoul(script.substr(o + 3));
  const std::string list = script.substr(a + 16, script.find('%', a) - a - 16);
  std::vector<std::size_t> jobs;
  std::istringstream in(list);
  std::string run;
  while (std::getline(in, run, ',')) {
    const std::size_t dash = run.find('-');
    const std::size_t lo = std::stoul(run), hi = dash == std::string::npos ? lo : std::stoul(run.substr(dash + 1));
    for (std::size_t i = lo; i <= hi; ++i) {
      EXPECT_LT(i, max_array_size) << script;
      jobs.push_back(offset + i);
    }
  }
  return jobs;
}

TEST(SweepCli, SlurmSplitsASweepLargerThanMaxArraySizeAndResumesAcrossTheArrays) {
  const std::string sweep = omnisim::testing::WriteTempFile(
      "slurm_split.yaml", "scenario: waypoint_odometry\nseeds: {from: 1, to: 10}\naxes:\n  duration: [1, 2]\n");
  const fs::path dir = Fresh("slurm_split");
  const std::string command = "sweep " + sweep + " --out " + Q(dir) + " --engine slurm --jobs 3 --max-array-size 8";
  const auto r = RunOmnisim(command);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote 3 array scripts (the cluster's MaxArraySize is 8"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "slurm.sh"));
  std::vector<std::size_t> all;
  for (const char* name : {"slurm_001.sh", "slurm_002.sh", "slurm_003.sh"}) {
    const std::string script = Read(dir / name);
    EXPECT_NE(script.find("%3\n"), std::string::npos) << "the %M throttle: " << script;
    for (std::size_t j : ScriptJobs(script, 8)) all.push_back(j);
  }
  EXPECT_FALSE(fs::exists(dir / "slurm_004.sh"));
  std::vector<std::size_t> every(20);
  for (std::size_t j = 0; j < 20; ++j) every[j] = j;
  EXPECT_EQ(all, every) << "every job once, in order";
  // A task of the last array runs job 16 + its index.
  const int task = std::system(("cd " + Q(dir) + " && SLURM_ARRAY_TASK_ID=1 bash slurm_003.sh > /dev/null 2>&1").c_str());
  EXPECT_EQ(task, 0);
  EXPECT_TRUE(fs::exists(dir / "jobs" / "00017" / "out" / "metrics.json"));
  EXPECT_FALSE(fs::exists(dir / "jobs" / "00016" / "out"));
  // Resumed with jobs 0-9 and 17 done: the first array is gone, the others hold the rest.
  for (int j = 0; j < 10; ++j) {
    const fs::path out = dir / "jobs" / ("0000" + std::to_string(j)) / "out";
    fs::create_directories(out);
    std::ofstream(out / "metrics.json") << Read(dir / "jobs" / "00017" / "out" / "metrics.json");
  }
  std::ofstream(dir / "slurm_notes.sh") << "# not omnisim's\n";
  const auto again = RunOmnisim(command);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_TRUE(fs::exists(dir / "slurm_notes.sh")) << "only slurm.sh and slurm_NNN.sh are omnisim's to remove";
  EXPECT_TRUE(fs::exists(dir / "slurm_002.sh"));
  EXPECT_FALSE(fs::exists(dir / "slurm_003.sh")) << "the previous run's scripts are removed";
  std::vector<std::size_t> rest = ScriptJobs(Read(dir / "slurm_001.sh"), 8);
  for (std::size_t j : ScriptJobs(Read(dir / "slurm_002.sh"), 8)) rest.push_back(j);
  EXPECT_EQ(rest, (std::vector<std::size_t>{10, 11, 12, 13, 14, 15, 16, 18, 19}));
  // Within the limit: one DIR/slurm.sh, the split scripts gone.
  const auto whole = RunOmnisim("sweep " + sweep + " --out " + Q(dir) + " --engine slurm --jobs 3 --max-array-size 1001");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  EXPECT_TRUE(fs::exists(dir / "slurm.sh"));
  EXPECT_FALSE(fs::exists(dir / "slurm_001.sh"));
  EXPECT_NE(Read(dir / "slurm.sh").find("--array=10-16,18-19%3\n"), std::string::npos) << Read(dir / "slurm.sh");
  const auto bad = RunOmnisim("sweep " + sweep + " --out " + Q(dir) + " --max-array-size 8");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--max-array-size needs --engine slurm"), std::string::npos) << bad.err;
}

TEST(SweepCli, EveryShippedSweepPlansWithEveryJobsScenarioAccepted) {
  // --engine slurm without --submit plans and writes the script only: nothing runs.
  int sweeps = 0;
  for (const auto& entry : fs::directory_iterator(std::string(OMNISIM_SOURCE_DIR) + "/scenarios/sweeps")) {
    const fs::path dir = Fresh("shipped_" + entry.path().stem().string());
    const auto r = RunOmnisim("sweep " + Q(entry.path()) + " --out " + Q(dir) + " --engine slurm --jobs 4");
    EXPECT_EQ(r.exit_code, 0) << entry.path() << r.err;
    EXPECT_TRUE(fs::exists(dir / "slurm.sh")) << entry.path();
    EXPECT_FALSE(fs::exists(dir / "jobs" / "00000" / "out")) << entry.path();
    ++sweeps;
  }
  EXPECT_GE(sweeps, 3);
  const fs::path gamallo = fs::path(::testing::TempDir()) / "omnisim_sweep_cli" / "shipped_gamallo_lights_off";
  const std::string last = Read(gamallo / "jobs" / "00039" / "scenario.yaml");
  EXPECT_NE(last.find("\nseed: 10\n"), std::string::npos) << last;
  EXPECT_EQ(last.substr(last.size() - 26), "\nlights_off:\n  share: 0.3\n") << "added last, as the base lacks it";
}

}  // namespace
}  // namespace omnisim::sweep

// omnisim merge's tables from a hand-made sweep folder, and the t quantile of its intervals.
#include "omnisim/sweep/merge.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "omnisim/config/input_error.h"

namespace omnisim::sweep {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteMetrics(const fs::path& job, const std::string& seed, const std::string& metrics) {
  fs::create_directories(job / "out");
  std::ofstream(job / "out" / "metrics.json", std::ios::binary)
      << "{\n  \"scenario\": \"s\",\n  \"seed\": " << seed << ",\n  \"metrics\": {\n" << metrics
      << "  },\n  \"expect\": [{\"metric\": \"a\", \"passed\": true}]\n}\n";
}

TEST(Merge, StudentsTQuantileMatchesTheTables) {
  // Tabled t_{0.975} (e.g. NIST/SEMATECH e-Handbook, Table 1.3.6.7.2), to 1e-6 relative.
  EXPECT_NEAR(StudentT975(1), 12.706205, 1e-5);
  EXPECT_NEAR(StudentT975(2), 4.302653, 1e-5);
  EXPECT_NEAR(StudentT975(5), 2.570582, 1e-5);
  EXPECT_NEAR(StudentT975(30), 2.042272, 1e-5);
  EXPECT_NEAR(StudentT975(100), 1.983972, 1e-5);
  EXPECT_NEAR(StudentT975(100000), 1.959988, 1e-5);
}

TEST(Merge, OneRowPerJobAndPerCellTheSeedsPooled) {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_merge" / "sweep";
  fs::remove_all(dir);
  fs::create_directories(dir / "jobs");
  std::ofstream(dir / "jobs.csv", std::ios::binary)
      << "job,cell,seed,robots.r1.speed,robots.r1.start.position\n"
         "00000,0,1,0.5,\"[0, 1]\"\n00001,0,2,0.5,\"[0, 1]\"\n00002,0,3,0.5,\"[0, 1]\"\n"
         "00003,1,1,1.5,\"[0, 1]\"\n00004,1,2,1.5,\"[0, 1]\"\n00005,1,3,1.5,\"[0, 1]\"\n";
  WriteMetrics(dir / "jobs" / "00000", "1", "    \"err\": 1,\n    \"timing.wall_s\": 0.5\n");
  WriteMetrics(dir / "jobs" / "00001", "2", "    \"err\": 2,\n    \"timing.wall_s\": 0.25\n");
  WriteMetrics(dir / "jobs" / "00002", "3", "    \"err\": 6,\n    \"timing.wall_s\": 0.125\n");
  WriteMetrics(dir / "jobs" / "00003", "1", "    \"err\": null,\n    \"only\": 4\n");
  WriteMetrics(dir / "jobs" / "00004", "2", "    \"err\": 10\n");
  // 00005 has no output.
  const MergeResult r = MergeSweep(dir.string(), MergeOptions{});
  EXPECT_EQ(r.jobs, 6u);
  EXPECT_EQ(r.with_output, 5u);
  EXPECT_EQ(r.cells, 2u);
  EXPECT_EQ(r.metrics, 3u);
  EXPECT_EQ(Read(dir / "sweep.csv"),
            "job,cell,seed,robots.r1.speed,robots.r1.start.position,status,err,only,timing.wall_s\n"
            "00000,0,1,0.5,\"[0, 1]\",ok,1,,0.5\n"
            "00001,0,2,0.5,\"[0, 1]\",ok,2,,0.25\n"
            "00002,0,3,0.5,\"[0, 1]\",ok,6,,0.125\n"
            "00003,1,1,1.5,\"[0, 1]\",ok,,4,\n"
            "00004,1,2,1.5,\"[0, 1]\",ok,10,,\n"
            "00005,1,3,1.5,\"[0, 1]\",missing,,,\n");
  // Cell 0, err: 1, 2, 6: mean 3, s = sqrt(7) = 2.64575131, half-width t(2) s / sqrt(3).
  const double half = StudentT975(2) * std::sqrt(7.0) / std::sqrt(3.0);
  char row[256];
  std::snprintf(row, sizeof row, "0,0.5,\"[0, 1]\",err,3,3,2.64575131,%.9g,%.9g,1,6\n", 3 - half, 3 + half);
  const std::string summary = Read(dir / "summary.csv");
  EXPECT_EQ(summary.substr(0, summary.find('\n') + 1),
            "cell,robots.r1.speed,robots.r1.start.position,metric,count,mean,std,ci95_low,ci95_high,min,max\n");
  EXPECT_NE(summary.find(row), std::string::npos) << summary;
  EXPECT_NE(summary.find("0,0.5,\"[0, 1]\",only,0,,,,,,\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("1,1.5,\"[0, 1]\",err,1,10,,,,10,10\n"), std::string::npos) << summary;
  EXPECT_NE(summary.find("1,1.5,\"[0, 1]\",only,1,4,,,,4,4\n"), std::string::npos) << summary;

  MergeOptions no_clock;
  no_clock.no_wall_clock = true;
  EXPECT_EQ(MergeSweep(dir.string(), no_clock).metrics, 2u);
  EXPECT_EQ(Read(dir / "sweep.csv").find("timing"), std::string::npos);
  EXPECT_EQ(Read(dir / "summary.csv").find("timing"), std::string::npos);
}

TEST(Merge, AFolderWithoutJobsCsvOrWithABrokenMetricsFileIsBadInput) {
  const fs::path dir = fs::path(::testing::TempDir()) / "omnisim_merge" / "bad";
  fs::remove_all(dir);
  fs::create_directories(dir / "jobs" / "00000" / "out");
  EXPECT_THROW(MergeSweep(dir.string(), MergeOptions{}), config::InputError);
  std::ofstream(dir / "jobs.csv", std::ios::binary) << "job,cell,seed\n00000,0,1\n";
  std::ofstream(dir / "jobs" / "00000" / "out" / "metrics.json", std::ios::binary) << "{\"metrics\": {\"a\" 1}}";
  try {
    MergeSweep(dir.string(), MergeOptions{});
    ADD_FAILURE() << "no error";
  } catch (const config::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("metrics.json:1"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "sweep.csv"));
}

}  // namespace
}  // namespace omnisim::sweep

#include "omnisim/sweep/engines.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace omnisim::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Jobs done, failed and running, and the time left: a bar on a terminal, else a line at most
// every 2 s (and at the end).
class Progress {
 public:
  Progress(std::size_t total, std::size_t skipped, std::size_t workers, bool enabled)
      : total_(total), skipped_(skipped), workers_(workers), enabled_(enabled), tty_(::isatty(2) != 0),
        start_(Clock::now()) {}

  void Show(std::size_t done, std::size_t failed, std::size_t running, bool last) {
    if (!enabled_) return;
    const double t = Seconds();
    const std::size_t state[3] = {done, failed, running};
    const bool changed = !std::equal(state, state + 3, shown_);
    // A terminal's bar moves 5 times a second; a plain line comes when the counts change (at
    // most every 2 s) and every 30 s when they do not.
    if (!last && (tty_ ? t - shown_at_ < 0.2 : (t - shown_at_ < 2.0 || (!changed && t - shown_at_ < 30.0)))) return;
    if (last && !tty_ && !changed && shown_at_ > 0) return;
    shown_at_ = t;
    std::copy(state, state + 3, shown_);
    const std::size_t ran = done - skipped_;
    const std::size_t left = total_ - done - failed;
    std::string eta = "--:--";
    if (ran > 0) {
      const double per_job = t * static_cast<double>(std::min(workers_, std::max<std::size_t>(1, ran))) /
                             static_cast<double>(ran);
      const double s = per_job * static_cast<double>(left) / static_cast<double>(workers_);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%d:%02d", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
      eta = buf;
    }
    char line[160];
    std::snprintf(line, sizeof line, "%zu/%zu done, %zu failed, %zu running, %s left", done, total_, failed, running,
                  eta.c_str());
    if (tty_) {
      const int width = 30;
      const int filled = total_ == 0 ? width : static_cast<int>(width * (done + failed) / total_);
      std::fprintf(stderr, "\r[%.*s%*s] %s   ", filled, "##############################", width - filled, "", line);
      if (last) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "sweep: %s\n", line);
    }
    std::fflush(stderr);
  }

 private:
  double Seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  std::size_t total_, skipped_, workers_;
  bool enabled_, tty_;
  Clock::time_point start_;
  double shown_at_ = -1e9;
  std::size_t shown_[3] = {~std::size_t{0}, 0, 0};  // done, failed, running when last shown
};

int ExitCodeOf(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

// Forks; in the child, with stdin and stdout on /dev/null (the jobs print into their own files;
// the sweep's terminal keeps the progress), runs `child`, which must not return.
pid_t ForkQuiet(const std::function<void()>& child) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start a job: fork: ") + std::strerror(errno));
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, 0);
      ::dup2(null, 1);
    }
    child();
    ::_exit(127);
  }
  return pid;
}

// A forked copy of this process that runs `job` and exits with its code.
pid_t Fork(const std::function<int(const std::string&)>& job, const std::string& job_dir) {
  return ForkQuiet([&] {
    int code = 4;
    try {
      code = job(job_dir);
    } catch (...) {
    }
    std::fflush(nullptr);
    ::_exit(code);
  });
}

// A child process running the program argv[0] (looked up in PATH) with `argv`.
pid_t Spawn(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  return ForkQuiet([&] {
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
  });
}

// The jobs without complete output, in order; counts the others as done before this run.
std::vector<std::size_t> Unfinished(const SweepFolder& folder, EngineResult* result) {
  std::vector<std::size_t> jobs;
  result->total = folder.job_dirs.size();
  for (std::size_t j = 0; j < folder.job_dirs.size(); ++j) {
    if (JobDone(folder.job_dirs[j])) {
      ++result->skipped;
    } else {
      jobs.push_back(j);
    }
  }
  result->done = result->skipped;
  return jobs;
}

FailedJob Failure(const std::string& job_dir, int code) {
  return FailedJob{job_dir, code, FileTail((fs::path(job_dir) / "stderr.txt").string(), 20)};
}

// Waits for the engine process `pid`, showing the jobs whose output appears meanwhile (the
// engine runs them out of sight); returns its exit code.
int WaitShowingProgress(pid_t pid, const SweepFolder& folder, const EngineOptions& options,
                        std::vector<std::size_t> pending, EngineResult* result) {
  Progress progress(result->total, result->skipped, std::max<std::size_t>(1, options.jobs), options.progress);
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    std::vector<std::size_t> still;
    for (std::size_t j : pending) {
      if (JobDone(folder.job_dirs[j])) {
        ++result->done;
      } else {
        still.push_back(j);
      }
    }
    pending.swap(still);
    progress.Show(result->done, 0, std::min(pending.size(), options.jobs), false);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return ExitCodeOf(status);
}

// Counts the jobs done and lists the failed ones after an engine process ended; `exit_of` gives
// a job's last exit code where the engine logged it (else `code`).
void CountResults(const SweepFolder& folder, const std::map<std::string, int>& exit_of, int code,
                  const EngineOptions& options, EngineResult* result) {
  result->done = 0;
  for (const std::string& job : folder.job_dirs) {
    if (JobDone(job)) {
      ++result->done;
    } else {
      const auto it = exit_of.find(job);
      result->failed.push_back(Failure(job, it == exit_of.end() ? code : it->second));
    }
  }
  Progress(result->total, result->skipped, 1, options.progress).Show(result->done, result->failed.size(), 0, true);
}

}  // namespace

std::string FileTail(const std::string& path, std::size_t lines) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    tail.push_back(line);
    if (tail.size() > lines) tail.pop_front();
  }
  std::string out;
  for (const std::string& l : tail) out += l + "\n";
  return out;
}

EngineResult RunLocalEngine(const SweepFolder& folder, const EngineOptions& options) {
  const auto start = Clock::now();
  EngineResult result;
  const std::vector<std::size_t> unfinished = Unfinished(folder, &result);
  std::deque<std::size_t> queue(unfinished.begin(), unfinished.end());
  const std::size_t workers = std::max<std::size_t>(1, options.jobs);
  Progress progress(result.total, result.skipped, workers, options.progress);
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;  // job, its start
  std::vector<int> tries(folder.job_dirs.size(), 0);
  // DIR/local.joblog: a line per try, appended (GNU parallel's joblog, the columns that apply).
  std::ofstream joblog((fs::path(folder.dir) / "local.joblog").string(), std::ios::app);
  if (joblog.tellp() == 0) joblog << "Job\tTry\tStarttime\tJobRuntime\tExitval\n";
  while (!queue.empty() || !running.empty()) {
    while (!queue.empty() && running.size() < workers) {
      const std::size_t j = queue.front();
      queue.pop_front();
      ++tries[j];
      const pid_t pid = options.run_job_in_fork ? Fork(options.run_job_in_fork, folder.job_dirs[j])
                                                : Spawn({options.omnisim, "sweep-job", folder.job_dirs[j]});
      running[pid] = {j, Clock::now()};
    }
    progress.Show(result.done, result.failed.size(), running.size(), false);
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t j = it->second.first;
    const double runtime = std::chrono::duration<double>(Clock::now() - it->second.second).count();
    const double started = std::chrono::duration<double>(it->second.second - start).count();
    running.erase(it);
    const int code = ExitCodeOf(status);
    char line[128];
    std::snprintf(line, sizeof line, "\t%d\t%.3f\t%.3f\t%d\n", tries[j], started, runtime, code);
    joblog << JobName(j) << line << std::flush;
    if (code == 0 && JobDone(folder.job_dirs[j])) {
      ++result.done;
    } else if (tries[j] <= options.retries) {
      queue.push_back(j);
    } else {
      result.failed.push_back(Failure(folder.job_dirs[j], code == 0 ? 4 : code));
    }
  }
  progress.Show(result.done, result.failed.size(), 0, true);
  std::sort(result.failed.begin(), result.failed.end(),
            [](const FailedJob& a, const FailedJob& b) { return a.job_dir < b.job_dir; });
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

EngineResult RunParallelEngine(const SweepFolder& folder, const EngineOptions& options) {
  const auto start = Clock::now();
  EngineResult result;
  std::vector<std::size_t> pending = Unfinished(folder, &result);
  const fs::path dir(folder.dir);
  const std::string joblog = (dir / "parallel.joblog").string();
  std::vector<std::string> argv = {"parallel", "--joblog", joblog, "--resume-failed",
                                   "--retries", std::to_string(options.retries + 1),
                                   "-j", std::to_string(std::max<std::size_t>(1, options.jobs))};
  if (!options.sshloginfile.empty()) {
    argv.push_back("--sshloginfile");
    argv.push_back(options.sshloginfile);
  }
  argv.push_back("-a");
  argv.push_back((dir / "jobs.txt").string());
  const int code = WaitShowingProgress(Spawn(argv), folder, options, pending, &result);
  if (code == 127 || code == 255) {
    throw std::runtime_error("GNU parallel did not run (exit " + std::to_string(code) +
                             "): is it installed (Debian package parallel)?");
  }
  // The last exit value the joblog holds for each job (its columns: Seq Host Starttime JobRuntime
  // Send Receive Exitval Signal Command).
  std::map<std::string, int> exit_of;
  {
    std::ifstream log(joblog);
    std::string line;
    std::getline(log, line);  // header
    while (std::getline(log, line)) {
      std::vector<std::string> cols;
      std::stringstream s(line);
      std::string col;
      while (std::getline(s, col, '\t')) cols.push_back(col);
      if (cols.size() < 9) continue;
      const std::string& command = cols[8];
      const std::size_t at = command.rfind(' ');
      std::string job = command.substr(at == std::string::npos ? 0 : at + 1);
      if (job.size() >= 2 && job.front() == '\'' && job.back() == '\'') job = job.substr(1, job.size() - 2);
      exit_of[job] = std::atoi(cols[7].c_str()) != 0 ? 128 + std::atoi(cols[7].c_str()) : std::atoi(cols[6].c_str());
    }
  }
  CountResults(folder, exit_of, code, options, &result);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace omnisim::sweep

namespace omnisim::sweep {

std::string ArrayRanges(const std::vector<std::size_t>& indices) {
  std::string out;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t k = i;
    while (k + 1 < indices.size() && indices[k + 1] == indices[k] + 1) ++k;
    out += (out.empty() ? "" : ",") + std::to_string(indices[i]);
    if (k > i) out += "-" + std::to_string(indices[k]);
    i = k + 1;
  }
  return out;
}

std::optional<std::size_t> MaxArraySizeOf(const std::string& config) {
  std::istringstream in(config);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key, eq, value;
    if (!(words >> key >> eq >> value) || key != "MaxArraySize" || eq != "=") continue;
    if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos || value.size() > 9) return {};
    const std::size_t n = std::stoul(value);
    if (n == 0) return {};
    return n;
  }
  return {};
}

std::optional<std::size_t> ScontrolMaxArraySize() {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return {};
  }
  if (pid == 0) {
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, 0);
      ::dup2(null, 2);
    }
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execlp("scontrol", "scontrol", "show", "config", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  // A controller that does not answer: scontrol retries for long; 10 s is plenty for a live one.
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  std::string out;
  bool timed_out = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out || ExitCodeOf(status) != 0) return {};
  return MaxArraySizeOf(out);
}

std::vector<SlurmPart> SlurmParts(const std::vector<std::size_t>& jobs, std::size_t max_array_size) {
  std::vector<SlurmPart> parts;
  const std::size_t m = std::max<std::size_t>(1, max_array_size);
  for (std::size_t j : jobs) {
    const std::size_t offset = j / m * m;
    if (parts.empty() || parts.back().offset != offset) parts.push_back(SlurmPart{offset, {}, ""});
    parts.back().indices.push_back(j - offset);
  }
  return parts;
}

std::size_t SlurmMaxArraySize(const EngineOptions& options) {
  if (options.max_array_size > 0) return options.max_array_size;
  return ScontrolMaxArraySize().value_or(kSlurmDefaultMaxArraySize);
}

std::vector<SlurmPart> WriteSlurmScripts(const SweepFolder& folder, const EngineOptions& options) {
  EngineResult counts;
  const std::vector<std::size_t> jobs = Unfinished(folder, &counts);
  const std::size_t max_array_size = SlurmMaxArraySize(options);
  std::vector<SlurmPart> parts = SlurmParts(jobs, max_array_size);
  const fs::path dir(folder.dir);
  std::error_code ec;
  fs::create_directories(dir / "slurm", ec);
  // A previous run's scripts go first: a part with nothing left to run has no script.
  std::vector<fs::path> old_scripts;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const bool part = name.size() >= 12 && name.rfind("slurm_", 0) == 0 &&
                      name.compare(name.size() - 3, 3, ".sh") == 0 &&
                      name.find_first_not_of("0123456789", 6) == name.size() - 3;  // slurm_NNN.sh
    if (name == "slurm.sh" || part) old_scripts.push_back(entry.path());
  }
  for (const fs::path& p : old_scripts) fs::remove(p, ec);
  const bool split = parts.size() > 1;
  if (parts.empty()) parts.push_back(SlurmPart{0, {}, ""});  // nothing to run: a script all the same
  for (std::size_t k = 0; k < parts.size(); ++k) {
    SlurmPart& part = parts[k];
    const std::string offset = std::to_string(part.offset);
    std::string script =
        "#!/bin/bash\n"
        "# One array task per unfinished job of the sweep in " + folder.dir + " (docs/sweeps.md):\n"
        "# the job's number is " + (part.offset ? offset + " + " : std::string()) +
        "the task's index, at most " + std::to_string(options.jobs) + " tasks at once" +
        (split ? "; part " + std::to_string(k + 1) + " of " + std::to_string(parts.size()) +
                     " (jobs " + std::to_string(part.offset + part.indices.front()) + " to " +
                     std::to_string(part.offset + part.indices.back()) +
                     ": the cluster's MaxArraySize is " + std::to_string(max_array_size) + ")"
               : std::string()) +
        ". Written by omnisim sweep --engine slurm; submit with sbatch.\n"
        "#SBATCH --job-name=omnisim-sweep\n"
        "#SBATCH --array=" + (part.indices.empty() ? std::string("0") : ArrayRanges(part.indices)) + "%" +
        std::to_string(options.jobs) + "\n"
        "#SBATCH --output=" + (dir / "slurm" / (split ? offset + "+%a.out" : std::string("%a.out"))).string() + "\n"
        "#SBATCH --ntasks=1\n"
        "#SBATCH --cpus-per-task=1\n"
        "job=$(printf '%05d' \"$((" + offset + " + SLURM_ARRAY_TASK_ID))\")\n"
        "for try in $(seq " + std::to_string(options.retries + 1) + "); do\n"
        "  " + ShellWord(options.omnisim) + " sweep-job " + ShellWord((dir / "jobs").string()) + "/\"$job\" && exit 0\n"
        "  echo \"omnisim sweep: job $job: try $try failed (exit $?)\" >&2\n"
        "done\n"
        "exit 1\n";
    char name[32];
    std::snprintf(name, sizeof name, "slurm_%03zu.sh", k + 1);
    part.script = (dir / (split ? std::string(name) : std::string("slurm.sh"))).string();
    WriteFileAtomically(part.script, script);
    fs::permissions(part.script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  }
  return parts;
}

EngineResult RunSlurmEngine(const SweepFolder& folder, const EngineOptions& options) {
  const auto start = Clock::now();
  EngineResult result;
  const std::vector<std::size_t> pending = Unfinished(folder, &result);
  const std::vector<SlurmPart> parts = WriteSlurmScripts(folder, options);
  int code = 0;
  // One array after the other: each keeps the %M throttle, so the cluster never runs more.
  for (const SlurmPart& part : pending.empty() ? std::vector<SlurmPart>{} : parts) {
    const int c = WaitShowingProgress(Spawn({"sbatch", "--wait", "--quiet", part.script}), folder, options, pending,
                                      &result);
    if (c == 127) throw std::runtime_error("sbatch did not run: is Slurm installed (Debian package slurm-wlm)?");
    if (c != 0) code = c;
  }
  CountResults(folder, {}, code == 0 ? 1 : code, options, &result);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace omnisim::sweep

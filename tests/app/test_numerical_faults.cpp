// Runs that end early: the plant integrator fails (CVODE), or the real binary is killed by SIGINT
// or SIGTERM mid-run. Each must exit with its own documented code (4, 130, 143), say in the
// summary what happened and where, keep a complete trace up to then (every row full and finite)
// and leave no temporary files. (A diverging controller: CgmresRun.PaperCase1AtKmax5DivergesAndSaysWhere.)
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

using nlohmann::json;


/// The trace is whole: a header, every row as wide as it and all numbers finite, the last row
/// at the time the summary says the run ended, as many rows as the summary counts.
void expect_complete_trace(const std::filesystem::path& dir, const json& summary) {
  const auto rows = read_csv_cells(dir / "trace.csv");
  ASSERT_GE(rows.size(), 2u) << "a header and at least the first sample";
  const std::size_t width = rows.front().size();
  EXPECT_EQ(rows.front().front(), "t");
  for (std::size_t k = 1; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), width) << "row " << k;
    for (const auto& cell : rows[k]) {
      std::size_t used = 0;
      const double v = std::stod(cell, &used);
      EXPECT_EQ(used, cell.size()) << "row " << k << ": " << cell;
      EXPECT_TRUE(std::isfinite(v)) << "row " << k << ": " << cell;
    }
  }
  EXPECT_DOUBLE_EQ(std::stod(rows.back()[0]), summary["ended_at"]["t"].get<double>());
  EXPECT_EQ(static_cast<long>(rows.size()) - 1, summary["trace"]["rows"].get<long>());
  EXPECT_EQ(summary["trace"]["columns"].size(), width);
}

void expect_no_temporary_files(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  }
}

TEST(NumericalFaults, IntegratorFailureExitsFourAndKeepsTheTrace) {
  // One CVODE step per sample cannot cover 1 ms at rtol 1e-10: CV_TOO_MUCH_WORK in the first sample.
  const auto dir = scratch_dir();
  const CliResult r = run_cli({"run", source_path("configs/hover.json").string(), "--out", dir.string(), "--set",
                               "/simulation/integrator/max_steps=1", "--set", "/output/trace_every=1"});
  ASSERT_EQ(r.code, 4) << r.out << r.err;
  EXPECT_NE(r.err.find("integrator_failed"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const json s = json::parse(read_file(dir / "summary.json"));
  EXPECT_EQ(s["status"], "integrator_failed");
  EXPECT_NE(s["message"].get<std::string>().find("max_steps"), std::string::npos) << s["message"];
  EXPECT_EQ(s["ended_at"]["t"], 0.0);
  EXPECT_EQ(s["ended_at"]["step"], 0);
  EXPECT_EQ(s["ended_at"]["samples_completed"], 0);
  expect_complete_trace(dir, s);
  expect_no_temporary_files(dir);
}

TEST(NumericalFaults, IntegratorFailureLaterInTheRunNamesTheTime) {
  // Enough steps for the smooth start, too few once the open-loop thrust steps up at t = 0.05 s
  // (a restart at the input jump needs a fresh, tiny first step).
  const auto dir = scratch_dir();
  write_file(dir / "u.csv", "t,u1,u2,u3,u4,u5,u6\n0,2.62908,2.62908,2.62908,2.62908,2.62908,2.62908\n"
                            "0.05,6,0,6,0,6,0\n");
  write_file(dir / "s.json", R"({"controller": {"schedule": "u.csv"}, "simulation": {"duration": 0.2,
    "integrator": {"max_steps": 3}},
    "initial_state": {"velocity": [0,0,0], "angular_velocity": [0,0,0], "quaternion": [1,0,0,0]}})");
  const CliResult r = run_cli({"run", (dir / "s.json").string(), "--out", (dir / "o").string()});
  ASSERT_EQ(r.code, 4) << r.out << r.err;
  const json s = json::parse(read_file(dir / "o" / "summary.json"));
  EXPECT_EQ(s["status"], "integrator_failed");
  EXPECT_DOUBLE_EQ(s["ended_at"]["t"].get<double>(), 0.05);  // the sample that starts at the jump
  EXPECT_EQ(s["ended_at"]["step"], 50);
  EXPECT_EQ(s["ended_at"]["samples_completed"], 50);
  EXPECT_NE(s["message"].get<std::string>().find("sample [0.05, 0.051]"), std::string::npos) << s["message"];
  expect_complete_trace(dir / "o", s);
  expect_no_temporary_files(dir / "o");
}

struct SignalCase {
  int signal;
  int exit_code;
  const char* name;
};

class KilledMidRun : public ::testing::TestWithParam<SignalCase> {};

/// Starts the real hexmpc binary with `args`, its stdout and stderr into the two files; the pid.
pid_t spawn_hexmpc(const std::vector<std::string>& args, const std::string& log_out, const std::string& log_err) {
  std::vector<std::string> argv_s{"hexmpc"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string binary = HEXMPC_BINARY;
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(log_out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(log_err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(126);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// The real binary (not the in-process runner: the signal must reach a process of its own), on the
// recommended case 1 (20 s of C/GMRES at 1 ms): once the trace's temporary file has rows, the
// signal; the run stops after the current sample and writes what it has.
TEST_P(KilledMidRun, ExitsWithItsCodeAndKeepsACompleteTrace) {
  const SignalCase& c = GetParam();
  const auto dir = scratch_dir();
  const auto out = dir / "out";
  const std::string log_out = (dir / "stdout").string(), log_err = (dir / "stderr").string();
  const pid_t pid =
      spawn_hexmpc({"run", source_path("configs/recommended/case1.json").string(), "--out", out.string()}, log_out, log_err);
  ASSERT_GE(pid, 0);
  // Wait for rows in the temporary trace (.trace.csv.<pid>.tmp): the closed loop is running.
  bool running = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!running && std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (std::filesystem::is_directory(out, ec)) {
      for (const auto& e : std::filesystem::directory_iterator(out, ec)) {
        if (e.path().filename().string().rfind(".trace.csv.", 0) == 0 && std::filesystem::file_size(e.path(), ec) > 4096) {
          running = true;
        }
      }
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "hexmpc ended before the signal: " << read_file(log_err);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(running) << "no trace rows after 300 s";
  ASSERT_EQ(::kill(pid, c.signal), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), c.exit_code) << read_file(log_err);

  const std::string err = read_file(log_err);
  EXPECT_NE(err.find("recommended-case1: interrupted at t = "), std::string::npos) << err;
  EXPECT_NE(err.find(std::string("[") + c.name + "]"), std::string::npos) << err;
  const json s = json::parse(read_file(out / "summary.json"));
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_NE(s["message"].get<std::string>().find("interrupted by a signal"), std::string::npos) << s["message"];
  const double t_end = s["ended_at"]["t"].get<double>();
  EXPECT_GT(t_end, 0.0);
  EXPECT_LT(t_end, 20.0);
  EXPECT_EQ(s["ended_at"]["samples_completed"], s["ended_at"]["step"]);
  EXPECT_EQ(s["trace"]["rows"].get<long>(), s["ended_at"]["step"].get<long>() + 1);  // trace_every = 1
  expect_complete_trace(out, s);
  expect_no_temporary_files(out);
}

INSTANTIATE_TEST_SUITE_P(Signals, KilledMidRun,
                         ::testing::Values(SignalCase{SIGINT, 130, "SIGINT"}, SignalCase{SIGTERM, 143, "SIGTERM"}),
                         [](const auto& info) { return std::string(info.param.name); });

// A sweep killed mid-run (the real binary, --jobs 1): the first run (0.2 s) has its row, the
// second (60 s of recommended case 1) is interrupted. Exit 130 or 143, the results file keeps
// whole rows only (the interrupted run has none, so a resume runs it again) and the message says
// how to resume.
class KilledMidSweep : public ::testing::TestWithParam<SignalCase> {};

TEST_P(KilledMidSweep, ExitsWithItsCodeAndKeepsWholeRows) {
  const SignalCase& c = GetParam();
  const auto dir = scratch_dir();
  const auto out = dir / "out", spec = dir / "sweep.json";
  write_file(spec, "{\"base\": \"" + source_path("configs/recommended/case1.json").string() +
                       "\", \"grid\": [{\"pointer\": \"/simulation/duration\", \"values\": [0.2, 60, 61]}]}");
  const std::string log_out = (dir / "stdout").string(), log_err = (dir / "stderr").string();
  const pid_t pid = spawn_hexmpc({"sweep", spec.string(), "--out", out.string(), "--jobs", "1"}, log_out, log_err);
  ASSERT_GE(pid, 0);
  // Wait for the first run's row: the second run is then under way.
  const auto results = out / "results.csv";
  bool first_done = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  while (!first_done && std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (std::filesystem::exists(results, ec)) first_done = read_csv_cells(results).size() >= 2;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) FAIL() << "hexmpc sweep ended before the signal: " << read_file(log_err);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(first_done) << "no row after 300 s";
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(::kill(pid, c.signal), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), c.exit_code) << read_file(log_err);
  const std::string said = read_file(log_err) + read_file(log_out);
  EXPECT_NE(said.find("interrupted: re-run the same command to resume"), std::string::npos) << said;
  const auto rows = read_csv_cells(results);
  ASSERT_EQ(rows.size(), 2u) << "the header and the first run's row only";
  EXPECT_EQ(rows[1].size(), rows[0].size());
  const auto status_col = std::find(rows[0].begin(), rows[0].end(), "status") - rows[0].begin();
  // The finished 0.2 s run, judged: it ends inside the tumble, so not recovered (never "interrupted").
  EXPECT_EQ(rows[1][static_cast<std::size_t>(status_col)], "not_recovered");
}

INSTANTIATE_TEST_SUITE_P(Signals, KilledMidSweep,
                         ::testing::Values(SignalCase{SIGINT, 130, "SIGINT"}, SignalCase{SIGTERM, 143, "SIGTERM"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace hexmpc::test

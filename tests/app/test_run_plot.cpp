// hexmpc run --plot: calls scripts/plot_trace.py on the trace just written; a failure only warns.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

/// Sets an environment variable for one test and restores it after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, old_.c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

TEST(RunPlot, CallsThePlotScriptWithTheTraceAndOutputDirectory) {
  const auto dir = scratch_dir();
  // A stand-in interpreter that records its arguments.
  write_file(dir / "fake-python", "#!/bin/sh\nprintf '%s\\n' \"$@\" > \"" + (dir / "args.txt").string() + "\"\n");
  std::filesystem::permissions(dir / "fake-python", std::filesystem::perms::owner_all);
  ScopedEnv py("HEXMPC_PYTHON", (dir / "fake-python").string());
  ScopedEnv script("HEXMPC_PLOT_SCRIPT", source_path("scripts/plot_trace.py").string());
  const CliResult r = run_cli({"run", source_path("configs/hover.json").string(), "--out", (dir / "o").string(),
                               "--set", "/simulation/duration=0.05", "--plot", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(read_file(dir / "args.txt"), source_path("scripts/plot_trace.py").string() + "\n" +
                                             (dir / "o" / "trace.csv").string() + "\n--out\n" +
                                             (dir / "o").string() + "\n--quiet\n");
}

TEST(RunPlot, AFailingPlotWarnsAndKeepsTheExitCodeAndFiles) {
  const auto dir = scratch_dir();
  ScopedEnv py("HEXMPC_PYTHON", "/bin/false");
  const CliResult r = run_cli({"run", source_path("configs/hover.json").string(), "--out", dir.string(), "--set",
                               "/simulation/duration=0.05", "--plot", "-q"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("warning: --plot"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("exit code 1"), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "trace.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
}

TEST(RunPlot, NoTraceMeansNoFigures) {
  const auto dir = scratch_dir();
  ScopedEnv py("HEXMPC_PYTHON", "/bin/false");
  const CliResult r = run_cli({"run", source_path("configs/hover.json").string(), "--out", dir.string(), "--set",
                               "/simulation/duration=0.05", "--plot", "--no-trace", "-q"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("no trace was written"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hexmpc::test

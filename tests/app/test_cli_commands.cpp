// The command line's own errors: an unknown command is exit 2 with its name, with or without
// --help (issue 25: `hexmpc recoverable --help` printed the main help and exited 0).
#include <gtest/gtest.h>

#include "support/cli.hpp"

namespace hexmpc::test {
namespace {

TEST(CliCommands, AnUnknownCommandIsBadInputNamingIt) {
  const std::string message =
      "hexmpc: unknown command \"recoverable\" (the commands: run, validate, equilibrium, sweep, merge, "
      "bench)\n"
      "Run 'hexmpc --help' for usage.\n";
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"recoverable"},
                                             {"recoverable", "--help"},
                                             {"recoverable", "-h"},
                                             {"--help", "recoverable"},
                                             {"recoverable", "configs/recommended/case1.json"},
                                             {"recoverable", "--out", "x"}}) {
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.code, 2) << args[0] << " " << args.size();
    EXPECT_EQ(r.err, message);
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(CliCommands, HelpOfTheProgramAndOfACommandStillExitsZero) {
  CliResult r = run_cli({"--help"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Usage: hexmpc [OPTIONS] SUBCOMMAND"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Exit codes: 0 success"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  for (const std::string command : {"run", "validate", "sweep"}) {
    r = run_cli({command, "--help"});
    EXPECT_EQ(r.code, 0) << command << ": " << r.err;
    EXPECT_NE(r.out.find("Usage: hexmpc " + command + " [OPTIONS]"), std::string::npos) << r.out;
    EXPECT_TRUE(r.err.empty()) << r.err;
  }
}

TEST(CliCommands, NoCommandOrAnUnknownOptionIsBadInputAsBefore) {
  CliResult r = run_cli({});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "hexmpc: A subcommand is required\nRun 'hexmpc --help' for usage.\n");
  r = run_cli({"--bogus"});  // (CLI11 names the missing command, not the option)
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "hexmpc: A subcommand is required\nRun 'hexmpc --help' for usage.\n");
}

}  // namespace
}  // namespace hexmpc::test

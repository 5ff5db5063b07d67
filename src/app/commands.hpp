#pragma once
// One function per subcommand, each in its own cmd_*.cpp. A subcommand registers its options on
// `app` and stores the action to run in `action`; run_cli() calls it after parsing.
#include <functional>
#include <iosfwd>

#include <CLI/CLI.hpp>

namespace hexmpc::app {

struct CommandContext {
  std::ostream& out;
  std::ostream& err;
  std::function<int()> action;
};

void add_run_command(CLI::App& app, CommandContext& ctx);
void add_validate_command(CLI::App& app, CommandContext& ctx);
void add_equilibrium_command(CLI::App& app, CommandContext& ctx);
void add_sweep_command(CLI::App& app, CommandContext& ctx);
void add_merge_command(CLI::App& app, CommandContext& ctx);
void add_bench_command(CLI::App& app, CommandContext& ctx);

/// Parses argv, runs the chosen subcommand and returns the process exit code. Writes only to
/// `out` and `err`, so tests can call it in-process.
int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace hexmpc::app

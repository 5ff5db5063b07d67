#include <exception>
#include <ostream>
#include <string>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"

namespace hexmpc::app {

namespace {

// The first word of the command line that CLI11 left unparsed when it found no subcommand
// ("recoverable" of `hexmpc recoverable --help`), or "" (none, or a subcommand was found).
std::string unknown_command(const CLI::App& app) {
  if (!app.get_subcommands().empty()) return "";
  for (const std::string& word : app.remaining()) {
    if (!word.empty() && word[0] != '-') return word;
  }
  return "";
}

int refuse_unknown_command(const CLI::App& app, const std::string& word, std::ostream& err) {
  std::string names;
  for (const CLI::App* sub : app.get_subcommands(std::function<bool(const CLI::App*)>())) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  err << "hexmpc: unknown command \"" << word << "\" (the commands: " << names << ")\n"
      << "Run 'hexmpc --help' for usage.\n";
  return kExitBadInput;
}

}  // namespace

int run_cli(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app{
      "hexmpc: a hexacopter with up to three failed rotors, flown by real-time nonlinear model "
      "predictive control (C/GMRES), after Aoki et al. (2021)."};
  app.set_version_flag("--version", std::string("hexmpc ") + HEXMPC_VERSION);
  app.footer(kExitCodeHelp);
  app.require_subcommand(1);
  CommandContext ctx{out, err, {}};
  add_run_command(app, ctx);
  add_validate_command(app, ctx);
  add_equilibrium_command(app, ctx);
  add_sweep_command(app, ctx);
  add_merge_command(app, ctx);
  add_bench_command(app, ctx);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    // An unknown command is an error with --help too (CLI11 would print the main help).
    if (const std::string word = unknown_command(app); !word.empty())
      return refuse_unknown_command(app, word, err);
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    if (const std::string word = unknown_command(app); !word.empty())
      return refuse_unknown_command(app, word, err);
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    out << app.version() << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    if (const std::string word = unknown_command(app); !word.empty())
      return refuse_unknown_command(app, word, err);
    err << "hexmpc: " << e.what() << "\n";
    if (e.get_exit_code() == 0) return kExitOk;
    err << "Run 'hexmpc --help' for usage.\n";
    return kExitBadInput;
  } catch (const std::exception& e) {  // not a parse error: a bug (or std::bad_alloc)
    err << "hexmpc: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  if (!ctx.action) return kExitBadInput;
  try {
    return ctx.action();
  } catch (const std::exception& e) {
    err << "hexmpc: internal error: " << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    err << "hexmpc: internal error: an exception that is not a std::exception\n";
    return kExitInternal;
  }
}

}  // namespace hexmpc::app

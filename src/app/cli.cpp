#include <exception>
#include <ostream>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"

namespace hexmpc::app {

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
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::CallForVersion&) {
    out << app.version() << "\n";
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    err << "hexmpc: " << e.what() << "\n";
    if (e.get_exit_code() == 0) return kExitOk;
    err << "Run 'hexmpc --help' for usage.\n";
    return kExitBadInput;
  }
  if (!ctx.action) return kExitBadInput;
  try {
    return ctx.action();
  } catch (const std::exception& e) {
    err << "hexmpc: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}

}  // namespace hexmpc::app

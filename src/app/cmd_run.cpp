// hexmpc run / hexmpc validate.
#include <cstdlib>
#include <iomanip>
#include <ostream>
#include <sys/wait.h>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "app/signal_guard.hpp"
#include "io/errors.hpp"
#include "io/resource_limits.hpp"
#include "io/run_scenario.hpp"
#include "io/scenario.hpp"

namespace hexmpc::app {

namespace {

struct RunArgs {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  bool no_trace = false;
  bool quiet = false;
  bool plot = false;
  bool allow_large = false;
};

int exit_code_for(io::RunVerdict status, int signal) {
  switch (status) {
    case io::RunVerdict::diverged:
    case io::RunVerdict::singular: return kExitNumerical;
    case io::RunVerdict::integrator_failed: return kExitIntegrator;
    case io::RunVerdict::interrupted: return exit_code_for_signal(signal);
    default: return kExitOk;
  }
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// --plot: scripts/plot_trace.py on the trace just written. The script is $HEXMPC_PLOT_SCRIPT, or
/// ../scripts/plot_trace.py beside the executable's directory, or the source tree's (compile time);
/// the interpreter $HEXMPC_PYTHON or python3. A failure only warns: the run's outputs are written.
void plot_trace(const std::filesystem::path& trace, const std::filesystem::path& dir, bool quiet, std::ostream& err) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* e = std::getenv("HEXMPC_PLOT_SCRIPT")) candidates.emplace_back(e);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "scripts" / "plot_trace.py");
#ifdef HEXMPC_SOURCE_SCRIPTS_DIR
  candidates.push_back(fs::path(HEXMPC_SOURCE_SCRIPTS_DIR) / "plot_trace.py");
#endif
  fs::path script;
  for (const auto& c : candidates) {
    if (fs::is_regular_file(c, ec)) {
      script = c;
      break;
    }
  }
  if (script.empty()) {
    err << "hexmpc run: warning: --plot: scripts/plot_trace.py not found (set HEXMPC_PLOT_SCRIPT); no figures\n";
    return;
  }
  const char* py = std::getenv("HEXMPC_PYTHON");
  const std::string cmd = shell_quote(py && *py ? py : "python3") + " " + shell_quote(script.string()) + " " +
                          shell_quote(trace.string()) + " --out " + shell_quote(dir.string()) + (quiet ? " --quiet" : "");
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    err << "hexmpc run: warning: --plot: " << cmd << " failed ("
        << (rc != -1 && WIFEXITED(rc) ? "exit code " + std::to_string(WEXITSTATUS(rc)) : std::string("not run"))
        << "); the trace and summary are written\n";
  }
}

}  // namespace

void add_run_command(CLI::App& app, CommandContext& ctx) {
  auto args = std::make_shared<RunArgs>();
  auto* sub = app.add_subcommand("run", "Run one scenario: writes DIR/trace.csv and DIR/summary.json");
  sub->add_option("scenario", args->scenario, "Scenario JSON file (see configs/README.md)")->required();
  sub->add_option("--out,-o", args->out, "Output directory (default: out/<scenario name>)");
  sub->add_option("--set", args->sets,
                  "Override a value by JSON pointer, e.g. --set /controller/kmax=30 (repeatable; VALUE is JSON "
                  "or a plain string)");
  sub->add_flag("--no-trace", args->no_trace, "Write only summary.json");
  sub->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  sub->add_flag("--plot", args->plot,
                "Then draw the trace with scripts/plot_trace.py (python3 with matplotlib); a failure only warns");
  sub->add_flag("--allow-large", args->allow_large,
                "Run even when the trace or the controller's memory would exceed the limits (README: Limits)");
  sub->footer(kExitCodeHelp);
  sub->callback([&ctx, args] {
    ctx.action = [&ctx, args]() -> int {
      io::Scenario s;
      try {
        s = io::load_scenario(args->scenario, args->sets);
        io::require_within_limits(s, !args->no_trace, args->allow_large);
      } catch (const io::InputError& e) {
        ctx.err << "hexmpc run: " << e.what() << "\n";
        return kExitBadInput;
      }
      io::RunOptions opt;
      opt.out_dir = args->out.empty() ? std::filesystem::path("out") / s.name : std::filesystem::path(args->out);
      opt.write_trace = !args->no_trace;
      io::RunReport rep;
      int signal = 0;
      try {
        const SignalGuard guard;
        opt.interrupt = guard.interrupt();
        rep = io::run_scenario(s, opt);
        signal = guard.received();
      } catch (const io::OutputError& e) {
        ctx.err << "hexmpc run: " << e.what() << "\n";
        return kExitIo;
      } catch (const io::InputError& e) {
        ctx.err << "hexmpc run: " << e.what() << "\n";
        return kExitBadInput;
      }
      for (const auto& w : rep.warnings) ctx.err << "hexmpc run: warning: " << args->scenario << ": " << w << "\n";
      const int code = exit_code_for(rep.status, signal);
      if (!args->quiet || code != kExitOk) {
        std::ostream& o = code == kExitOk ? ctx.out : ctx.err;
        o << s.name << ": " << io::to_string(rep.status) << " at t = " << rep.record.outcome.t << " s, final position error "
          << std::setprecision(4) << rep.record.metrics.final_position_error << " m";
        if (rep.summary.contains("timing") && rep.summary["timing"].contains("update_us")) {
          o << ", median update " << rep.summary["timing"]["update_us"]["median"].get<double>() << " us";
        }
        if (!rep.record.outcome.message.empty()) o << " (" << rep.record.outcome.message << ")";
        if (rep.status == io::RunVerdict::interrupted) o << " [" << signal_name(signal) << "]";
        o << "; wrote " << rep.summary_file.string();
        if (!rep.trace_file.empty()) o << " and " << rep.trace_file.string();
        o << "\n";
      }
      if (args->plot && rep.status != io::RunVerdict::interrupted) {
        if (rep.trace_file.empty()) {
          ctx.err << "hexmpc run: warning: --plot: no trace was written; no figures\n";
        } else {
          ctx.out.flush();  // our line first, then the script's
          plot_trace(rep.trace_file, rep.trace_file.parent_path(), args->quiet, ctx.err);
        }
      }
      return code;
    };
  });
}

void add_validate_command(CLI::App& app, CommandContext& ctx) {
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto print = std::make_shared<bool>(false);
  auto no_trace = std::make_shared<bool>(false);
  auto allow_large = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("validate", "Check a scenario file without running it (writes nothing)");
  sub->add_option("scenario", *file, "Scenario JSON file")->required();
  sub->add_option("--set", *sets, "Override a value by JSON pointer, as for run");
  sub->add_flag("--print", *print, "Print the resolved scenario (every default filled in) as JSON");
  sub->add_flag("--no-trace", *no_trace, "Check the limits as for run --no-trace (no trace.csv)");
  sub->add_flag("--allow-large", *allow_large, "Check as for run --allow-large (README: Limits)");
  sub->footer("Checks what run checks before it starts: the file, and the trace size and controller memory "
              "against the limits (README: Limits). Exit codes: 0 valid, 2 bad input or beyond the limits.");
  sub->callback([&ctx, file, sets, print, no_trace, allow_large] {
    ctx.action = [&ctx, file, sets, print, no_trace, allow_large]() -> int {
      try {
        const io::Scenario s = io::load_scenario(*file, *sets);
        io::require_within_limits(s, !*no_trace, *allow_large);
        for (const auto& w : io::feasibility_warnings(s)) ctx.err << "hexmpc validate: warning: " << *file << ": " << w << "\n";
        if (*print) {
          ctx.out << s.resolved.dump(2) << "\n";
        } else {
          ctx.out << *file << ": ok (" << s.name << ", stopped rotors " << s.failure.rotors.describe()
                  << ", controller " << name_of(io::kControllerTypeNames, s.controller.type) << ", " << s.simulation.duration << " s)\n";
        }
        return kExitOk;
      } catch (const io::InputError& e) {
        ctx.err << "hexmpc validate: " << e.what() << "\n";
        return kExitBadInput;
      }
    };
  });
}

}  // namespace hexmpc::app

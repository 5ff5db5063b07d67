// hexmpc run / hexmpc validate.
#include <csignal>
#include <iomanip>
#include <ostream>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "io/errors.hpp"
#include "io/run_scenario.hpp"
#include "io/scenario.hpp"

namespace hexmpc::app {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted.store(true); }

struct RunArgs {
  std::string scenario;
  std::string out;
  std::vector<std::string> sets;
  bool no_trace = false;
  bool quiet = false;
};

int exit_code_for(const std::string& status) {
  if (status == "diverged" || status == "singular") return kExitNumerical;
  if (status == "integrator_failed") return kExitIntegrator;
  if (status == "interrupted") return 128 + SIGINT;
  return kExitOk;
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
  sub->footer(kExitCodeHelp);
  sub->callback([&ctx, args] {
    ctx.action = [&ctx, args]() -> int {
      io::Scenario s;
      try {
        s = io::load_scenario(args->scenario, args->sets);
      } catch (const io::InputError& e) {
        ctx.err << "hexmpc run: " << e.what() << "\n";
        return kExitBadInput;
      }
      io::RunOptions opt;
      opt.out_dir = args->out.empty() ? std::filesystem::path("out") / s.name : std::filesystem::path(args->out);
      opt.write_trace = !args->no_trace;
      opt.interrupt = &g_interrupted;
      g_interrupted.store(false);
      auto old_int = std::signal(SIGINT, on_signal);
      auto old_term = std::signal(SIGTERM, on_signal);
      io::RunReport rep;
      try {
        rep = io::run_scenario(s, opt);
      } catch (const io::OutputError& e) {
        std::signal(SIGINT, old_int);
        std::signal(SIGTERM, old_term);
        ctx.err << "hexmpc run: " << e.what() << "\n";
        return kExitIo;
      } catch (const io::InputError& e) {
        std::signal(SIGINT, old_int);
        std::signal(SIGTERM, old_term);
        ctx.err << "hexmpc run: " << e.what() << "\n";
        return kExitBadInput;
      }
      std::signal(SIGINT, old_int);
      std::signal(SIGTERM, old_term);
      const int code = exit_code_for(rep.status);
      if (!args->quiet || code != kExitOk) {
        std::ostream& o = code == kExitOk ? ctx.out : ctx.err;
        o << s.name << ": " << rep.status << " at t = " << rep.record.outcome.t << " s, final position error "
          << std::setprecision(4) << rep.record.metrics.final_position_error << " m";
        if (rep.summary.contains("timing") && rep.summary["timing"].contains("update_us")) {
          o << ", median update " << rep.summary["timing"]["update_us"]["median"].get<double>() << " us";
        }
        if (!rep.record.outcome.message.empty()) o << " (" << rep.record.outcome.message << ")";
        o << "; wrote " << rep.summary_file.string();
        if (!rep.trace_file.empty()) o << " and " << rep.trace_file.string();
        o << "\n";
      }
      return code;
    };
  });
}

void add_validate_command(CLI::App& app, CommandContext& ctx) {
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto print = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("validate", "Check a scenario file without running it (writes nothing)");
  sub->add_option("scenario", *file, "Scenario JSON file")->required();
  sub->add_option("--set", *sets, "Override a value by JSON pointer, as for run");
  sub->add_flag("--print", *print, "Print the resolved scenario (every default filled in) as JSON");
  sub->callback([&ctx, file, sets, print] {
    ctx.action = [&ctx, file, sets, print]() -> int {
      try {
        const io::Scenario s = io::load_scenario(*file, *sets);
        if (*print) {
          ctx.out << s.resolved.dump(2) << "\n";
        } else {
          ctx.out << *file << ": ok (" << s.name << ", stopped rotors " << s.failure.rotors.describe()
                  << ", controller " << s.controller.type << ", " << s.simulation.duration << " s)\n";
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

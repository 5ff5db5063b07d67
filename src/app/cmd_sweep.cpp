// hexmpc sweep: run a sweep file's runs in a thread pool, resumable, optionally one shard of N.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <ostream>
#include <tuple>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "app/signal_guard.hpp"
#include "batch/expansion.hpp"
#include "batch/sweep_runner.hpp"
#include "batch/sweep_spec.hpp"
#include "batch/thread_pool.hpp"
#include "io/errors.hpp"
#include "io/resource_limits.hpp"

namespace hexmpc::app {

namespace {

struct SweepArgs {
  std::string spec, out, shard, traces = "none";
  unsigned jobs = 0;
  std::vector<std::string> ids;
  bool list = false, quiet = false, allow_large = false;
};

// Runs the command, mapping every exception to an exit code (InputError 2, OutputError 5, anything
// else an internal error, 1), so that none leaves the sweep path uncaught.
template <class Command>
int guarded(std::ostream& err, Command&& command) {
  try {
    return command();
  } catch (const io::InputError& e) {
    err << "hexmpc sweep: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const io::OutputError& e) {
    err << "hexmpc sweep: " << e.what() << "\n";
    return kExitIo;
  } catch (const std::exception& e) {
    err << "hexmpc sweep: internal error: " << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    err << "hexmpc sweep: internal error: an exception that is not a std::exception\n";
    return kExitInternal;
  }
}

int report(CommandContext& ctx, const SweepArgs& args, const batch::SweepSpec& spec,
           const batch::SweepOptions& o, const batch::SweepReport& rep, int code) {
  if (!args.quiet || code != kExitOk) {
    std::ostream& os = code == kExitOk ? ctx.out : ctx.err;
    os << "sweep " << spec.name << ": " << rep.selected << " of " << rep.total << " runs in shard "
       << o.shard_k << "/" << o.shard_n << ", " << rep.skipped << " already done, ran " << rep.ran << " ("
       << rep.failed << " failed, " << rep.errors << " errors) on " << o.jobs << " jobs in " << rep.wall_s
       << " s (closed loops " << rep.run_wall_s << " s)";
    if (rep.torn_line_dropped) os << "; a torn last line of results.csv was dropped (its run was re-run)";
    if (rep.interrupted) os << "; interrupted: re-run the same command to resume";
    os << "; results in " << rep.results_file.string() << "\n";
  }
  return code;
}

int sweep(CommandContext& ctx, const SweepArgs& args) {
  const auto [k, n] = batch::parse_shard(args.shard);
  const batch::SweepSpec spec = batch::load_sweep_spec(args.spec);
  if (const std::string refused = io::check_sweep(batch::count_runs(spec), 0, 0, {}, args.allow_large);
      !refused.empty()) {
    ctx.err << "hexmpc sweep: " << args.spec << ": refused: " << refused << "\n";
    return kExitBadInput;
  }
  const batch::Expansion e = batch::expand(spec);
  if (args.list) {
    for (const auto* r : batch::select_runs(e, k, n, args.ids)) ctx.out << r->id << "\n";
    return kExitOk;
  }
  if (args.out.empty()) {
    ctx.err << "hexmpc sweep: --out DIR is required (unless --list)\n";
    return kExitBadInput;
  }
  batch::SweepOptions o;
  o.out_dir = args.out;
  o.jobs = args.jobs ? args.jobs : batch::default_jobs();
  o.shard_k = k;
  o.shard_n = n;
  o.only_ids = args.ids;
  o.traces = *value_named(batch::kTraceModeNames, args.traces);  // CLI11 checked the name
  const std::vector<const batch::RunSpec*> selected = batch::select_runs(e, k, n, args.ids);
  if (const std::string refused = batch::check_sweep_limits(selected, o.traces, o.jobs, args.allow_large);
      !refused.empty()) {
    ctx.err << "hexmpc sweep: " << args.spec << ": refused: " << refused << "\n";
    return kExitBadInput;
  }
  if (isatty(STDERR_FILENO)) o.progress = &ctx.err;
  batch::SweepReport rep;
  int signal = 0;
  {
    const SignalGuard guard;
    o.interrupt = guard.interrupt();
    rep = batch::run_sweep(spec, e, o);
    signal = guard.received();
  }
  return report(ctx, args, spec, o, rep, rep.interrupted ? exit_code_for_signal(signal) : kExitOk);
}

}  // namespace

void add_sweep_command(CLI::App& app, CommandContext& ctx) {
  auto args = std::make_shared<SweepArgs>();
  auto* sub = app.add_subcommand(
      "sweep", "Run a sweep file's runs in parallel: DIR/results.csv, one row per run (resumable)");
  sub->add_option("spec", args->spec, "Sweep JSON file (see docs/sweeps.md)")->required();
  sub->add_option("--out,-o", args->out, "Output directory (required unless --list)");
  sub->add_option("--jobs,-j", args->jobs, "Runs in parallel (default: the hardware threads)");
  sub->add_option(
      "--shard", args->shard,
      "Run only shard K of N (every N-th run), e.g. 2/8; default from SLURM_ARRAY_TASK_ID/COUNT, else 1/1");
  sub->add_option("--id", args->ids, "Run only this run id (repeatable), e.g. one line of --list");
  sub->add_option("--traces", args->traces,
                  "Per-run DIR/runs/<id>/ trace.csv and summary.json: none, all or failed")
      ->check(CLI::IsMember(names_of(batch::kTraceModeNames)));
  sub->add_flag("--list", args->list, "Print the run ids (of the shard), one per line, and run nothing");
  sub->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  sub->add_flag("--allow-large", args->allow_large,
                "Run even when the runs, their traces or their memory exceed the limits (README: Limits)");
  sub->footer(kExitCodeHelp);
  sub->callback([&ctx, args] {
    ctx.action = [&ctx, args]() -> int { return guarded(ctx.err, [&] { return sweep(ctx, *args); }); };
  });
}

}  // namespace hexmpc::app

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
    ctx.action = [&ctx, args]() -> int {
      int k = 1, n = 1;
      try {
        std::tie(k, n) = batch::parse_shard(args->shard);
      } catch (const io::InputError& err) {
        ctx.err << "hexmpc sweep: " << err.what() << "\n";
        return kExitBadInput;
      }
      batch::SweepSpec spec;
      batch::Expansion e;
      try {
        spec = batch::load_sweep_spec(args->spec);
        if (const std::string refused = io::check_sweep(batch::count_runs(spec), 0, 0, {}, args->allow_large);
            !refused.empty()) {
          ctx.err << "hexmpc sweep: " << args->spec << ": refused: " << refused << "\n";
          return kExitBadInput;
        }
        e = batch::expand(spec);
        if (args->list) {
          for (const auto* r : batch::select_runs(e, k, n, args->ids)) ctx.out << r->id << "\n";
          return kExitOk;
        }
      } catch (const io::InputError& err) {
        ctx.err << "hexmpc sweep: " << err.what() << "\n";
        return kExitBadInput;
      }
      if (args->out.empty()) {
        ctx.err << "hexmpc sweep: --out DIR is required (unless --list)\n";
        return kExitBadInput;
      }
      batch::SweepOptions o;
      o.out_dir = args->out;
      o.jobs = args->jobs ? args->jobs : batch::default_jobs();
      o.shard_k = k;
      o.shard_n = n;
      o.only_ids = args->ids;
      o.traces = *value_named(batch::kTraceModeNames, args->traces);  // CLI11 checked the name
      {
        std::vector<const batch::RunSpec*> selected;
        try {
          selected = batch::select_runs(e, k, n, args->ids);
        } catch (const io::InputError& err) {
          ctx.err << "hexmpc sweep: " << err.what() << "\n";
          return kExitBadInput;
        }
        if (const std::string refused =
                batch::check_sweep_limits(selected, o.traces, o.jobs, args->allow_large);
            !refused.empty()) {
          ctx.err << "hexmpc sweep: " << args->spec << ": refused: " << refused << "\n";
          return kExitBadInput;
        }
      }
      if (isatty(STDERR_FILENO)) o.progress = &ctx.err;
      batch::SweepReport rep;
      int code = kExitOk, signal = 0;
      try {
        const SignalGuard guard;
        o.interrupt = guard.interrupt();
        rep = batch::run_sweep(spec, e, o);
        signal = guard.received();
      } catch (const io::InputError& err) {
        ctx.err << "hexmpc sweep: " << err.what() << "\n";
        code = kExitBadInput;
      } catch (const io::OutputError& err) {
        ctx.err << "hexmpc sweep: " << err.what() << "\n";
        code = kExitIo;
      }
      if (code != kExitOk) return code;
      if (rep.interrupted) code = exit_code_for_signal(signal);
      if (!args->quiet || code != kExitOk) {
        std::ostream& os = code == kExitOk ? ctx.out : ctx.err;
        os << "sweep " << spec.name << ": " << rep.selected << " of " << rep.total << " runs in shard " << k
           << "/" << n << ", " << rep.skipped << " already done, ran " << rep.ran << " (" << rep.failed
           << " failed, " << rep.errors << " errors) on " << o.jobs << " jobs in " << rep.wall_s
           << " s (closed loops " << rep.run_wall_s << " s)";
        if (rep.torn_line_dropped) os << "; a torn last line of results.csv was dropped (its run was re-run)";
        if (rep.interrupted) os << "; interrupted: re-run the same command to resume";
        os << "; results in " << rep.results_file.string() << "\n";
      }
      return code;
    };
  });
}

}  // namespace hexmpc::app

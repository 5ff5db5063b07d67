// hexmpc merge: combine sweep outputs (shards, machines) into one results file.
#include <ostream>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "batch/expansion.hpp"
#include "batch/merge.hpp"
#include "batch/sweep_spec.hpp"
#include "io/errors.hpp"

namespace hexmpc::app {

namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out, spec;
  bool require_complete = false, quiet = false;
};

void print_ids(std::ostream& os, const char* what, const std::vector<std::string>& ids) {
  os << "hexmpc merge: " << ids.size() << " " << what << ":";
  for (std::size_t i = 0; i < ids.size() && i < 10; ++i) os << " " << ids[i];
  if (ids.size() > 10) os << " ...";
  os << "\n";
}

}  // namespace

void add_merge_command(CLI::App& app, CommandContext& ctx) {
  auto args = std::make_shared<MergeArgs>();
  auto* sub = app.add_subcommand("merge", "Combine the results.csv of sweep outputs (shards) into one file");
  sub->add_option("inputs", args->inputs, "Sweep output directories (or results files)")->required();
  sub->add_option("--out,-o", args->out, "The merged results file")->required();
  sub->add_option("--spec", args->spec, "The sweep file: list the runs that are missing, order rows as the sweep");
  sub->add_flag("--require-complete", args->require_complete, "Missing runs are an error (exit 2; the file is still written)");
  sub->add_flag("--quiet,-q", args->quiet, "Print nothing on success");
  sub->footer(kExitCodeHelp);
  sub->callback([&ctx, args] {
    ctx.action = [&ctx, args]() -> int {
      batch::MergeReport rep;
      try {
        std::optional<batch::Expansion> e;
        if (!args->spec.empty()) e = batch::expand(batch::load_sweep_spec(args->spec));
        std::vector<std::filesystem::path> in(args->inputs.begin(), args->inputs.end());
        rep = batch::merge_results(in, args->out, e ? &*e : nullptr);
      } catch (const io::InputError& err) {
        ctx.err << "hexmpc merge: " << err.what() << "\n";
        return kExitBadInput;
      } catch (const io::OutputError& err) {
        ctx.err << "hexmpc merge: " << err.what() << "\n";
        return kExitIo;
      }
      for (const auto& f : rep.torn_inputs) ctx.err << "hexmpc merge: " << f << ": ignored a torn last line\n";
      if (!rep.conflicts.empty()) {
        print_ids(ctx.err, "run ids with conflicting rows (nothing written)", rep.conflicts);
        return kExitBadInput;
      }
      if (!rep.unknown.empty()) print_ids(ctx.err, "run ids not in the sweep file", rep.unknown);
      std::size_t missing = rep.missing.size();
      if (rep.expected_total && args->spec.empty() && *rep.expected_total > rep.rows_written) {
        missing = *rep.expected_total - rep.rows_written;
      }
      if (!rep.missing.empty()) print_ids(ctx.err, "runs missing", rep.missing);
      else if (missing) ctx.err << "hexmpc merge: " << missing << " runs missing (give --spec to list them)\n";
      if (!args->quiet) {
        ctx.out << "merged " << rep.rows_read << " rows from " << rep.inputs << " inputs into " << rep.rows_written
                << " runs (" << rep.identical_duplicates << " identical duplicates dropped)";
        if (rep.expected_total) ctx.out << " of " << *rep.expected_total << " expected";
        ctx.out << "; wrote " << args->out << "\n";
      }
      return args->require_complete && missing ? kExitBadInput : kExitOk;
    };
  });
}

}  // namespace hexmpc::app

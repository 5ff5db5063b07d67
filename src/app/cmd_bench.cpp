// hexmpc bench: the command line of batch/bench.hpp (what it times and how: there).
#include <sched.h>

#include <sstream>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "batch/bench.hpp"
#include "io/atomic_file.hpp"
#include "io/errors.hpp"
#include "io/json_reader.hpp"

namespace hexmpc::app {

namespace {

struct BenchArgs {
  std::vector<std::string> scenarios;
  std::string models = "quaternion,euler";
  int repeat = 3;
  double duration = 20.0;
  int warmup = 200;
  std::string out;
  std::vector<std::string> sets;
  int pin = -1;
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

/// Pins this process to `cpu` (sched_setaffinity); an error message when it cannot, naming the
/// CPUs it may use.
std::string pin_to_cpu(int cpu) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0)
    return "--pin: cannot read this process's CPU set";
  if (cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &allowed)) {
    std::string list;
    for (int k = 0; k < CPU_SETSIZE; ++k)
      if (CPU_ISSET(k, &allowed)) list += (list.empty() ? "" : ",") + std::to_string(k);
    return "--pin: CPU " + std::to_string(cpu) + " is not one this process may run on (" + list + ")";
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  if (sched_setaffinity(0, sizeof(one), &one) != 0)
    return "--pin: sched_setaffinity to CPU " + std::to_string(cpu) + " failed";
  return "";
}

}  // namespace

void add_bench_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<BenchArgs>();
  auto* sub = app.add_subcommand(
      "bench",
      "Time every C/GMRES update in closed loop (steady clock, update() only, plant excluded), for each "
      "scenario and attitude model; prints a table and writes bench.csv and bench.json");
  sub->add_option("scenarios", a->scenarios,
                  "Scenario files (default: the paper's seven cases, preconditioned GMRES, from a 20 degree "
                  "roll at rest; case 7 "
                  "level)");
  sub->add_option("--models", a->models, "Comma-separated attitude models")->capture_default_str();
  sub->add_option("--repeat,-r", a->repeat, "Runs per scenario and model, interleaved")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  sub->add_option("--duration", a->duration, "Simulated seconds per run (overrides the scenario)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sub->add_option("--warmup", a->warmup, "Updates discarded at the start of each run")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--out,-o", a->out, "Directory for bench.csv and bench.json (default: print only)");
  sub->add_option("--set", a->sets, "Override a value in every scenario by JSON pointer, as for run");
  sub->add_option("--pin", a->pin,
                  "Pin the process to this CPU for the worst case (as taskset -c CPU does); keep the other "
                  "CPUs' load away from it")
      ->check(CLI::NonNegativeNumber);
  sub->footer(kExitCodeHelp);
  sub->callback([&ctx, a] {
    ctx.action = [&ctx, a]() -> int {
      batch::BenchSettings b;
      b.repeat = a->repeat;
      b.duration = a->duration;
      b.warmup = a->warmup;
      b.sets = a->sets;
      if (a->pin >= 0) {
        if (const std::string error = pin_to_cpu(a->pin); !error.empty()) {
          ctx.err << "hexmpc bench: " << error << "\n";
          return kExitBadInput;
        }
        b.pinned_cpu = a->pin;
      }
      for (const auto& m : split_list(a->models)) {
        const auto model = value_named(sim::AttitudeModels::names, m);
        if (!model) {
          std::string known;
          for (const auto& n : names_of(sim::AttitudeModels::names)) known += (known.empty() ? "" : ", ") + n;
          ctx.err << "hexmpc bench: --models: expected a comma-separated list of " << known << ", got \"" << m
                  << "\"\n";
          return kExitBadInput;
        }
        b.models.push_back(*model);
      }
      std::vector<batch::BenchCase> cases;
      std::vector<batch::BenchCell> cells;
      try {
        if (a->scenarios.empty()) {
          cases = batch::default_bench_cases();
        } else {
          for (const auto& f : a->scenarios) {
            cases.push_back({std::filesystem::path(f).stem().string(), io::read_json_file(f), f,
                             std::filesystem::path(f).parent_path()});
          }
        }
        cells = batch::run_bench(cases, b);
      } catch (const io::InputError& e) {
        ctx.err << "hexmpc bench: " << e.what() << "\n";
        return kExitBadInput;
      }
      batch::print_bench_table(ctx.out, cells, b);
      if (!a->out.empty()) {
        try {
          io::ensure_directory(a->out);
          io::AtomicFile fc(std::filesystem::path(a->out) / "bench.csv");
          fc.stream() << batch::bench_csv(cells);
          fc.commit();
          io::AtomicFile fj(std::filesystem::path(a->out) / "bench.json");
          fj.stream() << batch::bench_json(cells, b).dump(2) << "\n";
          fj.commit();
        } catch (const io::OutputError& e) {
          ctx.err << "hexmpc bench: " << e.what() << "\n";
          return kExitIo;
        }
      }
      return kExitOk;
    };
  });
}

}  // namespace hexmpc::app

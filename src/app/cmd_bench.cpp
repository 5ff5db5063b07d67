// hexmpc bench: time every C/GMRES update in closed loop, quaternion vs Euler model, interleaved
// so that machine drift hits both, and report medians, tails and the ratio measured in one run.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "io/atomic_file.hpp"
#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/run_scenario.hpp"
#include "io/scenario.hpp"
#include "io/system_info.hpp"

namespace hexmpc::app {

namespace {

using nlohmann::json;

struct BenchArgs {
  std::vector<std::string> scenarios;
  std::string models = "quaternion,euler";
  int repeat = 3;
  double duration = 20.0;
  int warmup = 200;
  std::string out;
  std::vector<std::string> sets;
};

struct Case {
  std::string label;
  json doc;
  std::string file;
  std::filesystem::path base_dir;
};

/// The default set: the paper's seven cases (Tables 1-5, u_max of Sec. 4.1, N = 50, kmax = 5) with
/// the recommended configs' preconditioned GMRES, from a benign start (a 20 degree roll at rest;
/// case 7 level at rest, as in the paper), so that both attitude models can fly the whole run.
/// Case 6 takes w3bar = -11.2 rad/s as its recommended config does.
std::vector<Case> default_cases() {
  std::vector<Case> out;
  for (int c = 1; c <= 7; ++c) {
    json d = {{"name", "bench-case" + std::to_string(c)},
              {"failure", {{"case", c}}},
              {"airframe", {{"u_max", c >= 4 ? 12.0 : 6.0}}},
              {"initial_state",
               {{"velocity", {0, 0, 0}}, {"angular_velocity", {0, 0, 0}}, {"euler_angles", {0.349066, 0, 0}}}},
              {"controller", {{"type", "cgmres"}, {"preconditioner", "stage_block"}}}};
    if (c == 6) d["cost"] = {{"yaw_rate_reference", {{"w3bar", -11.2}}}};
    if (c == 7) d["initial_state"]["euler_angles"] = {0, 0, 0};
    out.push_back({"case" + std::to_string(c), d, "(built-in bench case " + std::to_string(c) + ")", "."});
  }
  return out;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

double quantile(std::vector<double>& v, double p) {
  std::sort(v.begin(), v.end());
  return io::quantile_of_sorted(v, p);
}

struct Cell {
  std::vector<double> us;
  std::vector<std::string> statuses;
  double dt = 0.0;
  long updates_run = 0;
};

}  // namespace

void add_bench_command(CLI::App& app, CommandContext& ctx) {
  auto a = std::make_shared<BenchArgs>();
  auto* sub = app.add_subcommand(
      "bench",
      "Time every C/GMRES update in closed loop (steady clock, update() only, plant excluded), for each "
      "scenario and attitude model; prints a table and writes bench.csv and bench.json");
  sub->add_option("scenarios", a->scenarios,
                  "Scenario files (default: the paper's seven cases, preconditioned GMRES, from a 20 degree roll at rest; case 7 "
                  "level)");
  sub->add_option("--models", a->models, "Comma-separated attitude models")->capture_default_str();
  sub->add_option("--repeat,-r", a->repeat, "Runs per scenario and model, interleaved")->capture_default_str()
      ->check(CLI::Range(1, 1000));
  sub->add_option("--duration", a->duration, "Simulated seconds per run (overrides the scenario)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--warmup", a->warmup, "Updates discarded at the start of each run")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--out,-o", a->out, "Directory for bench.csv and bench.json (default: print only)");
  sub->add_option("--set", a->sets, "Override a value in every scenario by JSON pointer, as for run");
  sub->footer(kExitCodeHelp);
  sub->callback([&ctx, a] {
    ctx.action = [&ctx, a]() -> int {
      const auto models = split_list(a->models);
      for (const auto& m : models) {
        if (m != "quaternion" && m != "euler") {
          ctx.err << "hexmpc bench: --models: expected quaternion and/or euler, got \"" << m << "\"\n";
          return kExitBadInput;
        }
      }
      std::vector<Case> cases;
      if (a->scenarios.empty()) {
        cases = default_cases();
      } else {
        for (const auto& f : a->scenarios) {
          try {
            cases.push_back({std::filesystem::path(f).stem().string(), io::read_json_file(f), f,
                             std::filesystem::path(f).parent_path()});
          } catch (const io::InputError& e) {
            ctx.err << "hexmpc bench: " << e.what() << "\n";
            return kExitBadInput;
          }
        }
      }
      // Resolve every (case, model) scenario up front: a bad input fails before any timing.
      std::map<std::pair<std::size_t, std::string>, io::Scenario> scen;
      for (std::size_t i = 0; i < cases.size(); ++i) {
        for (const auto& m : models) {
          json d = cases[i].doc;
          try {
            for (const auto& s : a->sets) io::apply_override(d, s, cases[i].file);
            if (io::parse_scenario(d, cases[i].file, cases[i].base_dir).controller.type != "cgmres") {
              ctx.err << "hexmpc bench: " << cases[i].file << ": /controller/type: expected \"cgmres\"\n";
              return kExitBadInput;
            }
            std::ostringstream dur;
            dur << std::setprecision(17) << a->duration;
            io::apply_override(d, "/simulation/duration=" + dur.str(), cases[i].file);
            io::apply_override(d, "/controller/model=" + m, cases[i].file);
            io::apply_override(d, "/output/trace=false", cases[i].file);
            io::Scenario s = io::parse_scenario(d, cases[i].file, cases[i].base_dir);
            scen.emplace(std::make_pair(i, m), std::move(s));
          } catch (const io::InputError& e) {
            ctx.err << "hexmpc bench: " << e.what() << "\n";
            return kExitBadInput;
          }
        }
      }
      std::map<std::pair<std::size_t, std::string>, Cell> cells;
      for (int r = 0; r < a->repeat; ++r) {
        for (std::size_t i = 0; i < cases.size(); ++i) {
          // Alternate the model order per repeat so drift does not favour one model.
          std::vector<std::string> order = models;
          if (r % 2 == 1) std::reverse(order.begin(), order.end());
          for (const auto& m : order) {
            const io::Scenario& s = scen.at({i, m});
            io::RunOptions opt;
            opt.write_trace = false;
            try {
              io::RunReport rep = io::run_scenario(s, opt);
              Cell& c = cells[{i, m}];
              c.dt = s.controller.dt;
              c.statuses.push_back(rep.status);
              c.updates_run += static_cast<long>(rep.update_us.size());
              const auto skip = std::min<std::size_t>(static_cast<std::size_t>(a->warmup), rep.update_us.size());
              c.us.insert(c.us.end(), rep.update_us.begin() + static_cast<long>(skip), rep.update_us.end());
            } catch (const io::InputError& e) {
              ctx.err << "hexmpc bench: " << e.what() << "\n";
              return kExitBadInput;
            }
          }
        }
      }
      // Table, CSV and JSON.
      json results = json::array();
      std::ostringstream csv;
      csv << "scenario,model,runs,statuses,updates,median_us,mean_us,p99_us,max_us,updates_per_s,realtime_margin_p99,"
             "ratio_quaternion_over_euler_median\n";
      auto& o = ctx.out;
      o << std::left << std::setw(10) << "scenario" << std::setw(11) << "model" << std::right << std::setw(8)
        << "updates" << std::setw(10) << "median" << std::setw(10) << "mean" << std::setw(10) << "p99" << std::setw(10)
        << "max" << std::setw(10) << "upd/s" << std::setw(9) << "p99/dt" << std::setw(8) << "q/e" << "  status\n";
      for (std::size_t i = 0; i < cases.size(); ++i) {
        double med_q = NAN, med_e = NAN;
        for (const auto& m : models) {
          Cell& c = cells[{i, m}];
          if (c.us.empty()) continue;
          const double med = quantile(c.us, 0.5);
          (m == "quaternion" ? med_q : med_e) = med;
        }
        const double ratio = med_q / med_e;
        for (const auto& m : models) {
          Cell& c = cells[{i, m}];
          std::string st;
          for (std::size_t k = 0; k < c.statuses.size(); ++k) st += (k ? "|" : "") + c.statuses[k];
          if (c.us.empty()) {
            o << std::left << std::setw(10) << cases[i].label << std::setw(11) << m << "  no timed updates  " << st << "\n";
            continue;
          }
          double sum = 0.0;
          for (double v : c.us) sum += v;
          const double mean = sum / static_cast<double>(c.us.size());
          const double med = quantile(c.us, 0.5), p99 = quantile(c.us, 0.99), mx = c.us.back();
          const double margin = p99 * 1e-6 / c.dt;
          o << std::left << std::setw(10) << cases[i].label << std::setw(11) << m << std::right << std::fixed
            << std::setprecision(1) << std::setw(8) << c.us.size() << std::setw(10) << med << std::setw(10) << mean
            << std::setw(10) << p99 << std::setw(10) << mx << std::setw(10) << std::setprecision(0) << 1e6 / mean
            << std::setw(9) << std::setprecision(3) << margin << std::setw(8)
            << (std::isfinite(ratio) ? ratio : 0.0) << "  " << st << "\n";
          o.unsetf(std::ios::floatfield);
          csv << cases[i].label << "," << m << "," << c.statuses.size() << "," << st << "," << c.us.size() << ","
              << med << "," << mean << "," << p99 << "," << mx << "," << 1e6 / mean << "," << margin << ","
              << (std::isfinite(ratio) ? std::to_string(ratio) : "") << "\n";
          json row = {{"scenario", cases[i].label}, {"model", m}, {"runs", c.statuses.size()}, {"statuses", c.statuses},
                      {"updates_timed", c.us.size()}, {"updates_run", c.updates_run}, {"median_us", med},
                      {"mean_us", mean}, {"p99_us", p99}, {"max_us", mx}, {"updates_per_s", 1e6 / mean},
                      {"realtime_margin_p99", margin}, {"dt", c.dt}};
          if (std::isfinite(ratio)) row["ratio_quaternion_over_euler_median"] = ratio;
          // The distribution, for plots (scripts/plot_bench.py): quantiles of the timed updates.
          json qp = json::array(), qv = json::array();
          for (double p : {0.0, 0.001, 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99, 0.999, 1.0}) {
            qp.push_back(p);
            qv.push_back(io::quantile_of_sorted(c.us, p));
          }
          row["quantiles_us"] = {{"p", qp}, {"us", qv}};
          results.push_back(row);
        }
      }
      o << "Times in microseconds per update (steady clock, update() only, first " << a->warmup
        << " updates of each run discarded); p99/dt < 1 means real time; q/e = median quaternion / median Euler, "
           "measured in this run. CPU: " << io::cpu_model() << "\n";
      if (!a->out.empty()) {
        json j = {{"results", results},
                  {"settings", {{"repeat", a->repeat}, {"duration", a->duration}, {"warmup", a->warmup},
                                {"models", models}, {"interleaved", true}}},
                  {"software", io::software_and_machine()}};
        try {
          io::ensure_directory(a->out);
          io::AtomicFile fc(std::filesystem::path(a->out) / "bench.csv");
          fc.stream() << csv.str();
          fc.commit();
          io::AtomicFile fj(std::filesystem::path(a->out) / "bench.json");
          fj.stream() << j.dump(2) << "\n";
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

#pragma once
// hexmpc bench below the CLI: time every C/GMRES update in closed loop for each scenario and
// attitude model, the models interleaved (and their order alternated per repeat) so that machine
// drift hits both, and report medians, tails and the quaternion/Euler ratio measured in one run.
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "io/recovery_judge.hpp"
#include "sim/registry.hpp"

namespace hexmpc::batch {

/// One scenario to time: a document (before --set and the bench's own overrides).
struct BenchCase {
  std::string label;
  nlohmann::json doc;
  std::string file;  // for messages
  std::filesystem::path base_dir;
};

/// The default set: the paper's seven cases (Tables 1-5, u_max of Sec. 4.1, N = 50, kmax = 5)
/// with the recommended configs' preconditioned GMRES, from a benign start (a 20 degree roll at
/// rest; case 7 level at rest, as in the paper), so that both attitude models can fly the whole
/// run. Case 6 takes w3bar = -11.2 rad/s as its recommended config does.
std::vector<BenchCase> default_bench_cases();

struct BenchSettings {
  std::vector<sim::AttitudeModel> models;
  int repeat = 3;                 // runs per scenario and model
  double duration = 20.0;         // simulated seconds per run
  int warmup = 200;               // updates discarded at the start of each run
  std::vector<std::string> sets;  // --set overrides for every scenario
  int pinned_cpu = -1;            // the CPU the process was pinned to (--pin), -1: not pinned
};

/// The times of one (scenario, model).
struct BenchCell {
  std::string scenario;
  sim::AttitudeModel model = sim::AttitudeModel::quaternion;
  std::vector<double> us;  // timed updates, sorted [us]
  // The work of the timed updates (evaluations of F (13)), for what the tail is made of; empty
  // when a run did not count it.
  std::vector<double> us_per_evaluation;  // each timed update's time / its evaluations [us], sorted
  double max_evaluations = std::nan("");  // the evaluations of the slowest counted update ...
  double max_counted_us = -1.0;           // ... and its time [us] (-1: none counted)
  std::vector<io::RunVerdict> statuses;
  double dt = 0.0;
  long updates_run = 0;
  double ratio_quaternion_over_euler = 0.0;  // of the medians; NaN unless both were timed
  double median() const;
  double mean() const;
  double quantile(double p) const;
  /// The median time per evaluation of F over the timed updates (NaN when not counted).
  /// run_bench() sorts us and us_per_evaluation once, after the last run.
  double median_us_per_evaluation() const;
  /// The part of the slowest update's time its evaluations at that median do not explain: the
  /// machine's (preemption, interrupts, caches), not the method's work (NaN when not counted).
  double max_unexplained_us() const;
  std::string statuses_text() const;  // "recovered|recovered|..."
};

/// Resolves every (case, model) scenario first (InputError before any timing: a bad file, or a
/// scenario whose controller is not C/GMRES), then runs them.
std::vector<BenchCell> run_bench(const std::vector<BenchCase>& cases, const BenchSettings& settings);

/// The fixed-width table, bench.csv and bench.json.
void print_bench_table(std::ostream& out, const std::vector<BenchCell>& cells, const BenchSettings& settings);
std::string bench_csv(const std::vector<BenchCell>& cells);
nlohmann::json bench_json(const std::vector<BenchCell>& cells, const BenchSettings& settings);

}  // namespace hexmpc::batch

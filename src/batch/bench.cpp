#include "batch/bench.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "io/errors.hpp"
#include "io/run_scenario.hpp"
#include "io/scenario.hpp"
#include "io/system_info.hpp"

namespace hexmpc::batch {

using nlohmann::json;

std::vector<BenchCase> default_bench_cases() {
  std::vector<BenchCase> out;
  for (int c = 1; c <= 7; ++c) {
    json d = {
        {"name", "bench-case" + std::to_string(c)},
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

double BenchCell::quantile(double p) const { return io::quantile_of_sorted(us, p); }
double BenchCell::median() const { return quantile(0.5); }
double BenchCell::mean() const {
  double sum = 0.0;
  for (double v : us) sum += v;
  return sum / static_cast<double>(us.size());
}
double BenchCell::median_us_per_evaluation() const {
  if (us_per_evaluation.empty()) return NAN;
  return io::quantile_of_sorted(us_per_evaluation, 0.5);
}
double BenchCell::max_unexplained_us() const {
  if (max_counted_us < 0.0) return NAN;
  return max_counted_us - max_evaluations * median_us_per_evaluation();
}
std::string BenchCell::statuses_text() const {
  std::string st;
  for (std::size_t k = 0; k < statuses.size(); ++k)
    st += (k ? "|" : "") + std::string(io::to_string(statuses[k]));
  return st;
}

std::vector<BenchCell> run_bench(const std::vector<BenchCase>& cases, const BenchSettings& b) {
  const auto model_name = [](sim::AttitudeModel m) {
    return std::string(name_of(sim::AttitudeModels::names, m));
  };
  // Resolve every (case, model) scenario up front: a bad input fails before any timing.
  std::vector<std::vector<io::Scenario>> scen(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    for (const auto m : b.models) {
      json d = cases[i].doc;
      for (const auto& s : b.sets) io::apply_override(d, s, cases[i].file);
      if (io::parse_scenario(d, cases[i].file, cases[i].base_dir).controller.type !=
          io::ControllerType::cgmres) {
        throw io::InputError(cases[i].file, "/controller/type", "expected \"cgmres\"");
      }
      std::ostringstream dur;
      dur << std::setprecision(17) << b.duration;
      io::apply_override(d, "/simulation/duration=" + dur.str(), cases[i].file);
      io::apply_override(d, "/controller/model=" + model_name(m), cases[i].file);
      io::apply_override(d, "/output/trace=false", cases[i].file);
      scen[i].push_back(io::parse_scenario(d, cases[i].file, cases[i].base_dir));
    }
  }
  std::vector<BenchCell> cells;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    for (const auto m : b.models) {
      BenchCell c;
      c.scenario = cases[i].label;
      c.model = m;
      cells.push_back(c);
    }
  }
  const std::size_t nm = b.models.size();
  for (int r = 0; r < b.repeat; ++r) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      for (std::size_t k = 0; k < nm; ++k) {
        const std::size_t j = r % 2 == 1 ? nm - 1 - k : k;  // alternate the model order per repeat
        const io::Scenario& s = scen[i][j];
        io::RunOptions opt;
        opt.write_trace = false;
        const io::RunReport rep = io::run_scenario(s, opt);
        BenchCell& c = cells[i * nm + j];
        c.dt = s.controller.dt;
        c.statuses.push_back(rep.status);
        c.updates_run += static_cast<long>(rep.update_us.size());
        const auto skip = std::min<std::size_t>(static_cast<std::size_t>(b.warmup), rep.update_us.size());
        if (rep.update_work.size() == rep.update_us.size()) {
          for (std::size_t k = skip; k < rep.update_us.size(); ++k) {
            if (rep.update_work[k] <= 0) continue;
            c.us_per_evaluation.push_back(rep.update_us[k] / rep.update_work[k]);
            if (rep.update_us[k] > c.max_counted_us) {
              c.max_counted_us = rep.update_us[k];
              c.max_evaluations = rep.update_work[k];
            }
          }
        }
        c.us.insert(c.us.end(), rep.update_us.begin() + static_cast<long>(skip), rep.update_us.end());
      }
    }
  }
  for (auto& c : cells) {
    std::sort(c.us.begin(), c.us.end());
    std::sort(c.us_per_evaluation.begin(), c.us_per_evaluation.end());
  }
  for (std::size_t i = 0; i < cases.size(); ++i) {
    double med_q = NAN, med_e = NAN;
    for (std::size_t j = 0; j < nm; ++j) {
      const BenchCell& c = cells[i * nm + j];
      if (c.us.empty()) continue;
      if (c.model == sim::AttitudeModel::quaternion) med_q = c.median();
      if (c.model == sim::AttitudeModel::euler) med_e = c.median();
    }
    for (std::size_t j = 0; j < nm; ++j) cells[i * nm + j].ratio_quaternion_over_euler = med_q / med_e;
  }
  return cells;
}

void print_bench_table(std::ostream& o, const std::vector<BenchCell>& cells, const BenchSettings& b) {
  // The scenario column as wide as its longest name, so that it never runs into the model's.
  int width = 10;
  for (const auto& c : cells) width = std::max(width, static_cast<int>(c.scenario.size()) + 2);
  o << std::left << std::setw(width) << "scenario" << std::setw(11) << "model" << std::right << std::setw(8)
    << "updates" << std::setw(10) << "median" << std::setw(10) << "mean" << std::setw(10) << "p99"
    << std::setw(10) << "p99.9" << std::setw(10) << "max" << std::setw(9) << "max_F" << std::setw(10)
    << "unexpl" << std::setw(10) << "upd/s" << std::setw(9) << "p99/dt" << std::setw(8) << "q/e"
    << "  status\n";
  for (const auto& c : cells) {
    const std::string m(name_of(sim::AttitudeModels::names, c.model));
    if (c.us.empty()) {
      o << std::left << std::setw(width) << c.scenario << std::setw(11) << m << "  no timed updates  "
        << c.statuses_text() << "\n";
      continue;
    }
    const double mean = c.mean(), p99 = c.quantile(0.99), ratio = c.ratio_quaternion_over_euler;
    o << std::left << std::setw(width) << c.scenario << std::setw(11) << m << std::right << std::fixed
      << std::setprecision(1) << std::setw(8) << c.us.size() << std::setw(10) << c.median() << std::setw(10)
      << mean << std::setw(10) << p99 << std::setw(10) << c.quantile(0.999) << std::setw(10) << c.us.back()
      << std::setw(9) << std::setprecision(0) << c.max_evaluations << std::setw(10) << std::setprecision(1)
      << c.max_unexplained_us() << std::setw(10) << std::setprecision(0) << 1e6 / mean << std::setw(9)
      << std::setprecision(3) << p99 * 1e-6 / c.dt << std::setw(8);
    // q/e needs both models timed in this run; "-" otherwise, never a made-up 0.
    if (std::isfinite(ratio)) {
      o << ratio;
    } else {
      o << "-";
    }
    o << "  " << c.statuses_text() << "\n";
    o.unsetf(std::ios::floatfield);
  }
  o << "Times in microseconds per update (steady clock, update() only, first " << b.warmup
    << " updates of each run discarded); p99/dt < 1 means real time; max_F = evaluations of F (13) of the "
       "slowest "
       "update, unexpl = its time less max_F at the median time per evaluation (the machine's share); q/e = "
       "median "
       "quaternion / median Euler, measured in this run. CPU: "
    << io::cpu_model();
  if (b.pinned_cpu >= 0) o << ", pinned to CPU " << b.pinned_cpu;
  o << "\n";
}

std::string bench_csv(const std::vector<BenchCell>& cells) {
  std::ostringstream csv;
  csv << "scenario,model,runs,statuses,updates,median_us,mean_us,p99_us,max_us,updates_per_s,realtime_margin_"
         "p99,"
         "ratio_quaternion_over_euler_median,p999_us,max_update_evaluations,median_us_per_evaluation,"
         "max_unexplained_us\n";
  const auto number = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string(); };
  for (const auto& c : cells) {
    if (c.us.empty()) continue;
    const double mean = c.mean(), p99 = c.quantile(0.99), ratio = c.ratio_quaternion_over_euler;
    csv << c.scenario << "," << name_of(sim::AttitudeModels::names, c.model) << "," << c.statuses.size()
        << "," << c.statuses_text() << "," << c.us.size() << "," << c.median() << "," << mean << "," << p99
        << "," << c.us.back() << "," << 1e6 / mean << "," << p99 * 1e-6 / c.dt << "," << number(ratio) << ","
        << c.quantile(0.999) << "," << number(c.max_evaluations) << ","
        << number(c.median_us_per_evaluation()) << "," << number(c.max_unexplained_us()) << "\n";
  }
  return csv.str();
}

json bench_json(const std::vector<BenchCell>& cells, const BenchSettings& b) {
  json results = json::array();
  for (const auto& c : cells) {
    if (c.us.empty()) continue;
    const double mean = c.mean(), p99 = c.quantile(0.99), ratio = c.ratio_quaternion_over_euler;
    json statuses = json::array();
    for (const auto v : c.statuses) statuses.push_back(io::to_string(v));
    json row = {{"scenario", c.scenario},
                {"model", name_of(sim::AttitudeModels::names, c.model)},
                {"runs", c.statuses.size()},
                {"statuses", statuses},
                {"updates_timed", c.us.size()},
                {"updates_run", c.updates_run},
                {"median_us", c.median()},
                {"mean_us", mean},
                {"p99_us", p99},
                {"max_us", c.us.back()},
                {"updates_per_s", 1e6 / mean},
                {"realtime_margin_p99", p99 * 1e-6 / c.dt},
                {"dt", c.dt}};
    if (std::isfinite(ratio)) row["ratio_quaternion_over_euler_median"] = ratio;
    row["p999_us"] = c.quantile(0.999);
    if (std::isfinite(c.max_evaluations)) {
      row["max_update_evaluations"] = c.max_evaluations;
      row["median_us_per_evaluation"] = c.median_us_per_evaluation();
      row["max_unexplained_us"] = c.max_unexplained_us();
    }
    // The distribution, for plots (scripts/plot_bench.py): quantiles of the timed updates.
    json qp = json::array(), qv = json::array();
    for (double p : {0.0, 0.001, 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95, 0.99, 0.999, 1.0}) {
      qp.push_back(p);
      qv.push_back(c.quantile(p));
    }
    row["quantiles_us"] = {{"p", qp}, {"us", qv}};
    results.push_back(row);
  }
  json models = json::array();
  for (const auto m : b.models) models.push_back(name_of(sim::AttitudeModels::names, m));
  return {{"results", results},
          {"settings",
           {{"repeat", b.repeat},
            {"duration", b.duration},
            {"warmup", b.warmup},
            {"models", models},
            {"interleaved", true},
            {"pinned_cpu", b.pinned_cpu >= 0 ? json(b.pinned_cpu) : json(nullptr)}}},
          {"software", io::software_and_machine()}};
}

}  // namespace hexmpc::batch

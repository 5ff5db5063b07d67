#include "batch/expansion.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "batch/run_id.hpp"
#include "io/errors.hpp"
#include "io/overrides.hpp"

namespace hexmpc::batch {

using io::InputError;
using nlohmann::json;

namespace {

// A counter-based stream: draw j of (seed, axis, sample) is splitmix64 of their mix, so samples
// are independent of how many others are drawn.
class Stream {
 public:
  Stream(std::uint64_t seed, std::size_t axis, std::size_t k)
      : state_(splitmix64(splitmix64(seed ^ 0x5eed5eed5eed5eedull) ^ splitmix64(axis + 1) * 31 ^
                          splitmix64(k + 0x1000000ull))) {}
  double uniform01() {  // in [0, 1)
    state_ = splitmix64(state_);
    return static_cast<double>(state_ >> 11) * 0x1.0p-53;
  }
  double standard_normal() {  // Box-Muller, one of the pair
    const double u1 = 1.0 - uniform01(), u2 = uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::uint64_t state_;
};

std::string cell(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return format_number(v.get<double>());
  return v.dump();
}

// Whether a token of the pointer after position `from` is an array index (digits or "-").
bool has_index(const std::string& pointer, std::size_t from = 0) {
  for (std::size_t at = from; at < pointer.size();) {
    const std::size_t next = std::min(pointer.find('/', at + 1), pointer.size());
    const std::string token = pointer.substr(at + 1, next - at - 1);
    if (token == "-" || (!token.empty() && token.find_first_not_of("0123456789") == std::string::npos))
      return true;
    at = next;
  }
  return false;
}

// An array that the document leaves to its default and the pointer goes into (e.g.
// /cost/state_weights of /cost/state_weights/10 when the file gives no state_weights) is first
// copied from the resolved scenario, so single weights are addressable whatever the base spells out.
// It is the longest part of the pointer that the document lacks and the resolved scenario holds,
// when that is an array: so an index beyond its end is refused as one. Only a pointer with an
// index (digits or "-") below what the document lacks can reach one; for any other the document,
// which may be invalid until every value of the run is set (a detector set before its sensor), is
// not parsed here.
void fill_default_array(json& doc, const std::string& pointer, const ScenarioSource& src) {
  std::string part = pointer.substr(0, pointer.rfind('/'));  // check_pointer: it begins with '/'
  if (part.empty() || io::value_at(doc, part, src.file)) return;
  std::string lacking = part;  // the shortest part the document lacks
  while (lacking.rfind('/') > 0 && !io::value_at(doc, lacking.substr(0, lacking.rfind('/')), src.file))
    lacking = lacking.substr(0, lacking.rfind('/'));
  if (!has_index(pointer, lacking.size())) return;
  const json resolved = io::parse_scenario(doc, src.file, src.base_dir).resolved;
  for (; !part.empty() && !io::value_at(doc, part, src.file); part = part.substr(0, part.rfind('/'))) {
    if (const json* r = io::value_at(resolved, part, src.file)) {
      if (r->is_array()) io::apply_override(doc, part, *r, src.file);
      return;
    }
  }
}

// Sets doc[pointer] = value through io::apply_override (no index beyond an array's end).
void set_value(json& doc, const std::string& pointer, const json& value, const ScenarioSource& src) {
  fill_default_array(doc, pointer, src);
  if (pointer == "/initial_state/quaternion" && doc.contains("initial_state") &&
      doc["initial_state"].is_object()) {
    doc["initial_state"].erase("euler_angles");  // the swept quaternion replaces the file's attitude
  }
  io::apply_override(doc, pointer, value, src.file);
}

// The parameter columns of results.csv: scenario (several scenarios), case (if "cases"), each grid
// axis, and each random axis (one column per number of a vector axis, "name/i").
std::vector<std::string> parameter_columns(const SweepSpec& spec) {
  std::vector<std::string> columns;
  if (spec.scenario_axis) columns.push_back("scenario");
  if (!spec.cases.empty()) columns.push_back("case");
  for (const auto& a : spec.grid) columns.push_back(a.name);
  for (const auto& a : spec.random) {
    if (a.width() == 1)
      columns.push_back(a.name);
    else
      for (int i = 0; i < a.width(); ++i) columns.push_back(a.name + "/" + std::to_string(i));
  }
  return columns;
}

// samples[k][a]: the values of random axis a in sample k.
using Samples = std::vector<std::vector<std::vector<double>>>;

// Random samples, drawn once and shared by every scenario, case and grid point.
Samples draw_samples(const SweepSpec& spec) {
  Samples samples(static_cast<std::size_t>(spec.count));
  for (std::size_t a = 0; a < spec.random.size(); ++a) {
    try {
      for (std::size_t k = 0; k < samples.size(); ++k)
        samples[k].push_back(random_sample(spec.random[a], spec.seed, a, k));
    } catch (const InputError& err) {
      throw InputError(spec.file, "/random/axes/" + std::to_string(a), err.message());
    }
  }
  return samples;
}

// One point of the expansion: a scenario, a case (0: none), a grid point and a random sample.
struct Point {
  const ScenarioSource& src;
  int paper_case;          // 0: none
  std::size_t grid_point;  // index into the grid (the last axis varies fastest)
  std::size_t sample;      // index of the random sample
};

// Sets the values of the grid point (the last axis varies fastest); `where` gets "name=value" of each.
void apply_grid_point(RunSpec& run, std::string& where, const SweepSpec& spec, const Point& pt) {
  std::size_t rest = pt.grid_point;
  std::vector<std::size_t> pick(spec.grid.size());
  for (std::size_t a = spec.grid.size(); a-- > 0;) {  // the last axis varies fastest
    pick[a] = rest % spec.grid[a].values.size();
    rest /= spec.grid[a].values.size();
  }
  for (std::size_t a = 0; a < spec.grid.size(); ++a) {
    const json& v = spec.grid[a].values[pick[a]];
    for (const auto& p : spec.grid[a].pointers) set_value(run.doc, p, v, pt.src);
    run.parameters.push_back(cell(v));
    where += " " + spec.grid[a].name + "=" + v.dump();
  }
}

// Sets the values of random sample k (a number, or an array for a vector axis).
void apply_random_sample(RunSpec& run, const SweepSpec& spec, const Point& pt, const Samples& samples) {
  for (std::size_t a = 0; a < spec.random.size() && spec.count > 0; ++a) {
    const auto& vals = samples[pt.sample][a];
    const bool integer = spec.random[a].distribution == Distribution::integer_uniform;
    const json v = integer            ? json(static_cast<std::int64_t>(vals[0]))
                   : vals.size() == 1 ? json(vals[0])
                                      : json(vals);
    for (const auto& p : spec.random[a].pointers) set_value(run.doc, p, v, pt.src);
    for (double x : vals) run.parameters.push_back(format_number(x));
  }
}

// Writes the point's scenario label, case, "set" values, grid values and random values into
// run.doc and run.parameters, and validates the document; `where` gets the swept values.
void apply_point(RunSpec& run, std::string& where, const SweepSpec& spec, const Point& pt,
                 const Samples& samples) {
  if (spec.scenario_axis) run.parameters.push_back(pt.src.label);
  if (pt.paper_case != 0) {
    run.doc["failure"] = {{"case", pt.paper_case}};
    run.parameters.push_back(std::to_string(pt.paper_case));
  }
  // Pointers with an index last: filling a default array parses the document, which should then
  // hold every other value (a prefix is never indexed where its extension is not, so each pointer
  // keeps its order relative to the ones it overlaps).
  for (const bool indexed : {false, true})
    for (const auto& [ptr, value] : spec.set)
      if (has_index(ptr) == indexed) set_value(run.doc, ptr, value, pt.src);
  apply_grid_point(run, where, spec, pt);
  apply_random_sample(run, spec, pt, samples);
  if (spec.count > 0) where += " sample " + std::to_string(pt.sample);
  run.scenario = io::parse_scenario(run.doc, pt.src.file, pt.src.base_dir);
}

// sensor_seed "per_run": sets /sensors/seed from the run's seed (refused for ideal sensors).
void seed_sensors(RunSpec& run, const std::string& where, const SweepSpec& spec, const ScenarioSource& src) {
  if (run.scenario.simulation.sensors.ideal) {
    throw InputError(spec.file, "/sensor_seed",
                     "\"per_run\" sets /sensors/seed, but run " + std::to_string(run.index) + " (scenario " +
                         src.label + where + ") has ideal sensors (/sensors absent or null)");
  }
  // The seed comes from the id of the run as written; the run's id then names the
  // seeded scenario, so a results.csv of the other setting is never resumed as this one.
  run.doc["sensors"]["seed"] = per_run_sensor_seed(run.seed);
  run.scenario = io::parse_scenario(run.doc, src.file, src.base_dir);
  run.id = hex16(fnv1a64(run.doc.dump()));
}

// Run `index` of the expansion, at point pt: its document, validated, with its id and seed. An
// invalid scenario is named by the run, the scenario, the case and the swept values.
RunSpec build_run(const SweepSpec& spec, const Point& pt, const Samples& samples, std::size_t index) {
  RunSpec run;
  run.index = index;
  run.doc = pt.src.doc;
  std::string where;  // the swept values, for messages
  try {
    apply_point(run, where, spec, pt, samples);
  } catch (const InputError& err) {
    std::string ctx = "run " + std::to_string(run.index) + " (scenario " + pt.src.label;
    if (pt.paper_case) ctx += ", case " + std::to_string(pt.paper_case);
    throw InputError(spec.file, err.path(), err.message() + "; in " + ctx + where + ")");
  }
  run.id = hex16(fnv1a64(run.doc.dump()));
  run.seed = run_seed(spec.seed, run.id);
  if (spec.sensor_seed == SensorSeed::per_run) seed_sensors(run, where, spec, pt.src);
  return run;
}

}  // namespace

double count_runs(const SweepSpec& spec) {
  double n = static_cast<double>(spec.scenarios.size()) *
             static_cast<double>(std::max<std::size_t>(1, spec.cases.size()));
  for (const auto& a : spec.grid) n *= static_cast<double>(a.values.size());
  if (!spec.random.empty()) n *= static_cast<double>(spec.count);
  return n;
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::vector<double> random_sample(const RandomAxis& a, std::uint64_t seed, std::size_t axis_index,
                                  std::size_t k) {
  Stream s(seed, axis_index, k);
  switch (a.distribution) {
    case Distribution::uniform:
      return {a.min + (a.max - a.min) * s.uniform01()};
    case Distribution::log_uniform:
      return {std::exp(std::log(a.min) + (std::log(a.max) - std::log(a.min)) * s.uniform01())};
    case Distribution::normal: {
      for (int tries = 0; tries < 100000; ++tries) {
        const double v = a.mean + a.stddev * s.standard_normal();
        if (!a.bounded || (v >= a.min && v <= a.max)) return {v};
      }
      throw InputError(
          "", "",
          "normal distribution of axis \"" + a.name + "\": no sample inside [min, max] in 100000 draws");
    }
    case Distribution::unit_quaternion: {  // Shoemake's uniform random rotation, scalar first
      const double u1 = s.uniform01(), u2 = s.uniform01(), u3 = s.uniform01();
      const double a1 = std::sqrt(1.0 - u1), a2 = std::sqrt(u1);
      return {a2 * std::cos(2 * kPi * u3), a1 * std::sin(2 * kPi * u2), a1 * std::cos(2 * kPi * u2),
              a2 * std::sin(2 * kPi * u3)};
    }
    case Distribution::integer_uniform:
      return {std::min(a.max, a.min + std::floor((a.max - a.min + 1.0) * s.uniform01()))};
    case Distribution::uniform_ball: {  // direction from normals, radius r u^(1/d)
      std::vector<double> v(static_cast<std::size_t>(a.dimension));
      double n2 = 0;
      while (n2 < 1e-24) {
        n2 = 0;
        for (auto& x : v) {
          x = s.standard_normal();
          n2 += x * x;
        }
      }
      const double r = a.radius * std::pow(s.uniform01(), 1.0 / a.dimension) / std::sqrt(n2);
      for (auto& x : v) x *= r;
      return v;
    }
  }
  return {};
}

std::vector<std::size_t> shard_indices(std::size_t runs, int k, int n) {
  std::vector<std::size_t> out;
  for (std::size_t i = static_cast<std::size_t>(k - 1); i < runs; i += static_cast<std::size_t>(n))
    out.push_back(i);
  return out;
}

Expansion expand(const SweepSpec& spec) {
  Expansion e;
  e.parameter_columns = parameter_columns(spec);
  const Samples samples = draw_samples(spec);

  std::size_t grid_points = 1;
  for (const auto& a : spec.grid) grid_points *= a.values.size();
  const std::vector<int> cases = spec.cases.empty() ? std::vector<int>{0} : spec.cases;
  const std::size_t random_points = spec.count > 0 ? static_cast<std::size_t>(spec.count) : 1;

  std::map<std::string, std::size_t> seen;
  for (const auto& src : spec.scenarios) {
    for (int c : cases) {
      for (std::size_t g = 0; g < grid_points; ++g) {
        for (std::size_t k = 0; k < random_points; ++k) {
          RunSpec run = build_run(spec, {src, c, g, k}, samples, e.runs.size());
          const auto [it, fresh] = seen.emplace(run.id, run.index);
          if (!fresh) {
            throw InputError(spec.file, "",
                             "runs " + std::to_string(it->second) + " and " + std::to_string(run.index) +
                                 " resolve to the same scenario (id " + run.id +
                                 "): a value repeated on an axis?");
          }
          e.runs.push_back(std::move(run));
        }
      }
    }
  }
  return e;
}

}  // namespace hexmpc::batch

#include "batch/sweep_spec.hpp"

#include <cmath>
#include <set>

#include "io/errors.hpp"
#include "io/json_reader.hpp"

namespace hexmpc::batch {

using io::InputError;
using io::ObjectReader;
using nlohmann::json;

namespace {

void check_pointer(const std::string& p, const std::string& file, const std::string& path) {
  if (p.empty() || p[0] != '/')
    throw InputError(file, path, "expected a JSON pointer into the scenario (\"/a/b\"), got \"" + p + "\"");
  try {
    (void)json::json_pointer(p);
  } catch (const json::exception& e) {
    throw InputError(file, path, std::string("invalid JSON pointer: ") + e.what());
  }
}

// "pointer": "/a/b" or ["/a/b", "/a/c"]; "name" defaults to the single pointer.
void read_pointers(ObjectReader& r, std::string& name, std::vector<std::string>& pointers) {
  const json* p = r.get("pointer");
  if (!p) r.fail("pointer", "expected a JSON pointer or a list of them (this axis has none)");
  if (p->is_string()) {
    pointers.push_back(p->get<std::string>());
  } else if (p->is_array() && !p->empty()) {
    for (std::size_t i = 0; i < p->size(); ++i) {
      if (!(*p)[i].is_string())
        r.fail("pointer", "expected a list of JSON pointer strings, element " + std::to_string(i) + " is " +
                              io::describe((*p)[i]));
      pointers.push_back((*p)[i].get<std::string>());
    }
  } else {
    r.fail("pointer", "expected a JSON pointer or a non-empty list of them, got " + io::describe(*p));
  }
  for (std::size_t i = 0; i < pointers.size(); ++i) {
    check_pointer(pointers[i], r.file(),
                  r.child_path("pointer") + (p->is_array() ? "/" + std::to_string(i) : ""));
  }
  name = r.string("name", pointers.size() == 1 ? pointers[0] : "");
  if (name.empty()) r.fail("name", "expected a column name for an axis with several pointers");
}

ScenarioSource read_source(const json& v, const std::string& file, const std::filesystem::path& base_dir,
                           const std::string& path) {
  ScenarioSource s;
  if (v.is_string()) {
    const std::filesystem::path p = base_dir / v.get<std::string>();
    try {
      s.doc = io::read_json_file(p);
    } catch (const InputError& e) {
      throw InputError(file, path, "cannot use scenario \"" + v.get<std::string>() + "\": " + e.what());
    }
    // A scenario is an object; anything else would reach the expansion's doc["failure"] (a
    // json::type_error, not an InputError) when "cases" is given.
    if (!s.doc.is_object()) {
      throw InputError(file, path,
                       "cannot use scenario \"" + v.get<std::string>() + "\": " + p.string() +
                           ": expected a JSON object, got " + io::describe(s.doc));
    }
    s.file = p.string();
    s.base_dir = p.parent_path();
    s.label = p.stem().string();
  } else if (v.is_object()) {
    s.doc = v;
    s.file = file + " at " + path;
    s.base_dir = base_dir;
    s.label = v.contains("name") && v["name"].is_string() ? v["name"].get<std::string>() : path;
  } else {
    throw InputError(file, path,
                     "expected a scenario file name or an inline scenario object, got " + io::describe(v));
  }
  return s;
}

Distribution read_distribution(ObjectReader& r) {
  return r.named("distribution", Distribution::uniform, kDistributionNames);  // (required: checked before)
}

RandomAxis read_random_axis(ObjectReader r) {
  RandomAxis a;
  read_pointers(r, a.name, a.pointers);
  if (!r.has("distribution"))
    r.fail("distribution",
           "expected one of \"uniform\", \"normal\", \"log_uniform\", \"unit_quaternion\", \"uniform_ball\", "
           "\"integer_uniform\"");
  a.distribution = read_distribution(r);
  auto need = [&](const std::string& key) {
    if (!r.has(key))
      r.fail(key, "expected a number (required by the " + to_string(a.distribution) + " distribution)");
    return r.number(key, 0);
  };
  switch (a.distribution) {
    case Distribution::uniform:
    case Distribution::log_uniform:
      a.min = need("min");
      a.max = need("max");
      if (!(a.max > a.min)) r.fail("max", "expected max > min");
      if (a.distribution == Distribution::log_uniform && !(a.min > 0))
        r.fail("min", "expected min > 0 for log_uniform");
      break;
    case Distribution::normal:
      a.mean = need("mean");
      a.stddev = r.positive("stddev", 1.0);
      if (r.has("min") != r.has("max"))
        r.fail(r.has("min") ? "max" : "min", "expected both min and max (truncation bounds) or neither");
      a.bounded = r.has("min");
      if (a.bounded) {
        a.min = r.number("min", 0);
        a.max = r.number("max", 0);
        if (!(a.max > a.min)) r.fail("max", "expected max > min");
      }
      break;
    case Distribution::integer_uniform: {  // an integer in [min, max], e.g. a seed
      const auto whole = [&](const std::string& key) {
        if (!r.has(key)) r.fail(key, "expected an integer (required by the integer_uniform distribution)");
        return static_cast<double>(r.integer(key, 0, 0, 9007199254740991L));
      };
      a.min = whole("min");
      a.max = whole("max");
      if (!(a.max >= a.min)) r.fail("max", "expected max >= min");
      break;
    }
    case Distribution::unit_quaternion:
      break;
    case Distribution::uniform_ball:
      a.radius = r.positive("radius", 1.0);
      a.dimension = static_cast<int>(r.integer("dimension", 3, 1, 64));
      break;
  }
  r.finish();
  return a;
}

// "base" (one scenario) or "scenarios" (a list, each run labelled by its scenario; labels unique).
void read_scenarios(ObjectReader& top, SweepSpec& s, const std::string& file,
                    const std::filesystem::path& base_dir) {
  const json* base = top.get("base");
  const json* list = top.get("scenarios");
  if (base && list) top.fail("scenarios", "give either \"base\" or \"scenarios\", not both");
  if (!base && !list)
    top.fail(
        "base",
        "expected a base scenario (a file name relative to the sweep file, or an object), or \"scenarios\"");
  if (base) s.scenarios.push_back(read_source(*base, file, base_dir, "/base"));
  if (list) {
    if (!list->is_array() || list->empty())
      top.fail("scenarios",
               "expected a non-empty list of scenario files or objects, got " + io::describe(*list));
    s.scenario_axis = true;
    std::set<std::string> labels;
    for (std::size_t i = 0; i < list->size(); ++i) {
      s.scenarios.push_back(read_source((*list)[i], file, base_dir, "/scenarios/" + std::to_string(i)));
      if (!labels.insert(s.scenarios.back().label).second) {
        throw InputError(file, "/scenarios/" + std::to_string(i),
                         "a second scenario labelled \"" + s.scenarios.back().label + "\"");
      }
    }
  }
}

// "cases": distinct failure cases 1..7.
void read_cases(ObjectReader& top, SweepSpec& s, const std::string& file) {
  if (const json* c = top.get("cases")) {
    if (!c->is_array() || c->empty())
      top.fail("cases", "expected a non-empty list of failure cases 1..7, got " + io::describe(*c));
    std::set<int> seen;
    for (std::size_t i = 0; i < c->size(); ++i) {
      const json& v = (*c)[i];
      const std::string p = "/cases/" + std::to_string(i);
      if (!v.is_number_integer() || v.get<long>() < 1 || v.get<long>() > 7)
        throw InputError(file, p, "expected a failure case 1..7, got " + io::describe(v));
      if (!seen.insert(v.get<int>()).second)
        throw InputError(file, p, "case " + v.dump() + " is listed twice");
      s.cases.push_back(v.get<int>());
    }
  }
}

// "set": JSON pointer -> value, applied to every run.
void read_set(ObjectReader& top, SweepSpec& s, const std::string& file) {
  if (const json* set = top.get("set")) {
    if (!set->is_object())
      top.fail("set", "expected an object of JSON pointer: value, got " + io::describe(*set));
    for (const auto& [ptr, value] : set->items()) {
      check_pointer(ptr, file, "/set/" + ptr);
      s.set.emplace_back(ptr, value);
    }
  }
}

// An axis's column name, refused if another axis has it or it is reserved (id, seed, scenario, case).
void claim_column(std::set<std::string>& columns, const std::string& name, const std::string& file,
                  const std::string& path) {
  if (!columns.insert(name).second)
    throw InputError(file, path, "the column name \"" + name + "\" is used twice (or reserved)");
}

// "grid": a list of axes {pointer, values, name}.
void read_grid(ObjectReader& top, SweepSpec& s, const std::string& file, std::set<std::string>& columns) {
  if (const json* g = top.get("grid")) {
    if (!g->is_array())
      top.fail("grid", "expected a list of axes {pointer, values}, got " + io::describe(*g));
    for (std::size_t i = 0; i < g->size(); ++i) {
      const std::string p = "/grid/" + std::to_string(i);
      ObjectReader r((*g)[i], file, p);
      GridAxis a;
      read_pointers(r, a.name, a.pointers);
      const json* v = r.get("values");
      if (!v || !v->is_array() || v->empty())
        r.fail("values",
               "expected a non-empty list of values, got " + (v ? io::describe(*v) : std::string("nothing")));
      a.values.assign(v->begin(), v->end());
      r.finish();
      claim_column(columns, a.name, file, p + "/name");
      s.grid.push_back(std::move(a));
    }
  }
}

// "random": {count, axes}, each axis a distribution over its pointers.
void read_random(ObjectReader& top, SweepSpec& s, const std::string& file, std::set<std::string>& columns) {
  if (const json* rnd = top.get("random")) {
    ObjectReader r(*rnd, file, "/random");
    if (!r.has("count")) r.fail("count", "expected the number of random samples (an integer >= 1)");
    s.count = r.integer("count", 0, 1, 100000000L);
    const json* axes = r.get("axes");
    if (!axes || !axes->is_array() || axes->empty())
      r.fail("axes", "expected a non-empty list of random axes, got " +
                         (axes ? io::describe(*axes) : std::string("nothing")));
    for (std::size_t i = 0; i < axes->size(); ++i) {
      const std::string p = "/random/axes/" + std::to_string(i);
      s.random.push_back(read_random_axis(ObjectReader((*axes)[i], file, p)));
      claim_column(columns, s.random.back().name, file, p + "/name");
    }
    r.finish();
  }
}

}  // namespace

std::string to_string(Distribution d) { return std::string(name_of(kDistributionNames, d)); }

SweepSpec parse_sweep_spec(const json& doc, const std::string& file, const std::filesystem::path& base_dir) {
  SweepSpec s;
  s.file = file;
  ObjectReader top(doc, file, "");
  s.name = top.string("name", std::filesystem::path(file).stem().string());
  s.description = top.string("description", "");
  s.seed = static_cast<std::uint64_t>(top.integer("seed", 0, 0, 9007199254740991L));
  s.sensor_seed = top.choice("sensor_seed", "scenario", {"scenario", "per_run"}) == "per_run"
                      ? SensorSeed::per_run
                      : SensorSeed::scenario;
  read_scenarios(top, s, file, base_dir);
  read_cases(top, s, file);
  read_set(top, s, file);
  std::set<std::string> columns{"id", "seed", "scenario", "case"};
  read_grid(top, s, file, columns);
  read_random(top, s, file, columns);
  top.finish();
  return s;
}

SweepSpec load_sweep_spec(const std::filesystem::path& file) {
  return parse_sweep_spec(io::read_json_file(file), file.string(), file.parent_path());
}

}  // namespace hexmpc::batch

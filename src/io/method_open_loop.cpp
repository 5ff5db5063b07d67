// The open-loop method (io/method_open_loop.hpp): constant thrusts (default: m g shared by the
// working rotors) or a schedule file; no feedback, so a completed run is not judged for recovery.
#include "io/method_open_loop.hpp"

#include <vector>

#include "io/controller_methods.hpp"
#include "io/schedule_csv.hpp"

namespace hexmpc::io {

namespace {

// --- the scenario -------------------------------------------------------------------------------

void read(ObjectReader& r, const ControllerReadContext& context, ControllerSection& section) {
  OpenLoopSection& o = section.open_loop;
  const bool has_thrusts = r.has("thrusts"), has_schedule = r.has("schedule");
  if (has_thrusts && has_schedule) r.fail("schedule", "give either \"thrusts\" or \"schedule\", not both");
  if (has_schedule) {
    r.get("thrusts");
    const std::filesystem::path file = context.base_dir / r.string("schedule", "");
    o.schedule_file = file.string();
    o.schedule = read_thrust_schedule(file);
    if (context.form == ReadForm::resolved) {
      const long rows = static_cast<long>(o.schedule.t.size());
      if (r.integer("schedule_rows", rows, 0, 1L << 53) != rows) {
        r.fail("schedule_rows", "expected " + std::to_string(rows) + " (the rows of the schedule)");
      }
    }
  } else {
    r.get("schedule");
    const double hover = context.airframe.mass * context.airframe.gravity / context.rotors.working_count();
    std::vector<double> defaults(kRotorCount);
    for (int i = 0; i < kRotorCount; ++i)
      defaults[static_cast<std::size_t>(i)] = context.rotors.is_working(i + 1) ? hover : 0.0;
    const auto u = r.numbers("thrusts", kRotorCount, defaults);
    o.thrusts = Thrusts(Eigen::Map<const Thrusts>(u.data()));
  }
}

void write(const ControllerSection& section, nlohmann::json& out) {
  const OpenLoopSection& o = section.open_loop;
  if (o.thrusts) out["thrusts"] = std::vector<double>(o.thrusts->data(), o.thrusts->data() + kRotorCount);
  if (o.schedule_file) {
    out["schedule"] = *o.schedule_file;
    out["schedule_rows"] = o.schedule.t.size();
  }
}

bool owns_key(const std::string& key) { return key == "thrusts" || key == "schedule"; }

void document(std::vector<SettingDoc>& rows) {
  rows.push_back({"/controller/thrusts", "6 numbers", "mg / (working rotors) on each working rotor",
                  "open loop: constant commanded thrusts [N]"});
  rows.push_back({"/controller/schedule", "string", "-",
                  "open loop: a CSV `t,u1,u2,u3,u4,u5,u6` (path relative to the scenario file), held between "
                  "rows, first row at t <= 0"});
}

void check_cost(const ControllerSection&, const CostSection&, const model::RotorFailure&, const std::string&,
                const std::string&) {}  // no cost: nothing flies it

// --- the controller -----------------------------------------------------------------------------

sim::TraceSchema trace_columns(const ControllerSpec&) { return {}; }

double memory_bytes(const ControllerSpec& spec) {
  const auto& schedule = spec.settings.open_loop.schedule;
  return static_cast<double>(sizeof(double) * schedule.t.size() * (1 + kRotorCount));  // its copy of the rows
}

std::string size_figures(const ControllerSpec& spec) {
  return std::to_string(spec.settings.open_loop.schedule.t.size()) + " schedule rows";
}

std::unique_ptr<sim::Controller> make(const ControllerSpec& spec) {
  const OpenLoopSection& o = spec.settings.open_loop;
  if (o.schedule_file) return std::make_unique<sim::ScheduledThrusts>(o.schedule);
  return std::make_unique<sim::ConstantThrusts>(*o.thrusts);
}

ControllerMethod entry() {
  ControllerMethod m;
  m.type = ControllerType::open_loop;
  m.read = &read;
  m.write = &write;
  m.owns_key = &owns_key;
  m.document = &document;
  m.check_cost = &check_cost;
  m.judged = false;
  m.flies_nominal = false;
  m.trace_columns = &trace_columns;
  m.memory_bytes = &memory_bytes;
  m.size_figures = &size_figures;
  m.size_advice = "use a schedule of fewer rows";
  m.make = &make;
  return m;
}

}  // namespace

const ControllerMethod& open_loop_method() {
  static const ControllerMethod method = entry();
  return method;
}

}  // namespace hexmpc::io

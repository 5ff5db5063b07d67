#include "io/run_scenario.hpp"

#include <chrono>

#include "io/atomic_file.hpp"
#include "io/trace_csv.hpp"
#include "sim/actuators.hpp"

namespace hexmpc::io {

using nlohmann::json;

namespace {

std::string row_semantics(const sim::PlantSettings& p) {
  if (p.has_rotor_lag()) {
    return "row k: state at t_k; u1..u6: the rotors' thrusts at t_k (rotor lag), u*_cmd: the command over [t_k, t_k+1)";
  }
  for (double e : p.efficiency) {
    if (e != 1.0) {
      return "row k: state at t_k; u1..u6: the rotors' thrusts (/plant/efficiency times the clipped command) over "
             "[t_k, t_k+1)";
    }
  }
  return "row k: state at t_k; applied thrusts u1..u6 act over [t_k, t_k+1)";
}

/// The trace to a file and to memory at once.
class TeeTrace final : public sim::TraceSink {
 public:
  TeeTrace(sim::TraceSink& a, sim::TraceSink& b) : a_(a), b_(b) {}
  void begin(const std::vector<std::string>& columns) override {
    a_.begin(columns);
    b_.begin(columns);
  }
  void row(const double* values, std::size_t count) override {
    a_.row(values, count);
    b_.row(values, count);
  }

 private:
  sim::TraceSink &a_, &b_;
};

}  // namespace

RunReport run_scenario(const Scenario& s, const RunOptions& opt) {
  RunReport rep;
  const bool write = opt.out_dir.has_value();
  if (write) ensure_directory(*opt.out_dir);
  const bool write_trace = write && opt.write_trace && s.output.trace;
  std::unique_ptr<CsvTrace> trace;
  if (write_trace) {
    rep.trace_file = *opt.out_dir / "trace.csv";
    trace = std::make_unique<CsvTrace>(rep.trace_file, s.output.trace_every);
  }
  TraceBuffer* memory = s.output.trace ? opt.memory_trace : nullptr;
  std::optional<TeeTrace> tee;
  if (trace && memory) tee.emplace(*trace, *memory);
  sim::TraceSink* sink = tee ? static_cast<sim::TraceSink*>(&*tee) : trace ? static_cast<sim::TraceSink*>(trace.get()) : memory;

  const auto eq = failure_equilibrium(s);  // one Appendix B solve for the warnings and Eq. (22)
  rep.warnings = feasibility_warnings(s, eq);
  const ResolvedYawRate yaw = resolve_yaw_rate(s, eq);
  auto controller = make_controller(s, yaw);
  // The true rotors' range: the plant's (the controller's bounds (18) are /airframe's).
  sim::Actuators actuators(s.failure.rotors, s.plant.airframe.u_min, s.plant.airframe.u_max, s.failure.stopped_thrust,
                           s.recovery.t_settle, s.failure.time);
  sim::FlightMetrics::Reference ref;
  ref.position = Vec3(s.cost.state_reference[0], s.cost.state_reference[1], s.cost.state_reference[2]);
  ref.window = s.recovery.window;
  sim::ClosedLoopSettings loop = s.simulation;
  if (has_in_flight_failure(s)) loop.windows = failure_windows(s);

  const auto t0 = std::chrono::steady_clock::now();
  rep.record = sim::run_closed_loop(s.plant, actuators, *controller, s.initial_state.x, loop, ref, sink,
                                    opt.interrupt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  bool recovered = false;
  const json recovery = judge_recovery(s, rep.record, recovered);
  rep.status = verdict(s, rep.record, recovered);
  rep.update_us = update_times(*controller);
  json j = run_summary({s, rep.record, *controller, yaw, rep.status, recovery, wall, rep.warnings, rep.update_us});
  if (memory) memory->finish();
  if (write_trace) trace->commit();
  if (write_trace || memory) {
    j["trace"] = {{"file", write_trace ? json(rep.trace_file.filename().string()) : json(nullptr)},
                  {"rows", write_trace ? trace->rows_written() : memory->rows_kept()},
                  {"every", s.output.trace_every}, {"columns", sim::trace_columns(*controller, s.simulation.sensors, s.plant.disturbance.active())},
                  {"row_semantics", row_semantics(s.plant)}};
  }
  rep.summary = j;
  if (write) {
    rep.summary_file = *opt.out_dir / "summary.json";
    AtomicFile f(rep.summary_file);
    f.stream() << j.dump(2) << '\n';
    f.commit();
  }
  return rep;
}

}  // namespace hexmpc::io

#include "io/run_scenario.hpp"

#include <chrono>

#include "io/atomic_file.hpp"
#include "io/trace_csv.hpp"
#include "sim/actuators.hpp"
#include "sim/trace_schema.hpp"

namespace hexmpc::io {

using nlohmann::json;

namespace {

std::string row_semantics(const sim::PlantSettings& p) {
  if (p.has_rotor_lag()) {
    return "row k: state at t_k; u1..u6: the rotors' thrusts at t_k (rotor lag), u*_cmd: the command over "
           "[t_k, t_k+1)";
  }
  for (double e : p.efficiency) {
    if (e != 1.0) {
      return "row k: state at t_k; u1..u6: the rotors' thrusts (/plant/efficiency times the clipped command) "
             "over "
             "[t_k, t_k+1)";
    }
  }
  return "row k: state at t_k; applied thrusts u1..u6 act over [t_k, t_k+1)";
}

/// The trace to a file and to memory at once.
class TeeTrace final : public sim::TraceSink {
 public:
  TeeTrace(sim::TraceSink& a, sim::TraceSink& b) : a_(a), b_(b) {}
  void begin(const sim::TraceSchema& columns) override {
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

/// Where the trace goes: trace.csv, memory (the Python module), both or neither.
struct TraceOutputs {
  std::unique_ptr<CsvTrace> file;
  TraceBuffer* memory = nullptr;
  std::optional<TeeTrace> tee;
  sim::TraceSink* sink() {
    if (tee) return &*tee;
    if (file) return file.get();
    return memory;
  }
};

TraceOutputs open_trace(const OutputSection& output, const RunOptions& opt, RunReport& rep) {
  TraceOutputs out;
  if (opt.out_dir && opt.write_trace && output.trace) {
    rep.trace_file = *opt.out_dir / "trace.csv";
    out.file = std::make_unique<CsvTrace>(rep.trace_file, output.trace_every);
  }
  out.memory = output.trace ? opt.memory_trace : nullptr;
  if (out.file && out.memory) out.tee.emplace(*out.file, *out.memory);
  return out;
}

/// Stage 5: the trace committed, its block in the summary, the summary written.
void write_outputs(const RunPlan& plan, const sim::Controller& controller, const RunOptions& opt,
                   TraceOutputs& trace, RunReport& rep) {
  if (trace.memory) trace.memory->finish();
  if (trace.file) trace.file->commit();
  if (trace.file || trace.memory) {
    rep.summary["trace"] = {
        {"file", trace.file ? json(rep.trace_file.filename().string()) : json(nullptr)},
        {"rows", trace.file ? trace.file->rows_written() : trace.memory->rows_kept()},
        {"every", plan.output.options.trace_every},
        {"columns", sim::column_names(sim::trace_schema(controller, plan.vehicle.loop.sensors,
                                                        plan.vehicle.plant.disturbance.active()))},
        {"row_semantics", row_semantics(plan.vehicle.plant)}};
  }
  if (opt.out_dir) {
    rep.summary_file = *opt.out_dir / "summary.json";
    AtomicFile f(rep.summary_file);
    f.stream() << rep.summary.dump(2) << '\n';
    f.commit();
  }
}

}  // namespace

RunReport run_scenario(const Scenario& s, const RunOptions& opt) {
  RunReport rep;
  const RunPlan plan = resolve_run(s);  // 1. resolve
  rep.warnings = plan.warnings;
  auto controller = build_controller(plan.controller);  // 2. build
  sim::Actuators actuators = build_actuators(plan.vehicle.actuators);
  if (opt.out_dir) ensure_directory(*opt.out_dir);
  TraceOutputs trace = open_trace(plan.output.options, opt, rep);

  const auto t0 = std::chrono::steady_clock::now();  // 3. fly
  rep.record = sim::run_closed_loop(plan.vehicle.plant, actuators, *controller, plan.vehicle.x0,
                                    plan.vehicle.loop, plan.vehicle.reference, trace.sink(), opt.interrupt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  bool recovered = false;  // 4. judge
  const json recovery = judge_recovery(plan.judge, rep.record, recovered);
  rep.status = verdict(plan.judge, rep.record, recovered);
  const std::vector<sim::ControllerPhase> phases = controller->phases();  // its report, formed once
  rep.update_us = update_times(phases);
  rep.update_work = update_work(phases);
  rep.summary =
      run_summary({plan, rep.record, *controller, rep.status, recovery, wall, phases, rep.update_us});
  write_outputs(plan, *controller, opt, trace, rep);  // 5. write
  return rep;
}

}  // namespace hexmpc::io

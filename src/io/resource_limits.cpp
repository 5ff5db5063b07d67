#include "io/resource_limits.hpp"

#include <cmath>
#include <cstdio>

#include "io/controller_factory.hpp"
#include "io/errors.hpp"

namespace hexmpc::io {

ResourceEstimate estimate_run(const Scenario& s, bool write_trace) {
  ResourceEstimate e;
  // Samples k = 0 .. round(duration / dt), as the closed loop counts them.
  e.samples = std::floor(s.simulation.duration / s.controller.dt + 0.5) + 1.0;
  // The owners say what they will write and allocate: the trace schema of the run's producers and
  // the controllers' methods (io/controller_methods.hpp). The yaw-rate reference changes neither.
  const ControllerPlan plan = plan_controllers(s, ResolvedYawRate{});
  e.trace_columns = static_cast<double>(trace_schema(plan, s.simulation, s.plant).size());
  if (write_trace && s.output.trace) {
    // Every trace_every-th sample, and the final one.
    e.trace_rows = std::ceil(e.samples / s.output.trace_every) + 1.0;
    e.trace_bytes = (e.trace_rows + 1.0) * e.trace_columns * kTraceBytesPerValue;  // + the header
  }
  e.memory_bytes = controller_memory_bytes(plan);
  const ControllerMethod& method = controller_method(plan.primary.type);
  e.memory_figures = method.size_figures(plan.primary);
  e.memory_advice = method.size_advice;
  return e;
}

std::string format_bytes(double bytes) {
  static const char* const kUnits[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) {
    bytes /= 1024.0;
    ++u;
  }
  char buf[64];
  if (u == 0)
    std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
  else
    std::snprintf(buf, sizeof buf, "%.3g %s", bytes, kUnits[u]);
  return buf;
}

std::string check_run(const Scenario& /*the estimate carries what the messages name*/,
                      const ResourceEstimate& e, const ResourceLimits& limits, bool allow_large) {
  char samples[64];
  std::snprintf(samples, sizeof samples, "%.4g", e.samples);
  if (!(e.samples <= kMaxSamples)) {
    return "/simulation/duration / /controller/dt = " + std::string(samples) +
           " control samples: more than a run can count (2^50); shorten the duration or lengthen dt";
  }
  if (allow_large) return "";
  if (e.trace_bytes > static_cast<double>(limits.max_trace_bytes)) {
    char rows[64];
    std::snprintf(rows, sizeof rows, "%.4g", e.trace_rows);
    return "the trace would be about " + format_bytes(e.trace_bytes) + " (" + rows + " rows of " +
           std::to_string(static_cast<long>(e.trace_columns)) + " columns), above the limit of " +
           format_bytes(static_cast<double>(limits.max_trace_bytes)) +
           "; raise /output/trace_every, shorten /simulation/duration, use --no-trace, or pass --allow-large";
  }
  if (e.memory_bytes > static_cast<double>(limits.max_memory_bytes)) {
    const std::string figures = e.memory_figures.empty() ? "" : e.memory_figures + ", ";
    return "the controller would need about " + format_bytes(e.memory_bytes) + " of memory (" + figures +
           samples + " updates), above the limit of " +
           format_bytes(static_cast<double>(limits.max_memory_bytes)) + "; " + e.memory_advice +
           ", shorten /simulation/duration, or pass --allow-large";
  }
  return "";
}

std::string check_sweep(double runs, double trace_bytes, double memory_bytes, const ResourceLimits& limits,
                        bool allow_large) {
  if (allow_large) return "";
  char n[64];
  std::snprintf(n, sizeof n, "%.4g", runs);
  if (runs > static_cast<double>(limits.max_sweep_runs)) {
    return std::string("the sweep has ") + n + " runs, above the limit of " +
           std::to_string(limits.max_sweep_runs) +
           "; fewer grid values or random samples, or pass --allow-large";
  }
  if (trace_bytes > static_cast<double>(limits.max_trace_bytes)) {
    return "the sweep's traces would be about " + format_bytes(trace_bytes) + " (" + n +
           " runs), above the limit of " + format_bytes(static_cast<double>(limits.max_trace_bytes)) +
           "; use --traces none or failed, raise /output/trace_every, or pass --allow-large";
  }
  if (memory_bytes > static_cast<double>(limits.max_memory_bytes)) {
    return "the sweep's parallel runs would need about " + format_bytes(memory_bytes) +
           " of memory at once, above the limit of " +
           format_bytes(static_cast<double>(limits.max_memory_bytes)) +
           "; lower --jobs, /controller/N or /controller/kmax, or pass --allow-large";
  }
  return "";
}

void require_within_limits(const Scenario& s, bool write_trace, bool allow_large) {
  const std::string refused = check_run(s, estimate_run(s, write_trace), {}, allow_large);
  if (!refused.empty()) throw InputError(s.source, "", "refused: " + refused);
}

}  // namespace hexmpc::io

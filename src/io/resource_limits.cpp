#include "io/resource_limits.hpp"

#include "io/errors.hpp"

#include <cmath>
#include <cstdio>

namespace hexmpc::io {

namespace {

constexpr double kDoubleBytes = 8.0;
// Leading trace columns (sim::trace_columns): t, 13 states, roll/pitch/yaw, u1..u6, u1_cmd..u6_cmd.
constexpr double kFixedTraceColumns = 29.0;
// C/GMRES controllers add u1_dummy..u6_dummy, opt_error, update_us.
constexpr double kCgmresTraceColumns = 8.0;
// The horizon's reference parameters (ocp::StageReference) per stage, with room to spare.
constexpr double kStageReferenceBytes = 256.0;

double cgmres_memory(const Scenario& s, double updates, double nw) {
  const solver::SolverSettings& g = s.controller.cgmres.solver;
  const double N = g.N, kmax = g.kmax;
  const double m = 3.0 * nw;   // stage dimension ([u, u', mu] or [u, nu_lo, nu_hi] of the working rotors)
  const double dim = N * m;    // dim U
  double doubles = 0.0;
  doubles += dim * (kmax + 1.0);          // the Krylov basis V of GMRES
  doubles += (kmax + 1.0) * kmax;         // its Hessenberg matrix H
  doubles += 4.0 * kmax + 1.0;            // Givens rotations, g, y
  doubles += 9.0 * dim;                   // U, U_dot, U_trial, U_shifted, F, F_shifted, r0; GMRES w and r0
  doubles += 2.0 * 13.0 * (N + 1.0);      // predicted states and costates on the horizon
  doubles += (6.0 + 13.0 + 7.0) * N;      // per stage: thrusts, state-cost gradient, kinematics
  if (g.preconditioner == solver::Preconditioner::stage_block) {
    doubles += dim * kmax;                // the preconditioned basis Z = M^-1 V of GMRES
    doubles += 9.0 * N * nw;              // the inverse 3x3 rotor blocks of M
  }
  if (g.method == solver::Method::converged || g.safeguard_corrections > 0) {
    const double kc = g.correction_kmax;  // the Newton-GMRES corrections' own GMRES and buffers
    doubles += dim * (kc + 1.0) + (kc + 1.0) * kc + 4.0 * kc + 1.0 + 6.0 * dim;
    if (g.preconditioner == solver::Preconditioner::stage_block) doubles += dim * kc;
  }
  doubles += updates;                     // update_us: one time per update, reserved up front
  return doubles * kDoubleBytes + 2.0 * (N + 1.0) * kStageReferenceBytes;
}

}  // namespace

ResourceEstimate estimate_run(const Scenario& s, bool write_trace) {
  ResourceEstimate e;
  // Samples k = 0 .. round(duration / dt), as the closed loop counts them.
  e.samples = std::floor(s.simulation.duration / s.controller.dt + 0.5) + 1.0;
  const bool cgmres = s.controller.type == ControllerType::cgmres;
  e.trace_columns = kFixedTraceColumns + (cgmres ? kCgmresTraceColumns : 0.0);
  if (cgmres) {
    const solver::SolverSettings& g = s.controller.cgmres.solver;
    if (g.method == solver::Method::converged || g.safeguard_corrections > 0) e.trace_columns += 2.0;
    if (g.prediction_diagnostics) e.trace_columns += 3.0;  // horizon_T, pred_q_norm_max, pred_q_norm_min
  }
  if (!s.simulation.sensors.ideal) e.trace_columns += 13.0;  // x_meas .. q3_meas
  if (s.controller_switch.enabled) e.trace_columns += 1.0;   // controller
  if (write_trace && s.output.trace) {
    // Every trace_every-th sample, and the final one.
    e.trace_rows = std::ceil(e.samples / s.output.trace_every) + 1.0;
    e.trace_bytes = (e.trace_rows + 1.0) * e.trace_columns * kTraceBytesPerValue;  // + the header
  }
  if (cgmres) {
    e.memory_bytes = cgmres_memory(s, e.samples, s.failure.rotors.working_count());
    // Sec. 5: the nominal six-rotor controller as well (both exist for the whole run).
    if (s.nominal_cost) e.memory_bytes += cgmres_memory(s, e.samples, 6.0);
  }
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
  if (u == 0) std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
  else std::snprintf(buf, sizeof buf, "%.3g %s", bytes, kUnits[u]);
  return buf;
}

std::string check_run(const Scenario& s, const ResourceEstimate& e, const ResourceLimits& limits, bool allow_large) {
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
    const auto& g = s.controller.cgmres.solver;
    return "the controller would need about " + format_bytes(e.memory_bytes) + " of memory (N = " + std::to_string(g.N) +
           ", kmax = " + std::to_string(g.kmax) + ", " + samples + " updates), above the limit of " +
           format_bytes(static_cast<double>(limits.max_memory_bytes)) +
           "; lower /controller/N or /controller/kmax, shorten /simulation/duration, or pass --allow-large";
  }
  return "";
}

std::string check_sweep(double runs, double trace_bytes, double memory_bytes, const ResourceLimits& limits,
                        bool allow_large) {
  if (allow_large) return "";
  char n[64];
  std::snprintf(n, sizeof n, "%.4g", runs);
  if (runs > static_cast<double>(limits.max_sweep_runs)) {
    return std::string("the sweep has ") + n + " runs, above the limit of " + std::to_string(limits.max_sweep_runs) +
           "; fewer grid values or random samples, or pass --allow-large";
  }
  if (trace_bytes > static_cast<double>(limits.max_trace_bytes)) {
    return "the sweep's traces would be about " + format_bytes(trace_bytes) + " (" + n + " runs), above the limit of " +
           format_bytes(static_cast<double>(limits.max_trace_bytes)) +
           "; use --traces none or failed, raise /output/trace_every, or pass --allow-large";
  }
  if (memory_bytes > static_cast<double>(limits.max_memory_bytes)) {
    return "the sweep's parallel runs would need about " + format_bytes(memory_bytes) +
           " of memory at once, above the limit of " + format_bytes(static_cast<double>(limits.max_memory_bytes)) +
           "; lower --jobs, /controller/N or /controller/kmax, or pass --allow-large";
  }
  return "";
}

void require_within_limits(const Scenario& s, bool write_trace, bool allow_large) {
  const std::string refused = check_run(s, estimate_run(s, write_trace), {}, allow_large);
  if (!refused.empty()) throw InputError(s.source, "", "refused: " + refused);
}

}  // namespace hexmpc::io

// The plant's cost per control sample (issue 16): one CvodePlant::advance over dt = 1 ms, the
// input changing every sample as in closed loop (so CVODE restarts every sample), from a tumbling
// state with rates of a few rad/s. Variants:
//   BM_PlantSample/ideal             the paper's simulation: the model, instant thrust
//   BM_PlantSample/rotor_lag         a 20 ms first-order thrust lag per rotor (19 states)
//   BM_PlantSample/rotor_lag_rate    the same with a 60 N/s thrust rate limit
//   BM_PlantSample/disturbance       a Gauss-Markov force and torque (drawn each sample)
//   BM_PlantSample/projection        |q| renormalised at every sample boundary
// The counter steps_per_sample is CVODE's internal steps per sample.
//
//   BM_PlantReplay/<variant>/recommended_case1   the same advance, replaying the set-points that
//       the C/GMRES controller gave over the first 20 s of configs/recommended/case1.json (the
//       paper's start, recorded once with the ideal plant), from its initial state: the plant's
//       cost per sample in a real run. Variants ideal, rotor_lag (20 ms), projection.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "io/controller_factory.hpp"
#include "io/scenario.hpp"
#include "sim/closed_loop.hpp"
#include "sim/disturbances.hpp"
#include "sim/plant.hpp"

namespace hexmpc::sim {
namespace {

enum class Variant { ideal, rotor_lag, rotor_lag_rate, disturbance, projection };

void bm_plant_sample(benchmark::State& st, Variant v) {
  const model::Airframe a;
  PlantSettings p = PlantSettings::ideal(a.parameters());
  if (v == Variant::rotor_lag || v == Variant::rotor_lag_rate) p.rotors.time_constant = 0.02;
  if (v == Variant::rotor_lag_rate) p.rotors.rate_limit = 60.0;
  if (v == Variant::disturbance) {
    p.disturbance.force_noise_std = 0.2;
    p.disturbance.torque_noise_std = 0.01;
    p.disturbance.correlation_time = 0.1;
  }
  p.quaternion_projection = v == Variant::projection;
  CvodePlant::State x0 = CvodePlant::State::Zero();
  x0.segment<3>(3) = Vec3(1.0, 0.0, -2.0);
  x0.segment<3>(6) = Vec3(0.5, 2.0, 1.0);
  x0.segment<4>(9) = Vec4(0.697, 0.0, 0.717, 0.0).normalized();
  CvodePlant plant(p, {}, 0.0, x0);
  Disturbances d(p.disturbance, 1e-3);
  long k = 0;
  const long steps0 = plant.steps();
  for (auto _ : st) {
    ++k;
    Thrusts u;
    for (int i = 0; i < kRotorCount; ++i) u[i] = a.hover_thrust_six() + 0.5 * std::sin(0.003 * k * (i + 1));
    d.next();
    plant.advance(k * 1e-3, u, d.force(), d.torque());
    benchmark::DoNotOptimize(plant.state().data());
  }
  st.counters["steps_per_sample"] = static_cast<double>(plant.steps() - steps0) / static_cast<double>(k);
}

BENCHMARK_CAPTURE(bm_plant_sample, ideal, Variant::ideal)
    ->Name("BM_PlantSample/ideal")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bm_plant_sample, rotor_lag, Variant::rotor_lag)
    ->Name("BM_PlantSample/rotor_lag")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bm_plant_sample, rotor_lag_rate, Variant::rotor_lag_rate)
    ->Name("BM_PlantSample/rotor_lag_rate")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bm_plant_sample, disturbance, Variant::disturbance)
    ->Name("BM_PlantSample/disturbance")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bm_plant_sample, projection, Variant::projection)
    ->Name("BM_PlantSample/projection")
    ->Unit(benchmark::kMicrosecond);

// The applied set-points of a closed-loop run, one row per sample.
class SetPointRecorder : public TraceSink {
 public:
  void begin(const TraceSchema&) override {}
  void row(const double* v, std::size_t) override { set_points.push_back(Eigen::Map<const Thrusts>(v + 17)); }
  std::vector<Thrusts> set_points;
};

struct Recording {
  CvodePlant::State x0;
  std::vector<Thrusts> u;
  model::AirframeParameters airframe;
};

const Recording& recommended_case1() {
  static const Recording r = [] {
    const io::Scenario s = io::load_scenario(HEXMPC_BENCH_SOURCE_DIR "/configs/recommended/case1.json");
    auto controller = io::make_controller(s, io::resolve_yaw_rate(s, io::failure_equilibrium(s)));
    Actuators act(s.failure.rotors, s.airframe.u_min, s.airframe.u_max, s.failure.stopped_thrust);
    SetPointRecorder rec;
    run_closed_loop(model::Airframe(s.airframe), act, *controller, s.initial_state.x, s.simulation, {}, &rec);
    return Recording{s.initial_state.x, rec.set_points, s.airframe};
  }();
  return r;
}

void bm_plant_replay(benchmark::State& st, Variant v) {
  const Recording& r = recommended_case1();
  PlantSettings p = PlantSettings::ideal(r.airframe);
  if (v == Variant::rotor_lag) p.rotors.time_constant = 0.02;
  p.quaternion_projection = v == Variant::projection;
  auto plant = std::make_unique<CvodePlant>(p, IntegratorSettings{}, 0.0, r.x0);
  std::size_t k = 0;
  long steps = 0, samples = 0;
  for (auto _ : st) {
    if (k + 1 == r.u.size()) {  // the end of the recording: start again
      st.PauseTiming();
      steps += plant->steps();
      plant = std::make_unique<CvodePlant>(p, IntegratorSettings{}, 0.0, r.x0);
      k = 0;
      st.ResumeTiming();
    }
    plant->advance(static_cast<double>(k + 1) * 1e-3, r.u[k]);
    ++k;
    ++samples;
    benchmark::DoNotOptimize(plant->state().data());
  }
  steps += plant->steps();
  st.counters["steps_per_sample"] = static_cast<double>(steps) / static_cast<double>(samples);
}

BENCHMARK_CAPTURE(bm_plant_replay, ideal, Variant::ideal)
    ->Name("BM_PlantReplay/ideal/recommended_case1")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bm_plant_replay, rotor_lag, Variant::rotor_lag)
    ->Name("BM_PlantReplay/rotor_lag/recommended_case1")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bm_plant_replay, projection, Variant::projection)
    ->Name("BM_PlantReplay/projection/recommended_case1")
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hexmpc::sim

// The solver's memory, as its owners report it: for every solver variant (single and multiple
// shooting; no corrections, the residual safeguard, the converged method; with and without the
// stage_block preconditioner; both attitude models; both bound policies; 4, 5 and 6 working
// rotors), CgmresSolver::required_bytes (from the settings alone) equals allocated_bytes() of a
// built solver, and both equal the heap bytes its construction really asked for.
//
// The real allocations are counted in this executable of its own (CMakeLists.txt), which replaces
// malloc, calloc, realloc and free (forwarding to glibc's __libc_* functions); its global
// operator new and delete go through that malloc (support/new_via_malloc.cpp). Counting malloc is needed:
// Eigen's dense storage calls std::malloc, not operator new; std::vector's goes through operator new. The
// count is of the bytes requested, live at the end of the construction (freed temporaries subtracted), so the
// margin is 0: Eigen and std::vector request exactly size() * sizeof(element) for these buffers.
// glibc's own per-block overhead (an 8-byte header, rounding to 16 bytes, pages for mmapped
// blocks) is the allocator's, not a request, and is not counted by either side. Under
// AddressSanitizer (which owns malloc) the replacement is left out and those checks are skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <new>
#include <optional>
#include <vector>

#include "io/controller_factory.hpp"
#include "io/scenario.hpp"
#include "model/euler_model.hpp"
#include "model/quaternion_model.hpp"
#include "ocp/bound_formulations.hpp"
#include "solver/cgmres_solver.hpp"
#include "support/paper_case1.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define HEXMPC_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HEXMPC_COUNT_MALLOC 0
#endif
#endif
#ifndef HEXMPC_COUNT_MALLOC
#define HEXMPC_COUNT_MALLOC 1
#endif

namespace {

/// The live blocks requested while armed: pointer and size, in a fixed table (no allocation).
struct AllocationCounter {
  static constexpr int kSlots = 4096;
  bool armed = false;
  bool overflow = false;
  std::size_t live_bytes = 0;
  int live_blocks = 0;
  void* pointers[kSlots] = {};
  std::size_t sizes[kSlots] = {};

  void record(void* p, std::size_t n) {
    if (!armed || p == nullptr) return;
    for (int i = 0; i < kSlots; ++i) {
      if (pointers[i] == nullptr) {
        pointers[i] = p;
        sizes[i] = n;
        live_bytes += n;
        ++live_blocks;
        return;
      }
    }
    overflow = true;
  }
  void forget(void* p) {
    if (p == nullptr || live_blocks == 0) return;
    for (int i = 0; i < kSlots; ++i) {
      if (pointers[i] == p) {
        live_bytes -= sizes[i];
        --live_blocks;
        pointers[i] = nullptr;
        return;
      }
    }
  }
  void arm() {
    *this = AllocationCounter{};
    armed = true;
  }
};

AllocationCounter g_counter;

}  // namespace

#if HEXMPC_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t n) noexcept;
void* __libc_calloc(std::size_t count, std::size_t n) noexcept;
void* __libc_realloc(void* p, std::size_t n) noexcept;
void __libc_free(void* p) noexcept;

void* malloc(std::size_t n) noexcept {
  void* p = __libc_malloc(n);
  g_counter.record(p, n);
  return p;
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  void* p = __libc_calloc(count, n);
  g_counter.record(p, count * n);
  return p;
}
void* realloc(void* p, std::size_t n) noexcept {
  g_counter.forget(p);
  void* q = __libc_realloc(p, n);
  g_counter.record(q, n);
  return q;
}
void free(void* p) noexcept {
  g_counter.forget(p);
  __libc_free(p);
}
}  // extern "C"

#endif

namespace hexmpc::solver {
namespace {

// The positive control: the counter sees Eigen's dense storage (std::malloc) and std::vector's
// (operator new), and subtracts what is freed while armed.
TEST(SolverMemoryCounter, SeesEigenAndStdVectorAllocations) {
  if (!HEXMPC_COUNT_MALLOC) GTEST_SKIP() << "malloc is AddressSanitizer's in this build";
  g_counter.arm();
  Eigen::VectorXd eigen_storage(100);
  std::vector<double> vector_storage(50);
  { const Eigen::MatrixXd freed(7, 3); }
  g_counter.armed = false;
  EXPECT_FALSE(g_counter.overflow);
  EXPECT_EQ(g_counter.live_blocks, 2);
  EXPECT_EQ(g_counter.live_bytes, sizeof(double) * (100 + 50));
  eigen_storage[0] = vector_storage[0] = 1.0;
}

template <class Model, class Bounds>
struct Variant {
  using Problem = ocp::Problem<Model, Bounds>;
  using Solver = CgmresSolver<Problem>;
};

template <class T>
class SolverMemory : public ::testing::Test {};

using Variants = ::testing::Types<Variant<model::QuaternionModel, ocp::DummyInputBounds>,
                                  Variant<model::QuaternionModel, ocp::FischerBurmeisterBounds>,
                                  Variant<model::EulerModel, ocp::DummyInputBounds>,
                                  Variant<model::EulerModel, ocp::FischerBurmeisterBounds>>;
TYPED_TEST_SUITE(SolverMemory, Variants);

enum class Corrections { off, safeguard, converged };

SolverSettings settings_of(int N, Shooting shooting, Corrections corrections, Preconditioner preconditioner) {
  SolverSettings s;
  s.N = N;
  s.kmax = 5;
  s.correction_kmax = 12;
  s.shooting = shooting;
  s.preconditioner = preconditioner;
  if (corrections == Corrections::safeguard) s.safeguard_corrections = 3;
  if (corrections == Corrections::converged) s.method = Method::converged;
  return s;
}

TYPED_TEST(SolverMemory, RequiredBytesEqualWhatEveryVariantAllocates) {
  using Problem = typename TypeParam::Problem;
  using Solver = typename TypeParam::Solver;
  using Model = typename Problem::ModelType;
  const model::Airframe airframe;
  int variants = 0;
  // Case 1 (5 working rotors), case 3 (rotors 5 and 6 stopped: 4 working) and no failure (6).
  for (const model::RotorFailure& failure :
       {model::RotorFailure::paper_case(1), model::RotorFailure::stopped({5, 6}), model::RotorFailure()}) {
    const Problem problem{Model(airframe), ocp::ThrustBounds(airframe), failure, test::paper_case1_weights(),
                          test::paper_case1_references(airframe)};
    for (const int N : {1, 10, 50}) {
      for (const Shooting shooting : {Shooting::single, Shooting::multiple}) {
        for (const Corrections corrections :
             {Corrections::off, Corrections::safeguard, Corrections::converged}) {
          for (const Preconditioner pre : {Preconditioner::none, Preconditioner::stage_block}) {
            SolverSettings s = settings_of(N, shooting, corrections, pre);
            const int dimension = N * problem.stage_dimension();
            if (s.correction_kmax > dimension) s.correction_kmax = dimension;
            if (s.kmax > dimension) s.kmax = dimension;
            SCOPED_TRACE(::testing::Message()
                         << "nw " << failure.working_count() << ", N " << N << ", shooting "
                         << static_cast<int>(shooting) << ", corrections " << static_cast<int>(corrections)
                         << ", preconditioner " << static_cast<int>(pre));
            const std::size_t required =
                Solver::required_bytes(s, problem.stage_dimension(), problem.working_count());
            std::optional<Solver> solver;
            g_counter.arm();
            solver.emplace(problem, s);
            g_counter.armed = false;
            EXPECT_EQ(required, solver->allocated_bytes());
            if (HEXMPC_COUNT_MALLOC) {
              ASSERT_FALSE(g_counter.overflow);
              EXPECT_EQ(solver->allocated_bytes(), g_counter.live_bytes)
                  << g_counter.live_blocks << " blocks";
            }
            // The variant is the one asked for, and it works from its buffers alone.
            EXPECT_EQ(solver->corrections_enabled(), corrections != Corrections::off);
            EXPECT_EQ(solver->shooting_states().size(), shooting == Shooting::multiple ? N + 1u : 0u);
            ++variants;
          }
        }
      }
    }
  }
  EXPECT_EQ(variants, 3 * 3 * 2 * 3 * 2);
}

// The sizes grow as the owners say: the corrections' GMRES and buffers, and multiple shooting's
// six more trajectories (four with corrections' trial besides) of N + 1 states.
TYPED_TEST(SolverMemory, TheVariantsDifferByTheirOwnersBuffers) {
  using Solver = typename TypeParam::Solver;
  using State = typename Solver::State;
  const int N = 50, nw = 5, m = 3 * nw, dimension = N * m;
  const SolverSettings plain = settings_of(N, Shooting::single, Corrections::off, Preconditioner::none);
  const SolverSettings multiple = settings_of(N, Shooting::multiple, Corrections::off, Preconditioner::none);
  const SolverSettings corrected =
      settings_of(N, Shooting::single, Corrections::safeguard, Preconditioner::none);
  const SolverSettings multiple_corrected =
      settings_of(N, Shooting::multiple, Corrections::converged, Preconditioner::none);
  const SolverSettings preconditioned =
      settings_of(N, Shooting::single, Corrections::off, Preconditioner::stage_block);
  const std::size_t base = Solver::required_bytes(plain, m, nw);
  const std::size_t points = N + 1, kc = plain.correction_kmax, k = plain.kmax;
  EXPECT_EQ(Solver::required_bytes(multiple, m, nw) - base, 6 * points * sizeof(State));
  EXPECT_EQ(
      Solver::required_bytes(corrected, m, nw) - base,
      sizeof(double) * (4 * dimension + dimension * (kc + 1) + (kc + 1) * kc + 4 * kc + 1 + 2 * dimension));
  EXPECT_EQ(Solver::required_bytes(multiple_corrected, m, nw) - Solver::required_bytes(corrected, m, nw),
            10 * points * sizeof(State));
  EXPECT_EQ(Solver::required_bytes(preconditioned, m, nw) - base,
            sizeof(double) * (dimension * k + 9 * N * nw));
}

}  // namespace
}  // namespace hexmpc::solver

// The whole controller, as the resource limits see it: io::controller_memory_bytes of a plan (the
// method table's figure, from the specification alone) against the bytes io::build_controller
// really allocates and keeps, for every C/GMRES variant of a scenario and for the Sec. 5 switch.
// The estimate leaves out only the controller's small bookkeeping: its name, the trace schema's
// strings and the vector holding them (measured: under 4 KiB), which is the stated margin.
namespace hexmpc::io {
namespace {

constexpr std::size_t kBookkeepingMargin = 4096;

nlohmann::json case1_controller(const char* model, const char* bounds, const char* shooting,
                                const char* method, int safeguard, const char* preconditioner) {
  return {{"failure", {{"case", 1}}},
          {"simulation", {{"duration", 1.0}}},
          {"controller",
           {{"type", "cgmres"},
            {"model", model},
            {"bounds", bounds},
            {"shooting", shooting},
            {"method", method},
            {"safeguard_corrections", safeguard},
            {"preconditioner", preconditioner},
            {"N", 20}}}};
}

std::size_t bytes_built(const ControllerPlan& plan) {
  g_counter.arm();
  std::unique_ptr<sim::Controller> controller = build_controller(plan);
  g_counter.armed = false;
  EXPECT_FALSE(g_counter.overflow);
  return g_counter.live_bytes;
}

TEST(ControllerMemory, TheMethodTableEstimatesWhatBuildingAllocates) {
  if (!HEXMPC_COUNT_MALLOC) GTEST_SKIP() << "malloc is AddressSanitizer's in this build";
  int variants = 0;
  double largest_gap = 0.0;
  for (const char* model : {"quaternion", "euler"}) {
    for (const char* bounds : {"dummy", "fischer_burmeister"}) {
      for (const char* shooting : {"single", "multiple"}) {
        for (const auto& [method, safeguard] :
             {std::pair{"continuation", 0}, {"continuation", 2}, {"converged", 0}}) {
          for (const char* preconditioner : {"none", "stage_block"}) {
            const auto doc = case1_controller(model, bounds, shooting, method, safeguard, preconditioner);
            const Scenario s = parse_scenario(doc, "memory.json", ".");
            const ControllerPlan plan = plan_controllers(s, {});
            const double estimate = controller_memory_bytes(plan);
            const std::size_t built = bytes_built(plan);
            EXPECT_GE(static_cast<double>(built), estimate) << doc.dump();
            EXPECT_LE(static_cast<double>(built), estimate + kBookkeepingMargin) << doc.dump();
            largest_gap = std::max(largest_gap, static_cast<double>(built) - estimate);
            ++variants;
          }
        }
      }
    }
  }
  EXPECT_EQ(variants, 48);
  ::testing::Test::RecordProperty("largest_unestimated_bytes", std::to_string(largest_gap));
}

TEST(ControllerMemory, BothControllersOfASwitchAreCounted) {
  if (!HEXMPC_COUNT_MALLOC) GTEST_SKIP() << "malloc is AddressSanitizer's in this build";
  // Sec. 5 FTO: the six-rotor nominal controller, then the one designed for rotor 6 stopped.
  const Scenario s = load_scenario(std::filesystem::path(HEXMPC_SOURCE_DIR) / "configs/experiment/fto.json");
  const ControllerPlan plan = plan_controllers(s, {});
  ASSERT_TRUE(plan.nominal && plan.switch_time);
  const double estimate = controller_memory_bytes(plan);
  const std::size_t built = bytes_built(plan);
  EXPECT_GE(static_cast<double>(built), estimate);
  EXPECT_LE(static_cast<double>(built), estimate + 2 * kBookkeepingMargin);
  ::testing::Test::RecordProperty("unestimated_bytes", std::to_string(static_cast<double>(built) - estimate));
}

}  // namespace
}  // namespace hexmpc::io

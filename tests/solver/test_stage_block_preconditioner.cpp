// The stage-block preconditioner as N nw closed-form 3x3 rotor blocks must apply exactly the
// inverse of the dense stage Jacobian dF_i/dU_i (Problem::optimality_stage_jacobian) that a dense
// LU factorisation inverts, for both bound formulations, at random stages.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include <Eigen/LU>

#include "ocp/problem.hpp"
#include "solver/stage_block_preconditioner.hpp"
#include "support/random_ocp.hpp"

namespace hexmpc::solver {
namespace {

using model::Airframe;
using model::QuaternionModel;
using model::RotorFailure;

const RotorFailure kFailures[] = {RotorFailure(), RotorFailure::paper_case(1), RotorFailure::paper_case(4),
                                  RotorFailure::paper_case(7)};
constexpr int kStages = 4;

template <class Bounds>
struct Formulation;
template <>
struct Formulation<ocp::DummyInputBounds> {
  static ocp::DummyInputBounds bounds(std::mt19937&) { return {}; }
  static Eigen::VectorXd stage(const ocp::DecisionLayout& l, const ocp::ThrustBounds& b, std::mt19937& rng) {
    return test::random_stage(l, b, rng);
  }
};
template <>
struct Formulation<ocp::FischerBurmeisterBounds> {
  static ocp::FischerBurmeisterBounds bounds(std::mt19937& rng) {
    return ocp::FischerBurmeisterBounds(std::uniform_real_distribution<double>(0.005, 0.5)(rng));
  }
  static Eigen::VectorXd stage(const ocp::DecisionLayout& l, const ocp::ThrustBounds&, std::mt19937& rng) {
    return test::random_fb_stage(l.working_count(), rng);
  }
};

template <class Bounds>
class StageBlockPreconditionerTest : public ::testing::Test {};
using Formulations = ::testing::Types<ocp::DummyInputBounds, ocp::FischerBurmeisterBounds>;
TYPED_TEST_SUITE(StageBlockPreconditionerTest, Formulations);

TYPED_TEST(StageBlockPreconditionerTest, EqualsTheDenseLuSolveOfEveryStageBlock) {
  using Bounds = TypeParam;
  std::mt19937 rng(61);
  const Airframe a;
  double worst = 0.0;
  for (int n = 0; n < 200; ++n) {
    const ocp::Problem<QuaternionModel, Bounds> P(
        QuaternionModel(a), ocp::ThrustBounds(a.u_min(), 12.0), kFailures[n % 4], test::random_weights(rng),
        test::random_references(rng), Formulation<Bounds>::bounds(rng));
    const int m = P.stage_dimension();
    Eigen::VectorXd U(kStages * m), v = Eigen::VectorXd::Random(kStages * m), z(kStages * m);
    for (int i = 0; i < kStages; ++i)
      U.segment(i * m, m) = Formulation<Bounds>::stage(P.layout(), P.thrust_bounds(), rng);
    StageBlockPreconditioner M(kStages, P.working_count());
    M.factor(P, U);
    M.apply_inverse(v, z);
    for (int i = 0; i < kStages; ++i) {
      ocp::StageMatrix J;
      P.optimality_stage_jacobian(U.segment(i * m, m), J);
      const Eigen::VectorXd dense = J.partialPivLu().solve(Eigen::VectorXd(v.segment(i * m, m)));
      const double err = (z.segment(i * m, m) - dense).norm() / dense.norm();
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-12) << "sample " << n << ", stage " << i << ", cond "
                            << J.norm() * J.inverse().norm();
    }
  }
  std::ostringstream os;
  os << std::scientific << worst;
  ::testing::Test::RecordProperty("worst_relative_difference", os.str());
}

TEST(StageBlockPreconditioner, CofactorInverseInvertsAGeneralMatrix) {
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> e(-2.0, 2.0);
  for (int n = 0; n < 100; ++n) {
    Mat3 J;
    for (int k = 0; k < 9; ++k) J(k / 3, k % 3) = e(rng);
    J += 3.0 * Mat3::Identity();  // away from singular
    EXPECT_LT((StageBlockPreconditioner::inverse_3x3(J) * J - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(StageBlockPreconditioner, SingularBlockGivesNonFiniteNotGarbage) {
  // A dummy-formulation rotor block with u' = mu = 0 at the centre of the bounds is singular
  // (the point the paper's linear dummy penalty keeps C/GMRES away from): M^-1 must not be finite,
  // so the solver reports a non-finite update direction instead of using it.
  const Airframe a;
  std::mt19937 rng(63);
  const ocp::Problem<QuaternionModel> P(QuaternionModel{a}, ocp::ThrustBounds{a}, RotorFailure::paper_case(1),
                                        test::random_weights(rng), ocp::References{});
  const int m = P.stage_dimension(), nw = P.working_count();
  Eigen::VectorXd U = Eigen::VectorXd::Zero(m), v = Eigen::VectorXd::Ones(m), z(m);
  U.head(nw).setConstant(P.thrust_bounds().center());
  StageBlockPreconditioner M(1, nw);
  M.factor(P, U);
  M.apply_inverse(v, z);
  EXPECT_FALSE(z.allFinite());
}

}  // namespace
}  // namespace hexmpc::solver

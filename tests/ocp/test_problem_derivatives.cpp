// H_x, H_u, phi_x and dC/du of Problem<Model> against central finite differences of H (11), phi
// and C (19), at many random points; for the quaternion part also along the unit sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/euler_model.hpp"
#include "model/quaternion_model.hpp"
#include "ocp/problem.hpp"
#include "support/finite_difference.hpp"
#include "support/random_ocp.hpp"
#include "support/stage_jacobian_check.hpp"

namespace hexmpc::ocp {
namespace {

using test::random_costate;
using test::random_references;
using test::random_stage;
using test::random_state;
using test::random_weights;

using model::Airframe;
using model::EulerModel;
using model::QuaternionModel;
using model::RotorFailure;

constexpr double kTolerance = 1e-6;
constexpr int kSamples = 200;

/// H of (11) with the full thrust vector (stopped rotors 0): L + lambda^T f + mu^T C.
template <class Model>
double hamiltonian(const Problem<Model>& P, const typename Model::State& x, const typename Model::State& lambda,
                   const Eigen::VectorXd& stage, const StageReference& p) {
  typename Model::State dx;
  P.dynamics(x, stage, dx);
  Eigen::VectorXd c(P.working_count());
  P.constraints(stage, c);
  const int nw = P.working_count();
  return P.stage_cost(x, stage, p) + lambda.dot(dx) + stage.segment(2 * nw, nw).dot(c);
}

template <class Model>
Problem<Model> random_problem(std::mt19937& rng, const RotorFailure& failure) {
  const Airframe a;
  return Problem<Model>(Model(a), ThrustBounds(a.u_min(), 12.0), failure, random_weights(rng), random_references(rng));
}

const RotorFailure kFailures[] = {RotorFailure(), RotorFailure::paper_case(1), RotorFailure::paper_case(4),
                                  RotorFailure::paper_case(7)};

template <class Model>
void check_hamiltonian_derivatives(std::mt19937& rng) {
  using State = typename Model::State;
  for (int n = 0; n < kSamples; ++n) {
    const auto P = random_problem<Model>(rng, kFailures[n % 4]);
    const State x = random_state<Model>(rng);
    const State lambda = random_costate<Model>(rng);
    const Eigen::VectorXd stage = random_stage(P.layout(), P.thrust_bounds(), rng);
    const StageReference p = P.parameter(3.0 * n / kSamples);
    const int nw = P.working_count();

    State hx;
    P.hamiltonian_x(x, lambda, stage, p, hx);
    const State hx_fd = test::central_gradient<Model::nx>([&](const State& y) { return hamiltonian(P, y, lambda, stage, p); }, x);
    EXPECT_LT(test::relative_error(hx, hx_fd), kTolerance) << "H_x, sample " << n;

    Eigen::VectorXd hu(2 * nw);
    P.hamiltonian_u(x, lambda, stage, p, hu);
    const Eigen::VectorXd head = stage.head(2 * nw);
    const Eigen::VectorXd hu_fd = test::central_gradient_n(
        [&](const Eigen::VectorXd& v) {
          Eigen::VectorXd s = stage;
          s.head(2 * nw) = v;
          return hamiltonian(P, x, lambda, s, p);
        },
        head);
    EXPECT_LT(test::relative_error(hu, hu_fd), kTolerance) << "H_u, sample " << n;

    State phi_x;
    P.terminal_cost_x(x, p, phi_x);
    const State phi_x_fd = test::central_gradient<Model::nx>([&](const State& y) { return P.terminal_cost(y, p); }, x);
    EXPECT_LT(test::relative_error(phi_x, phi_x_fd), kTolerance) << "phi_x, sample " << n;
  }
}

TEST(OcpQuaternionProblem, HamiltonianAndTerminalDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(41);
  check_hamiltonian_derivatives<QuaternionModel>(rng);
}

TEST(OcpEulerProblem, HamiltonianAndTerminalDerivativesMatchFiniteDifferences) {
  std::mt19937 rng(42);
  check_hamiltonian_derivatives<EulerModel>(rng);
}

// Perturbations q(eps) = cos(eps) q + sin(eps) v with v a unit tangent at q stay on the unit
// sphere; d/deps at 0 must equal the analytic gradient projected on v.
TEST(OcpQuaternionProblem, QuaternionDerivativesMatchAlongTheUnitSphere) {
  using State = QuaternionModel::State;
  std::mt19937 rng(43);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int n = 0; n < kSamples; ++n) {
    const auto P = random_problem<QuaternionModel>(rng, kFailures[n % 4]);
    const State x = random_state<QuaternionModel>(rng);
    const State lambda = random_costate<QuaternionModel>(rng);
    const Eigen::VectorXd stage = random_stage(P.layout(), P.thrust_bounds(), rng);
    const StageReference p = P.parameter(1.0);
    const Vec4 q = x.segment<4>(9);
    Vec4 v(n01(rng), n01(rng), n01(rng), n01(rng));
    v = (v - v.dot(q) * q).normalized();
    auto on_sphere = [&](double eps) {
      State y = x;
      y.segment<4>(9) = std::cos(eps) * q + std::sin(eps) * v;
      return y;
    };
    const double h = 1e-6;
    State hx, phi_x;
    P.hamiltonian_x(x, lambda, stage, p, hx);
    P.terminal_cost_x(x, p, phi_x);
    const double dH = (hamiltonian(P, on_sphere(h), lambda, stage, p) - hamiltonian(P, on_sphere(-h), lambda, stage, p)) / (2 * h);
    const double dphi = (P.terminal_cost(on_sphere(h), p) - P.terminal_cost(on_sphere(-h), p)) / (2 * h);
    EXPECT_NEAR(hx.segment<4>(9).dot(v), dH, kTolerance * std::max(1.0, std::abs(dH))) << "sample " << n;
    EXPECT_NEAR(phi_x.segment<4>(9).dot(v), dphi, kTolerance * std::max(1.0, std::abs(dphi))) << "sample " << n;
  }
}

TEST(OcpThrustBounds, ConstraintJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(44);
  for (int n = 0; n < kSamples; ++n) {
    const auto P = random_problem<QuaternionModel>(rng, kFailures[n % 4]);
    const int nw = P.working_count();
    const Eigen::VectorXd stage = random_stage(P.layout(), P.thrust_bounds(), rng);
    StageMatrix J;
    P.constraints_u(stage, J);
    ASSERT_EQ(J.rows(), nw);
    ASSERT_EQ(J.cols(), 2 * nw);
    for (int k = 0; k < nw; ++k) {
      const Eigen::VectorXd fd = test::central_gradient_n(
          [&](const Eigen::VectorXd& v) {
            Eigen::VectorXd s = stage, c(nw);
            s.head(2 * nw) = v;
            P.constraints(s, c);
            return c[k];
          },
          Eigen::VectorXd(stage.head(2 * nw)));
      EXPECT_LT(test::relative_error(Eigen::VectorXd(J.row(k).transpose()), fd), kTolerance) << "sample " << n;
    }
  }
}

TEST(OcpQuaternionProblem, StageJacobianMatchesFiniteDifferencesOfTheResidual) {
  using State = QuaternionModel::State;
  std::mt19937 rng(45);
  for (int n = 0; n < 50; ++n) {
    const auto P = random_problem<QuaternionModel>(rng, kFailures[n % 4]);
    const State x = random_state<QuaternionModel>(rng);
    const State lambda = random_costate<QuaternionModel>(rng);
    const Eigen::VectorXd stage = random_stage(P.layout(), P.thrust_bounds(), rng);
    const StageReference p = P.parameter(0.0);
    test::expect_stage_jacobian_matches_finite_differences(P, x, lambda, stage, p, kTolerance, n);
  }
}

}  // namespace
}  // namespace hexmpc::ocp

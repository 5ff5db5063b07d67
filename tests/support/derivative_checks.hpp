#pragma once
// The finite-difference checks of the derivative harness (tests/ocp/test_derivative_harness.cpp),
// written once for any attitude model and bound policy: the model's adjoint products (f_x)^T lambda
// and (f_u)^T lambda, H_x, H_u and phi_x of Problem<Model, Bounds> against central differences of
// f, H (11) and phi (21), the same along the plant's attitude manifold (the unit quaternion sphere),
// the bound functions' Jacobian and the stage Jacobian dF_i/dU_i against differences of F (13).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "model/airframe.hpp"
#include "model/rotors.hpp"
#include "ocp/problem.hpp"
#include "support/finite_difference.hpp"
#include "support/random_ocp.hpp"
#include "support/stage_jacobian_check.hpp"

namespace hexmpc::test {

constexpr double kDerivativeTolerance = 1e-6;

/// The bound terms of H (11) of a policy. By default the stage's third block times the bound
/// functions Problem::constraints gives (documented as those H multiplies by it): mu^T C of (19)
/// for the dummy bounds. A policy whose H has other bound terms specialises this, written out from
/// its formulas rather than from the code under test (as FischerBurmeisterBounds below); without
/// that its H_u check fails, and says so.
template <class Bounds>
struct BoundTermsOfH {
  template <class P>
  static double value(const P& problem, const Eigen::VectorXd& stage) {
    const int nw = problem.working_count();
    Eigen::VectorXd c(nw);
    problem.constraints(stage, c);
    return stage.segment(2 * nw, nw).dot(c);
  }
};

/// nu_lo^T (u_min - u) + nu_hi^T (u - u_max).
template <>
struct BoundTermsOfH<ocp::FischerBurmeisterBounds> {
  template <class P>
  static double value(const P& problem, const Eigen::VectorXd& s) {
    const int nw = problem.working_count();
    const ocp::ThrustBounds& b = problem.thrust_bounds();
    double h = 0.0;
    for (int j = 0; j < nw; ++j) h += s[nw + j] * (b.u_min() - s[j]) + s[2 * nw + j] * (s[j] - b.u_max());
    return h;
  }
};

/// H of (11) with the full thrust vector (stopped rotors 0): L + lambda^T f + the bound terms.
template <class P>
double hamiltonian(const P& problem, const typename P::State& x, const typename P::State& lambda,
                   const Eigen::VectorXd& stage, const ocp::StageReference& p) {
  typename P::State dx;
  problem.dynamics(x, stage, dx);
  return problem.stage_cost(x, stage, p) + lambda.dot(dx) +
         BoundTermsOfH<typename P::BoundsType>::value(problem, stage);
}

/// No rotor stopped, and the paper's cases 1, 4 and 7, in turn.
inline model::RotorFailure sample_failure(int n) {
  const int cases[] = {0, 1, 4, 7};
  const int c = cases[n % 4];
  return c == 0 ? model::RotorFailure() : model::RotorFailure::paper_case(c);
}

/// Random weights and references, thrust bounds [u_min, 12] N, the failure of sample n, and the
/// bound policy built from bound settings that vary with n (fb_smoothing 0.01 ... 0.41).
template <class Model, class Bounds>
ocp::Problem<Model, Bounds> random_problem(std::mt19937& rng, int n) {
  const model::Airframe a;
  ocp::BoundSettings settings;
  settings.fb_smoothing = 0.01 + 0.1 * (n % 5);
  return ocp::Problem<Model, Bounds>(Model(a), ocp::ThrustBounds(a.u_min(), 12.0), sample_failure(n),
                                     random_weights(rng), random_references(rng), Bounds(settings));
}

/// (f_x)^T lambda and (f_u)^T lambda, separate and fused (what Problem calls), against the
/// gradients of lambda^T f(x, u), `trials` random points.
template <class Model>
void expect_adjoint_products_match(const model::ModelSettings& settings, std::mt19937& rng, int trials) {
  using State = typename Model::State;
  const Model m(model::Airframe(), settings);
  for (int trial = 0; trial < trials; ++trial) {
    const State x = random_state<Model>(rng);
    const State lambda = random_costate<Model>(rng);
    const Thrusts u = random_thrusts(rng);
    auto g_x = [&](const State& y) {
      State dx = State::Zero();
      m.f(y, u, dx);
      return lambda.dot(dx);
    };
    auto g_u = [&](const Thrusts& v) {
      State dx = State::Zero();
      m.f(x, v, dx);
      return lambda.dot(dx);
    };
    const State fx_fd = central_gradient<Model::nx>(g_x, x);
    const Thrusts fu_fd = central_gradient<6>(g_u, u);
    State fx = State::Zero(), fx_fused = State::Zero();
    Thrusts fu = Thrusts::Zero(), fu_fused = Thrusts::Zero();
    ASSERT_EQ(m.f_x_transpose(x, u, lambda, fx), model::ModelStatus::ok) << "trial " << trial;
    ASSERT_EQ(m.f_u_transpose(x, u, lambda, fu), model::ModelStatus::ok) << "trial " << trial;
    ASSERT_EQ(ocp::detail::adjoint_products(m, x, u, lambda, fx_fused, fu_fused), model::ModelStatus::ok);
    EXPECT_LT(relative_error(fx, fx_fd), kDerivativeTolerance) << "f_x^T lambda, trial " << trial;
    EXPECT_LT(relative_error(fu, fu_fd), kDerivativeTolerance) << "f_u^T lambda, trial " << trial;
    EXPECT_LT(relative_error(fx_fused, fx_fd), kDerivativeTolerance) << "fused f_x^T lambda, trial " << trial;
    EXPECT_LT(relative_error(fu_fused, fu_fd), kDerivativeTolerance) << "fused f_u^T lambda, trial " << trial;
  }
}

/// H_x (12b), H_u (12d) and phi_x (12c) against central differences of H and phi; and F's first
/// block (13), dH/du for every policy, against the same differences.
template <class Model, class Bounds>
void expect_hamiltonian_derivatives_match(std::mt19937& rng, int samples) {
  using State = typename Model::State;
  for (int n = 0; n < samples; ++n) {
    const auto P = random_problem<Model, Bounds>(rng, n);
    const State x = random_state<Model>(rng);
    const State lambda = random_costate<Model>(rng);
    const int nw = P.working_count();
    const Eigen::VectorXd stage = random_bound_stage(nw, rng);
    const ocp::StageReference p = P.parameter(3.0 * n / samples);

    State hx;
    ASSERT_EQ(P.hamiltonian_x(x, lambda, stage, p, hx), model::ModelStatus::ok) << "sample " << n;
    const State hx_fd =
        central_gradient<Model::nx>([&](const State& y) { return hamiltonian(P, y, lambda, stage, p); }, x);
    EXPECT_LT(relative_error(hx, hx_fd), kDerivativeTolerance) << "H_x, sample " << n;

    Eigen::VectorXd hu(2 * nw);
    ASSERT_EQ(P.hamiltonian_u(x, lambda, stage, p, hu), model::ModelStatus::ok) << "sample " << n;
    const Eigen::VectorXd hu_fd = central_gradient_n(
        [&](const Eigen::VectorXd& v) {
          Eigen::VectorXd s = stage;
          s.head(2 * nw) = v;
          return hamiltonian(P, x, lambda, s, p);
        },
        Eigen::VectorXd(stage.head(2 * nw)));
    EXPECT_LT(relative_error(hu, hu_fd), kDerivativeTolerance) << "H_u, sample " << n;

    Eigen::VectorXd F(3 * nw);
    ASSERT_EQ(P.optimality_stage(x, lambda, stage, p, F), model::ModelStatus::ok) << "sample " << n;
    EXPECT_LT(relative_error(Eigen::VectorXd(F.head(nw)), Eigen::VectorXd(hu_fd.head(nw))),
              kDerivativeTolerance)
        << "F's dH/du block, sample " << n;

    State phi_x;
    P.terminal_cost_x(x, p, phi_x);
    const State phi_x_fd =
        central_gradient<Model::nx>([&](const State& y) { return P.terminal_cost(y, p); }, x);
    EXPECT_LT(relative_error(phi_x, phi_x_fd), kDerivativeTolerance) << "phi_x, sample " << n;
  }
}

/// Along the plant's attitude manifold: q(eps) = cos(eps) q + sin(eps) v, v a unit tangent at q,
/// stays on the unit sphere, and x(eps) = Model::from_plant_state of that plant state (for the
/// quaternion model the plant state itself). d/deps of H and phi at 0 must equal H_x and phi_x
/// times dx/deps (by central differences; for the quaternion model exactly [0, v], so the check is
/// H_x's and phi_x's quaternion part projected on v).
template <class Model, class Bounds>
void expect_derivatives_match_along_the_attitude_manifold(std::mt19937& rng, int samples) {
  using State = typename Model::State;
  std::normal_distribution<double> n01(0.0, 1.0);
  const double h = 1e-6;
  for (int n = 0; n < samples; ++n) {
    const auto P = random_problem<Model, Bounds>(rng, n);
    const PlantState plant = random_state<model::QuaternionModel>(rng);  // any attitude
    const State lambda = random_costate<Model>(rng);
    const Eigen::VectorXd stage = random_bound_stage(P.working_count(), rng);
    const ocp::StageReference p = P.parameter(1.0);
    const Vec4 q = plant.segment<4>(9);
    Vec4 v(n01(rng), n01(rng), n01(rng), n01(rng));
    v = (v - v.dot(q) * q).normalized();
    auto on_sphere = [&](double eps) {
      PlantState y = plant;
      y.segment<4>(9) = std::cos(eps) * q + std::sin(eps) * v;
      return State(Model::from_plant_state(y));
    };
    const State x = on_sphere(0.0), tangent = (on_sphere(h) - on_sphere(-h)) / (2 * h);
    State hx, phi_x;
    ASSERT_EQ(P.hamiltonian_x(x, lambda, stage, p, hx), model::ModelStatus::ok) << "sample " << n;
    P.terminal_cost_x(x, p, phi_x);
    const double dH =
        (hamiltonian(P, on_sphere(h), lambda, stage, p) - hamiltonian(P, on_sphere(-h), lambda, stage, p)) /
        (2 * h);
    const double dphi = (P.terminal_cost(on_sphere(h), p) - P.terminal_cost(on_sphere(-h), p)) / (2 * h);
    EXPECT_NEAR(hx.dot(tangent), dH, kDerivativeTolerance * std::max(1.0, std::abs(dH))) << "sample " << n;
    EXPECT_NEAR(phi_x.dot(tangent), dphi, kDerivativeTolerance * std::max(1.0, std::abs(dphi)))
        << "sample " << n;
  }
}

/// d(constraints)/d[u_w, a_w] (Problem::constraints_u), nw x 2nw, against central differences.
template <class Model, class Bounds>
void expect_constraint_jacobian_matches(std::mt19937& rng, int samples) {
  for (int n = 0; n < samples; ++n) {
    const auto P = random_problem<Model, Bounds>(rng, n);
    const int nw = P.working_count();
    const Eigen::VectorXd stage = random_bound_stage(nw, rng);
    ocp::StageMatrix J;
    P.constraints_u(stage, J);
    ASSERT_EQ(J.rows(), nw);
    ASSERT_EQ(J.cols(), 2 * nw);
    for (int k = 0; k < nw; ++k) {
      const Eigen::VectorXd fd = central_gradient_n(
          [&](const Eigen::VectorXd& v) {
            Eigen::VectorXd s = stage, c(nw);
            s.head(2 * nw) = v;
            P.constraints(s, c);
            return c[k];
          },
          Eigen::VectorXd(stage.head(2 * nw)));
      EXPECT_LT(relative_error(Eigen::VectorXd(J.row(k).transpose()), fd), kDerivativeTolerance)
          << "sample " << n;
    }
  }
}

/// The stage Jacobian (its rotors' 3x3 blocks) against central differences of the stage residual.
template <class Model, class Bounds>
void expect_stage_jacobians_match(std::mt19937& rng, int samples) {
  using State = typename Model::State;
  for (int n = 0; n < samples; ++n) {
    const auto P = random_problem<Model, Bounds>(rng, n);
    const State x = random_state<Model>(rng);
    const State lambda = random_costate<Model>(rng);
    const Eigen::VectorXd stage = random_bound_stage(P.working_count(), rng);
    expect_stage_jacobian_matches_finite_differences(P, x, lambda, stage, P.parameter(0.0),
                                                     kDerivativeTolerance, n);
  }
}

}  // namespace hexmpc::test

#pragma once
// The optimal control problem (9) for one model and one bound formulation: performance index
// (21), Hamiltonian (11) and its derivatives, the thrust constraints (19), all analytic, on the
// working-rotor layout. Fixed sizes or fixed capacity throughout: no heap allocation per
// evaluation. The hot path of C/GMRES uses two functions per grid point: prediction_stage() in
// the forward sweep (12a) and optimality_stage_and_costate() in the backward sweep (12b, 12d, 12e).
#include <array>
#include <type_traits>
#include <utility>

#include "model/errors.hpp"
#include "model/rotors.hpp"
#include "model/types.hpp"
#include "ocp/bound_formulations.hpp"
#include "ocp/cost_weights.hpp"
#include "ocp/decision_layout.hpp"
#include "ocp/euler_state_cost.hpp"
#include "ocp/quaternion_state_cost.hpp"
#include "ocp/state_cost.hpp"
#include "ocp/thrust_bounds.hpp"

namespace hexmpc::ocp {

using model::ModelStatus;

namespace detail {

template <class Model, class = void>
struct has_adjoint_products : std::false_type {};
template <class Model>
struct has_adjoint_products<Model,
                            std::void_t<decltype(std::declval<const Model&>().adjoint_products(
                                std::declval<const typename Model::State&>(), std::declval<const Thrusts&>(),
                                std::declval<const typename Model::State&>(),
                                std::declval<typename Model::State&>(), std::declval<Thrusts&>()))>>
    : std::true_type {};

/// (f_x)^T lambda and (f_u)^T lambda: fused when the model offers it, else two calls.
template <class Model>
ModelStatus adjoint_products(const Model& m, const typename Model::State& x, const Thrusts& u,
                             const typename Model::State& lambda, typename Model::State& fx, Thrusts& fu) {
  if constexpr (has_adjoint_products<Model>::value) {
    return m.adjoint_products(x, u, lambda, fx, fu);
  } else {
    const ModelStatus a = m.f_x_transpose(x, u, lambda, fx);
    const ModelStatus b = m.f_u_transpose(x, u, lambda, fu);
    return a == ModelStatus::ok ? b : a;
  }
}

/// A model's Kinematics (what f and its adjoint products share at a state), or none.
struct NoKinematics {};
template <class Model, class = void>
struct kinematics_of {
  using type = NoKinematics;
};
template <class Model>
struct kinematics_of<Model, std::void_t<typename Model::Kinematics>> {
  using type = typename Model::Kinematics;
};

}  // namespace detail

/// Problem<Model, Bounds>: the model interface (nx, State, f, f_x_transpose, f_u_transpose;
/// optionally the fused adjoint_products, and a Kinematics type with kinematics(x) and overloads
/// of f and adjoint_products taking it, for terms both need at one state) plus the cost policy
/// StateCost<Model> and a bound formulation of ocp/bound_formulations.hpp. The derivatives of the
/// constraint block assume, as (8) is, that f is affine in the thrusts (f_u independent of u); the
/// stage Jacobian uses that.
template <class Model, class Bounds = DummyInputBounds>
class Problem {
 public:
  using ModelType = Model;
  using BoundsType = Bounds;
  static constexpr int nx = Model::nx;
  using State = typename Model::State;
  using Parameter = StageReference;
  using Kinematics = typename detail::kinematics_of<Model>::type;
  static constexpr bool kHasKinematics = !std::is_same_v<Kinematics, detail::NoKinematics>;

  /// What the backward sweep reuses at a grid point from the forward one: the stage's thrusts on
  /// six rotors, the gradient l_x of the state terms of L (21) and the model's kinematics, all at
  /// x_i. They depend on x_i and u_i alone, so the forward sweep forms them, where it waits on
  /// the chain x_i -> x_{i+1}, not the backward sweep, which waits on lambda_{i+1} -> lambda_i.
  struct StageTerms {
    Thrusts u;
    State l_x;
    Kinematics kinematics;
  };

  /// Validates weights and references (ParameterError). Rotors stopped by `failure` leave U.
  Problem(const Model& model, const ThrustBounds& thrust_bounds, const model::RotorFailure& failure,
          const CostWeights& weights, const References& references, const Bounds& bounds = Bounds())
      : model_(model),
        thrust_bounds_(thrust_bounds),
        bounds_(bounds),
        layout_(failure),
        weights_((validate(weights), weights)),
        references_((validate(references), references)),
        stage_state_cost_(weights.state, references),
        terminal_state_cost_(weights.terminal(), references) {
    int j = 0;  // working rotors in the order of DecisionLayout
    for (int r = 0; r < kRotorCount; ++r) {
      if (failure.is_working(r + 1)) rotor_[j++] = {weights.input[r], weights.dummy[r], references.u_ref[r]};
    }
  }

  const Model& model() const { return model_; }
  const ThrustBounds& thrust_bounds() const { return thrust_bounds_; }
  const Bounds& bounds() const { return bounds_; }
  const DecisionLayout& layout() const { return layout_; }
  const CostWeights& weights() const { return weights_; }
  const References& references() const { return references_; }
  int working_count() const { return layout_.working_count(); }
  int stage_dimension() const { return layout_.stage_dimension(); }

  /// p(tau) of (10): the references at time tau (x_ref9 by (22) when enabled).
  Parameter parameter(double tau) const { return references_.at(tau); }

  /// x_dot = f(x, u) (8) with the stage's working thrusts, stopped rotors 0.
  ModelStatus dynamics(const State& x, const ConstStageRef& stage, State& dx) const {
    return model_.f(x, layout_.thrusts(stage), dx);
  }

  /// The thrusts of `stage` on six rotors into terms.u, first of the sweeps' work at a grid point.
  void stage_thrusts(const ConstStageRef& stage, StageTerms& terms) const {
    layout_.expand(stage, layout_.thrust_offset(), terms.u);
  }

  /// The forward sweep's work at one grid point: x_next = x + f(x, u) dtau (12a) with u =
  /// terms.u, and the rest of terms for the backward sweep.
  EIGEN_ALWAYS_INLINE ModelStatus prediction_stage(const State& x, const Parameter& p, double dtau,
                                                   StageTerms& terms, State& x_next) const {
    stage_state_cost_.gradient(x, p, terms.l_x);
    State dx;
    ModelStatus s;
    if constexpr (kHasKinematics) {
      terms.kinematics = Model::kinematics(x);
      s = model_.f(x, terms.u, terms.kinematics, dx);
    } else {
      s = model_.f(x, terms.u, dx);
    }
    // Element by element, the same arithmetic as x + dtau * dx: GCC 12 kept Eigen's kernel for
    // that expression out of line here (8% of a residual evaluation in perf), the loop it inlines.
    for (int k = 0; k < State::RowsAtCompileTime; ++k) x_next[k] = x[k] + dtau * dx[k];
    return s;
  }

  /// L of (21): state terms + sum r_i (u_i - u_ref_i)^2 + the bound terms (-sum r'_i u'_i for
  /// the dummy formulation) over working rotors.
  double stage_cost(const State& x, const ConstStageRef& stage, const Parameter& p) const {
    double cost = stage_state_cost_.value(x, p);
    const int nw = working_count();
    for (int j = 0; j < nw; ++j) {
      const RotorStage s = rotor_stage(stage, j);
      const double e = s.u - rotor_[j].u_ref;
      cost += rotor_[j].r * e * e;
      cost += Bounds::cost(rotor_[j], s);
    }
    return cost;
  }

  /// phi of (21): the state terms with the terminal weights.
  double terminal_cost(const State& x, const Parameter& p) const { return terminal_state_cost_.value(x, p); }

  /// phi_x^T, the terminal costate (12c).
  void terminal_cost_x(const State& x, const Parameter& p, State& out) const {
    terminal_state_cost_.gradient(x, p, out);
  }

  /// The bound functions multiplied in H by the stage's third block, nw entries: C of (19) for
  /// the dummy formulation; u - u_max for fischer_burmeister.
  void constraints(const ConstStageRef& stage, StageRef out) const {
    for (int j = 0; j < working_count(); ++j) {
      out[j] = Bounds::constraint(thrust_bounds_, rotor_stage(stage, j));
    }
  }

  /// d(constraints)/d[u_w, a_w]: nw x 2nw, diagonal in each block.
  void constraints_u(const ConstStageRef& stage, StageMatrix& out) const {
    const int nw = working_count();
    out.setZero(nw, 2 * nw);
    for (int j = 0; j < nw; ++j) {
      const RotorRows gradient = Bounds::constraint_gradient(thrust_bounds_, rotor_stage(stage, j));
      out(j, j) = gradient.r0;
      out(j, nw + j) = gradient.r1;
    }
  }

  /// H_x^T of (11) (12b) = L_x + (f_x)^T lambda; the bounds do not depend on x.
  ModelStatus hamiltonian_x(const State& x, const State& lambda, const ConstStageRef& stage,
                            const Parameter& p, State& out) const {
    Thrusts g;
    return model_derivatives(x, lambda, stage, terms_at(x, stage, p), out, g);
  }

  /// H_u^T of (11) (12d) with respect to [u_w, a_w]: out has 2nw entries. For the dummy bounds
  ///   dH/du_j  = 2 r_j (u_j - u_ref_j) + ((f_u)^T lambda)_j + 2 mu_j (u_j - c),
  ///   dH/du'_j = -r'_j + 2 mu_j u'_j.
  ModelStatus hamiltonian_u(const State& x, const State& lambda, const ConstStageRef& stage,
                            const Parameter& p, StageRef out) const {
    State hx;
    Thrusts g;
    const ModelStatus s = model_derivatives(x, lambda, stage, terms_at(x, stage, p), hx, g);
    const int nw = working_count();
    for (int j = 0; j < nw; ++j) {
      const RotorRows h = Bounds::hamiltonian_u(thrust_bounds_, rotor_[j], g[j], rotor_stage(stage, j));
      out[j] = h.r0;
      out[nw + j] = h.r1;
    }
    return s;
  }

  /// One stage block of F (13) at (x_i, lambda_{i+1}, u_i, mu_i): for the dummy bounds
  /// [H_u^T (2nw); C (nw)], for fischer_burmeister [dH/du; phi(nu_lo, .); phi(nu_hi, .)].
  ModelStatus optimality_stage(const State& x, const State& lambda_next, const ConstStageRef& stage,
                               const Parameter& p, StageRef out) const {
    State hx;
    Thrusts g;
    const ModelStatus s = model_derivatives(x, lambda_next, stage, terms_at(x, stage, p), hx, g);
    write_residual(stage, g, out);
    return s;
  }

  /// The backward sweep's work at one grid point, in one pass over the shared terms: the stage
  /// block of F (13) into `F` (as optimality_stage) and the costate lambda = lambda_next + H_x^T
  /// dtau (12b), given the terms prediction_stage() left at this grid point.
  EIGEN_ALWAYS_INLINE ModelStatus optimality_stage_and_costate(const State& x, const State& lambda_next,
                                                               const ConstStageRef& stage,
                                                               const StageTerms& terms, double dtau,
                                                               StageRef F, State& lambda) const {
    Thrusts g;
    State hx;
    const ModelStatus s = model_derivatives(x, lambda_next, stage, terms, hx, g);
    lambda = lambda_next + dtau * hx;
    write_residual(stage, g, F);
    return s;
  }

  /// d(stage block of F)/d(stage) of working rotor j for fixed x and lambda_next, in the
  /// coordinates (u_j, a_j, b_j) (exact when f is affine in u). The stage block is nw such blocks.
  Mat3 rotor_jacobian(const ConstStageRef& stage, int j) const {
    return bounds_.jacobian(thrust_bounds_, rotor_[j], rotor_stage(stage, j));
  }

  /// The whole stage Jacobian, 3nw x 3nw, assembled from rotor_jacobian().
  void optimality_stage_jacobian(const ConstStageRef& stage, StageMatrix& out) const {
    const int nw = working_count();
    out.setZero(3 * nw, 3 * nw);
    for (int j = 0; j < nw; ++j) {
      const Mat3 J = rotor_jacobian(stage, j);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) out(a * nw + j, b * nw + j) = J(a, b);
      }
    }
  }

  /// Start of the Newton solve (17), rotor by rotor (Bounds::initial_guess).
  StageVector initial_stage_guess() const {
    const int nw = working_count();
    StageVector guess(3 * nw);
    for (int j = 0; j < nw; ++j) {
      const RotorStage s = bounds_.initial_guess(thrust_bounds_, rotor_[j]);
      guess[j] = s.u;
      guess[nw + j] = s.a;
      guess[2 * nw + j] = s.b;
    }
    return guess;
  }

 private:
  /// The stage block of F (13) from the model's part g of H_u, rotor by rotor.
  EIGEN_ALWAYS_INLINE void write_residual(const ConstStageRef& stage, const Thrusts& g, StageRef F) const {
    const int nw = working_count();
    for (int j = 0; j < nw; ++j) {
      const RotorRows r = bounds_.residual(thrust_bounds_, rotor_[j], g[j], rotor_stage(stage, j));
      F[j] = r.r0;
      F[nw + j] = r.r1;
      F[2 * nw + j] = r.r2;
    }
  }

  /// StageTerms formed at (x, stage) on their own, for the per-stage functions outside the sweeps.
  StageTerms terms_at(const State& x, const ConstStageRef& stage, const Parameter& p) const {
    StageTerms terms;
    stage_thrusts(stage, terms);
    stage_state_cost_.gradient(x, p, terms.l_x);
    if constexpr (kHasKinematics) terms.kinematics = Model::kinematics(x);
    return terms;
  }

  RotorStage rotor_stage(const ConstStageRef& stage, int j) const {
    const int nw = working_count();
    return {stage[j], stage[nw + j], stage[2 * nw + j]};
  }

  /// What the model and the cost give at one grid point, without the bound terms:
  /// hx = l_x + (f_x)^T lambda, and g_j = 2 r_j (u_j - u_ref_j) + ((f_u)^T lambda)_j per working rotor.
  EIGEN_ALWAYS_INLINE ModelStatus model_derivatives(const State& x, const State& lambda,
                                                    const ConstStageRef& stage, const StageTerms& terms,
                                                    State& hx, Thrusts& g) const {
    Thrusts fu;
    ModelStatus s;
    if constexpr (kHasKinematics) {
      s = model_.adjoint_products(x, terms.u, terms.kinematics, lambda, hx, fu);
    } else {
      s = detail::adjoint_products(model_, x, terms.u, lambda, hx, fu);
    }
    hx += terms.l_x;
    for (int j = 0; j < working_count(); ++j) {
      g[j] = 2.0 * rotor_[j].r * (stage[j] - rotor_[j].u_ref) + fu[layout_.rotor_index(j)];
    }
    return s;
  }

  Model model_;
  ThrustBounds thrust_bounds_;
  Bounds bounds_;
  DecisionLayout layout_;
  CostWeights weights_;
  References references_;
  StateCost<Model> stage_state_cost_;
  StateCost<Model> terminal_state_cost_;
  std::array<RotorWeights, kRotorCount> rotor_{};  // per working rotor j
};

}  // namespace hexmpc::ocp

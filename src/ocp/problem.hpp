#pragma once
// The optimal control problem (9) for one model: performance index (21), Hamiltonian (11) and
// its derivatives, the thrust constraints (19), all analytic, on the working-rotor layout.
// Fixed sizes or fixed capacity throughout: no heap allocation per evaluation.
#include <algorithm>
#include <cmath>

#include "model/errors.hpp"
#include "model/rotors.hpp"
#include "model/types.hpp"
#include "ocp/cost_weights.hpp"
#include "ocp/decision_layout.hpp"
#include "ocp/euler_state_cost.hpp"
#include "ocp/quaternion_state_cost.hpp"
#include "ocp/state_cost.hpp"
#include "ocp/thrust_bounds.hpp"

namespace hexmpc::ocp {

using model::ModelStatus;

/// Problem<Model>: the model interface (nx, State, f, f_x_transpose, f_u_transpose) plus the cost
/// policy StateCost<Model>. The derivatives of the constraint block assume, as (8) is, that f is
/// affine in the thrusts (f_u independent of u); only the Newton start-up (17) uses that.
template <class Model>
class Problem {
 public:
  using ModelType = Model;
  static constexpr int nx = Model::nx;
  using State = typename Model::State;
  using Parameter = StageReference;

  /// Validates weights and references (ParameterError). Rotors stopped by `failure` leave U.
  Problem(const Model& model, const ThrustBounds& bounds, const model::RotorFailure& failure,
          const CostWeights& weights, const References& references, const BoundSettings& bound_settings = {})
      : model_(model),
        bounds_(bounds),
        bound_settings_(bound_settings),
        layout_(failure),
        weights_((validate(weights), weights)),
        references_((validate(references), references)),
        stage_state_cost_(weights.state, references),
        terminal_state_cost_(weights.terminal(), references) {
    if (fb() && !(std::isfinite(bound_settings.fb_smoothing) && bound_settings.fb_smoothing > 0.0)) {
      throw ParameterError("/fb_smoothing", "fb_smoothing must be positive and finite");
    }
    for (int j = 0; j < layout_.working_count(); ++j) {
      const int r = layout_.rotor_index(j);
      r_[j] = weights.input[r];
      r_dummy_[j] = weights.dummy[r];
      u_ref_[j] = references.u_ref[r];
    }
  }

  const Model& model() const { return model_; }
  const ThrustBounds& thrust_bounds() const { return bounds_; }
  const BoundSettings& bound_settings() const { return bound_settings_; }
  /// True for the Fischer-Burmeister bound formulation (stage [u, nu_lo, nu_hi]).
  bool fb() const { return bound_settings_.formulation == BoundFormulation::fischer_burmeister; }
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

  /// L of (21): state terms + sum r_i (u_i - u_ref_i)^2 - sum r'_i u'_i over working rotors.
  double stage_cost(const State& x, const ConstStageRef& stage, const Parameter& p) const {
    double cost = stage_state_cost_.value(x, p);
    const int nw = working_count();
    for (int j = 0; j < nw; ++j) {
      const double e = stage[j] - u_ref_[j];
      cost += r_[j] * e * e;
      if (!fb()) cost -= r_dummy_[j] * stage[nw + j];  // the dummy penalty of (21)
    }
    return cost;
  }

  /// phi of (21): the state terms with the terminal weights.
  double terminal_cost(const State& x, const Parameter& p) const { return terminal_state_cost_.value(x, p); }

  /// phi_x^T, the terminal costate (12c).
  void terminal_cost_x(const State& x, const Parameter& p, State& out) const {
    terminal_state_cost_.gradient(x, p, out);
  }

  /// C of (19) for the working rotors: out has nw entries. (dummy formulation; with
  /// fischer_burmeister, the bound functions u - u_max <= 0 multiplied by nu_hi in H.)
  void constraints(const ConstStageRef& stage, StageRef out) const {
    const int nw = working_count();
    for (int j = 0; j < nw; ++j) {
      out[j] = fb() ? stage[j] - bounds_.u_max() : bounds_.constraint(stage[j], stage[nw + j]);
    }
  }

  /// dC/d[u_w, u'_w] (19): nw x 2nw, diagonal in each block.
  void constraints_u(const ConstStageRef& stage, StageMatrix& out) const {
    const int nw = working_count();
    out.setZero(nw, 2 * nw);
    for (int j = 0; j < nw; ++j) {
      out(j, j) = bounds_.constraint_u(stage[j]);
      out(j, nw + j) = bounds_.constraint_dummy(stage[nw + j]);
    }
  }

  /// H_x^T of (11) (12b) = L_x + (f_x)^T lambda; C does not depend on x.
  ModelStatus hamiltonian_x(const State& x, const State& lambda, const ConstStageRef& stage, const Parameter& p,
                            State& out) const {
    const ModelStatus s = model_.f_x_transpose(x, layout_.thrusts(stage), lambda, out);
    State l_x;
    stage_state_cost_.gradient(x, p, l_x);
    out += l_x;
    return s;
  }

  /// H_u^T of (11) (12d) with respect to [u_w, u'_w]: out has 2nw entries,
  ///   dH/du_j  = 2 r_j (u_j - u_ref_j) + ((f_u)^T lambda)_j + 2 mu_j (u_j - c),
  ///   dH/du'_j = -r'_j + 2 mu_j u'_j.
  ModelStatus hamiltonian_u(const State& x, const State& lambda, const ConstStageRef& stage, const Parameter& /*p*/,
                            StageRef out) const {
    Thrusts fu;
    const ModelStatus s = model_.f_u_transpose(x, layout_.thrusts(stage), lambda, fu);
    const int nw = working_count();
    if (fb()) {
      // H = L + lambda^T f + nu_lo (u_min - u) + nu_hi (u - u_max): [dH/du, dH/dnu_lo].
      for (int j = 0; j < nw; ++j) {
        const double u = stage[j], nu_lo = stage[nw + j], nu_hi = stage[2 * nw + j];
        out[j] = 2.0 * r_[j] * (u - u_ref_[j]) + fu[layout_.rotor_index(j)] - nu_lo + nu_hi;
        out[nw + j] = bounds_.u_min() - u;
      }
      return s;
    }
    for (int j = 0; j < nw; ++j) {
      const double u = stage[j], ud = stage[nw + j], mu = stage[2 * nw + j];
      out[j] = 2.0 * r_[j] * (u - u_ref_[j]) + fu[layout_.rotor_index(j)] + mu * bounds_.constraint_u(u);
      out[nw + j] = -r_dummy_[j] + mu * bounds_.constraint_dummy(ud);
    }
    return s;
  }

  /// One stage block of F (13): [H_u^T (2nw); C (nw)] at (x_i, lambda_{i+1}, u_i, mu_i).
  ModelStatus optimality_stage(const State& x, const State& lambda_next, const ConstStageRef& stage,
                               const Parameter& p, StageRef out) const {
    const int nw = working_count();
    const ModelStatus s = hamiltonian_u(x, lambda_next, stage, p, out.head(2 * nw));
    if (fb()) {  // [dH/du; phi(nu_lo, u - u_min); phi(nu_hi, u_max - u)]
      const double eps = bound_settings_.fb_smoothing;
      for (int j = 0; j < nw; ++j) {
        const double u = stage[j];
        out[nw + j] = FischerBurmeister::at(stage[nw + j], u - bounds_.u_min(), eps).value;
        out[2 * nw + j] = FischerBurmeister::at(stage[2 * nw + j], bounds_.u_max() - u, eps).value;
      }
      return s;
    }
    constraints(stage, out.segment(2 * nw, nw));
    return s;
  }

  /// d(stage block of F)/d(stage) for fixed x and lambda_next (exact when f is affine in u).
  /// Per rotor the 3x3 block [[2r+2mu, 0, 2(u-c)], [0, 2mu, 2u'], [2(u-c), 2u', 0]].
  void optimality_stage_jacobian(const ConstStageRef& stage, StageMatrix& out) const {
    const int nw = working_count();
    out.setZero(3 * nw, 3 * nw);
    if (fb()) {  // per rotor [[2r, -1, 1], [phi_b, phi_a, 0], [-phi_b, 0, phi_a]]
      const double eps = bound_settings_.fb_smoothing;
      for (int j = 0; j < nw; ++j) {
        const double u = stage[j];
        const int iu = j, il = nw + j, ih = 2 * nw + j;
        const FischerBurmeister lo = FischerBurmeister::at(stage[il], u - bounds_.u_min(), eps);
        const FischerBurmeister hi = FischerBurmeister::at(stage[ih], bounds_.u_max() - u, eps);
        out(iu, iu) = 2.0 * r_[j];
        out(iu, il) = -1.0;
        out(iu, ih) = 1.0;
        out(il, iu) = lo.d_b;
        out(il, il) = lo.d_a;
        out(ih, iu) = -hi.d_b;
        out(ih, ih) = hi.d_a;
      }
      return;
    }
    for (int j = 0; j < nw; ++j) {
      const double u = stage[j], ud = stage[nw + j], mu = stage[2 * nw + j];
      const int iu = j, id = nw + j, im = 2 * nw + j;
      out(iu, iu) = 2.0 * r_[j] + 2.0 * mu;
      out(iu, im) = out(im, iu) = bounds_.constraint_u(u);
      out(id, id) = 2.0 * mu;
      out(id, im) = out(im, id) = bounds_.constraint_dummy(ud);
    }
  }

  /// Start of the Newton solve (17): u_ref moved into the inner 90% of the bounds, u' > 0 on the
  /// circle (19), mu from dH/du' = 0.
  StageVector initial_stage_guess() const {
    const int nw = working_count();
    StageVector g(3 * nw);
    const double c = bounds_.center(), rho = bounds_.radius();
    if (fb()) {  // u_ref in the inner 90%, nu on the central path nu * slack = eps^2
      const double e2 = bound_settings_.fb_smoothing * bound_settings_.fb_smoothing;
      for (int j = 0; j < nw; ++j) {
        g[j] = c + std::clamp(u_ref_[j] - c, -0.9 * rho, 0.9 * rho);
        g[nw + j] = e2 / (g[j] - bounds_.u_min());
        g[2 * nw + j] = e2 / (bounds_.u_max() - g[j]);
      }
      return g;
    }
    for (int j = 0; j < nw; ++j) {
      const double d = std::clamp(u_ref_[j] - c, -0.9 * rho, 0.9 * rho);
      g[j] = c + d;
      g[nw + j] = std::sqrt(rho * rho - d * d);
      g[2 * nw + j] = r_dummy_[j] / (2.0 * g[nw + j]);
    }
    return g;
  }

 private:
  Model model_;
  ThrustBounds bounds_;
  BoundSettings bound_settings_;
  DecisionLayout layout_;
  CostWeights weights_;
  References references_;
  StateCost<Model> stage_state_cost_;
  StateCost<Model> terminal_state_cost_;
  // Input weights and references gathered per working rotor.
  Thrusts r_ = Thrusts::Zero(), r_dummy_ = Thrusts::Zero(), u_ref_ = Thrusts::Zero();
};

}  // namespace hexmpc::ocp

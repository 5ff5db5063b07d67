#pragma once
// The two ways the thrust bounds (18) enter the optimality conditions, as compile-time policies
// of Problem<Model, Bounds>: the hot loop never branches on the formulation.
//
// Both act rotor by rotor. A working rotor j owns three entries of each stage of U (13): its
// thrust u = U[j] and two bound variables a = U[nw + j], b = U[2 nw + j]; and three rows of the
// stage block of F, at the same positions. Given g = dL/du + ((f_u)^T lambda)_j without the bound
// terms (the model's part of H_u), a policy gives those rows, their 3x3 Jacobian with respect to
// (u, a, b) (dg/du = 2 r, since f is affine in u), its bound terms of L, and a start-up guess.
//  - DummyInputBounds: the paper's (19), C = (u - c)^2 + u'^2 - rho^2 = 0 with the linear penalty
//    -r' u'. (a, b) = (u', mu). Every solution has a mirror (u', mu) -> (-u', -mu) on which H_uu < 0.
//  - FischerBurmeisterBounds: multipliers nu_lo, nu_hi >= 0 of u_min - u <= 0 and u - u_max <= 0,
//    with the complementarity written as the smoothed Fischer-Burmeister equations
//      phi(nu_lo, u - u_min) = 0,  phi(nu_hi, u_max - u) = 0,
//      phi(a, b) = a + b - sqrt(a^2 + b^2 + 2 eps^2),
//    whose zero set is exactly {a > 0, b > 0, a b = eps^2}: no mirror branch, smooth everywhere
//    (the interior-point central path with barrier weight eps^2). (a, b) = (nu_lo, nu_hi).
#include <algorithm>
#include <cmath>
#include <string_view>

#include "model/errors.hpp"
#include "model/types.hpp"
#include "ocp/thrust_bounds.hpp"

namespace hexmpc::ocp {

/// Which bound formulation a scenario's /controller/bounds names (the policies' `formulation`;
/// the list of policies and their names: sim/registry.hpp).
enum class BoundFormulation { dummy, fischer_burmeister };

/// The settings any bound policy is built from (each policy uses what it needs).
struct BoundSettings {
  double fb_smoothing = 0.01;  // eps of the smoothed Fischer-Burmeister function
};

/// One working rotor's entries of a stage: thrust u and the bound variables (a, b).
struct RotorStage {
  double u, a, b;
};

/// Three rows of one rotor: of F (13), or of H_u^T (the first two).
struct RotorRows {
  double r0, r1, r2;
};

/// Input weights of one working rotor: r_j and r'_j of (21), u_ref_j.
struct RotorWeights {
  double r, r_dummy, u_ref;
};

class DummyInputBounds {
 public:
  static constexpr BoundFormulation formulation = BoundFormulation::dummy;
  static constexpr std::string_view name = "dummy";
  static constexpr std::string_view stage_layout = "working rotors only: [u, u', mu] per stage";
  /// The unit of the second stage input u' (the trace's u*_dummy columns), as u [N].
  static constexpr std::string_view dummy_unit = "N";

  DummyInputBounds() = default;
  explicit DummyInputBounds(const BoundSettings&) {}

  /// The bound term of L (21): -r' u'.
  static double cost(const RotorWeights& w, const RotorStage& s) { return -w.r_dummy * s.a; }

  /// C of (19), whose multiplier in H (11) is mu.
  static double constraint(const ThrustBounds& tb, const RotorStage& s) { return tb.constraint(s.u, s.a); }
  /// dC/du and dC/du' of (19).
  static RotorRows constraint_gradient(const ThrustBounds& tb, const RotorStage& s) {
    return {tb.constraint_u(s.u), tb.constraint_dummy(s.a), 0.0};
  }

  /// dH/du = g + 2 mu (u - c) and dH/du' = -r' + 2 mu u' (r2 unused).
  static RotorRows hamiltonian_u(const ThrustBounds& tb, const RotorWeights& w, double g,
                                 const RotorStage& s) {
    return {g + s.b * tb.constraint_u(s.u), -w.r_dummy + s.b * tb.constraint_dummy(s.a), 0.0};
  }

  /// The rotor's rows of F (13): [dH/du, dH/du', C].
  static RotorRows residual(const ThrustBounds& tb, const RotorWeights& w, double g, const RotorStage& s) {
    const RotorRows h = hamiltonian_u(tb, w, g, s);
    return {h.r0, h.r1, tb.constraint(s.u, s.a)};
  }

  /// d(residual)/d(u, u', mu): [[2r + 2mu, 0, 2(u - c)], [0, 2mu, 2u'], [2(u - c), 2u', 0]].
  static Mat3 jacobian(const ThrustBounds& tb, const RotorWeights& w, const RotorStage& s) {
    const double cu = tb.constraint_u(s.u), cd = tb.constraint_dummy(s.a);
    Mat3 J;
    J(0, 0) = 2.0 * w.r + 2.0 * s.b, J(0, 1) = 0.0, J(0, 2) = cu;
    J(1, 0) = 0.0, J(1, 1) = 2.0 * s.b, J(1, 2) = cd;
    J(2, 0) = cu, J(2, 1) = cd, J(2, 2) = 0.0;
    return J;
  }

  /// Start of the Newton solve (17): u_ref moved into the inner 90% of the bounds, u' > 0 on the
  /// circle (19), mu from dH/du' = 0.
  static RotorStage initial_guess(const ThrustBounds& tb, const RotorWeights& w) {
    const double c = tb.center(), rho = tb.radius();
    const double d = std::clamp(w.u_ref - c, -0.9 * rho, 0.9 * rho);
    const double ud = std::sqrt(rho * rho - d * d);
    return {c + d, ud, w.r_dummy / (2.0 * ud)};
  }
};

class FischerBurmeisterBounds {
 public:
  static constexpr BoundFormulation formulation = BoundFormulation::fischer_burmeister;
  static constexpr std::string_view name = "fischer_burmeister";
  static constexpr std::string_view stage_layout =
      "working rotors only: [u, nu_lo, nu_hi] per stage (Fischer-Burmeister bounds)";
  /// The unit of nu_lo (the trace's u*_dummy columns): a multiplier of u_min - u <= 0, cost per N.
  static constexpr std::string_view dummy_unit = "1/N";

  explicit FischerBurmeisterBounds(const BoundSettings& s) : FischerBurmeisterBounds(s.fb_smoothing) {}
  /// eps of phi [sqrt(N * cost unit)]. Throws ParameterError ("/fb_smoothing") unless positive
  /// and finite.
  explicit FischerBurmeisterBounds(double smoothing = BoundSettings{}.fb_smoothing) : eps_(smoothing) {
    if (!(std::isfinite(smoothing) && smoothing > 0.0)) {
      throw ParameterError("/fb_smoothing", "fb_smoothing must be positive and finite");
    }
  }
  double smoothing() const { return eps_; }

  /// No bound term in L.
  static double cost(const RotorWeights&, const RotorStage&) { return 0.0; }

  /// The upper bound function u - u_max <= 0, multiplied by nu_hi in H; and its gradient.
  static double constraint(const ThrustBounds& tb, const RotorStage& s) { return s.u - tb.u_max(); }
  static RotorRows constraint_gradient(const ThrustBounds&, const RotorStage&) { return {1.0, 0.0, 0.0}; }

  /// H = L + lambda^T f + nu_lo (u_min - u) + nu_hi (u - u_max): dH/du = g - nu_lo + nu_hi and
  /// dH/dnu_lo = u_min - u (r2 unused).
  static RotorRows hamiltonian_u(const ThrustBounds& tb, const RotorWeights&, double g, const RotorStage& s) {
    return {g - s.a + s.b, tb.u_min() - s.u, 0.0};
  }

  /// The rotor's rows of F: [dH/du, phi(nu_lo, u - u_min), phi(nu_hi, u_max - u)].
  RotorRows residual(const ThrustBounds& tb, const RotorWeights&, double g, const RotorStage& s) const {
    return {g - s.a + s.b, FischerBurmeister::at(s.a, s.u - tb.u_min(), eps_).value,
            FischerBurmeister::at(s.b, tb.u_max() - s.u, eps_).value};
  }

  /// d(residual)/d(u, nu_lo, nu_hi): [[2r, -1, 1], [phi_b, phi_a, 0], [-phi_b, 0, phi_a]].
  Mat3 jacobian(const ThrustBounds& tb, const RotorWeights& w, const RotorStage& s) const {
    const FischerBurmeister lo = FischerBurmeister::at(s.a, s.u - tb.u_min(), eps_);
    const FischerBurmeister hi = FischerBurmeister::at(s.b, tb.u_max() - s.u, eps_);
    Mat3 J;
    J(0, 0) = 2.0 * w.r, J(0, 1) = -1.0, J(0, 2) = 1.0;
    J(1, 0) = lo.d_b, J(1, 1) = lo.d_a, J(1, 2) = 0.0;
    J(2, 0) = -hi.d_b, J(2, 1) = 0.0, J(2, 2) = hi.d_a;
    return J;
  }

  /// u_ref in the inner 90% of the bounds, nu on the central path nu * slack = eps^2.
  RotorStage initial_guess(const ThrustBounds& tb, const RotorWeights& w) const {
    const double c = tb.center(), rho = tb.radius(), e2 = eps_ * eps_;
    const double u = c + std::clamp(w.u_ref - c, -0.9 * rho, 0.9 * rho);
    return {u, e2 / (u - tb.u_min()), e2 / (tb.u_max() - u)};
  }

 private:
  double eps_;
};

}  // namespace hexmpc::ocp

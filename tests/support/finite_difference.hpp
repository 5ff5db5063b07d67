#pragma once
// Central finite differences for checking analytic derivatives. For a function g(x) with scalar
// value, returns dg/dx. Used with g(x) = lambda^T f(x, u) to check (df/dx)^T lambda, and so on.
#include <Eigen/Dense>

namespace hexmpc::test {

template <int N, class G>
Eigen::Matrix<double, N, 1> central_gradient(const G& g, const Eigen::Matrix<double, N, 1>& x,
                                             double h = 1e-6) {
  Eigen::Matrix<double, N, 1> grad;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    grad[i] = (g(xp) - g(xm)) / (2 * h);
  }
  return grad;
}

/// Largest |a_i - b_i| / max(1, |b_i|): a relative error that stays meaningful near zero.
template <class A, class B>
double relative_error(const A& a, const B& b) {
  return ((a - b).array().abs() / b.array().abs().max(1.0)).maxCoeff();
}

}  // namespace hexmpc::test

namespace hexmpc::test {

/// central_gradient for a runtime-sized argument.
template <class G>
Eigen::VectorXd central_gradient_n(const G& g, const Eigen::VectorXd& x, double h = 1e-6) {
  Eigen::VectorXd grad(x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    grad[i] = (g(xp) - g(xm)) / (2 * h);
  }
  return grad;
}

}  // namespace hexmpc::test

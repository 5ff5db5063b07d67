#pragma once
// The two adjoint products of a model, (df/dx)^T lambda and (df/du)^T lambda, for a model that
// computes both in one pass (adjoint_products): a base that gives the single products from it.
#include "model/types.hpp"

namespace hexmpc::model {

/// CRTP base: Model::adjoint_products(x, u, lambda, fx, fu) -> f_x_transpose and f_u_transpose.
template <class Model, int nx>
class SeparateAdjointProducts {
 public:
  using StateVector = Eigen::Matrix<double, nx, 1>;

  /// out = (df/dx)^T lambda.
  ModelStatus f_x_transpose(const StateVector& x, const Thrusts& u, const StateVector& lambda,
                            StateVector& out) const {
    Thrusts fu;
    return static_cast<const Model&>(*this).adjoint_products(x, u, lambda, out, fu);
  }

  /// out = (df/du)^T lambda.
  ModelStatus f_u_transpose(const StateVector& x, const Thrusts& u, const StateVector& lambda, Thrusts& out) const {
    StateVector fx;
    return static_cast<const Model&>(*this).adjoint_products(x, u, lambda, fx, out);
  }
};

}  // namespace hexmpc::model

#pragma once
// One local solve of the equilibrium program (B.15)-(B.18): NLopt SLSQP on the epigraph form from
// one start, then a Newton projection onto (B.16)-(B.17). Private to src/equilibrium/.
#include <Eigen/Dense>
#include <limits>

#include "equilibrium/dynamic_equilibrium.hpp"

namespace hexmpc::equilibrium::detail {

// Data of the NLopt callbacks. Variables x = [phi, theta, psi_dot, u_w..., s] in the spinning
// problem, x = [u_w..., s] in the level static hover (phi = theta = psi_dot = 0).
struct EquilibriumProblem {
  const EquilibriumConstraints* c = nullptr;
  bool level_static = false;
  double u_mean = 0;
  int n = 0;  // working rotors

  int offset() const { return level_static ? 0 : 3; }
  int size() const { return offset() + n + 1; }
  Eigen::VectorXd z_of(const double* x) const {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(3 + n);
    for (int i = 0; i < offset() + n; ++i) z[3 - offset() + i] = x[i];
    return z;
  }
};

// The box of the variables: attitude angles, yaw rate and the working rotors' thrusts.
struct ThrustBox {
  Eigen::VectorXd lower, upper;  // over z = [phi, theta, psi_dot, u_w...]
};

struct LocalResult {
  Eigen::VectorXd z;
  double j_de = std::numeric_limits<double>::infinity();
  double max_residual = std::numeric_limits<double>::infinity();
  bool converged = false;
};

double j_de_of(const Eigen::VectorXd& z, double u_mean);  // (B.18)

LocalResult solve_from(const EquilibriumProblem& p, const ThrustBox& b, const Settings& s,
                       const Eigen::VectorXd& z0);

}  // namespace hexmpc::equilibrium::detail

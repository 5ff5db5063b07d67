#pragma once
// Dynamic equilibrium of Appendix B: constant roll, pitch, yaw rate, altitude and thrusts, from which
// the yaw-rate reference w3bar of Eq. (22) is taken. Solved as a nonlinear program (B.15)-(B.18)
// with NLopt's SLSQP on the epigraph form, from many deterministic starting points.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/airframe.hpp"
#include "model/rotors.hpp"
#include "model/types.hpp"

namespace hexmpc::equilibrium {

/// Which yaw drag the torque balance (B.16) uses.
enum class DragForm {
  yaw_rate_w3,    // tau_r = [0 0 -gamma w3]: the same system as Eq. (8) (D w), the default
  euler_psi_dot,  // tau_r = [0 0 -gamma psi_dot]: the form printed under (B.16)
};

enum class Status {
  found,                         // a spinning dynamic equilibrium (psi_dot != 0) inside the bounds
  no_equilibrium_within_bounds,  // no start reached a point satisfying (B.16)-(B.17) inside the bounds
  static_hover_exists,           // a level hover with zero body rates exists (psi_dot = 0 solves B.16-B.17)
};

const char* to_string(Status s);
const char* to_string(DragForm d);

struct Settings {
  DragForm drag = DragForm::yaw_rate_w3;
  int starts = 64;                   // deterministic seeded starting points of the multi-start search
  unsigned seed = 20210521u;         // seed of the start generator (std::mt19937)
  double max_psi_dot = 300.0;        // |psi_dot| bound of the search [rad/s]
  /// Each start searches one sign of psi_dot with min_psi_dot <= |psi_dot|; minima on that bound are
  /// dropped. This keeps out psi_dot = 0 with a tilt, which satisfies (B.16)-(B.17) wherever T u = 0
  /// has a solution but is no hover: the tilted thrust does not rotate and the vehicle drifts off.
  double min_psi_dot = 0.05;         // [rad/s]
  double start_psi_dot_min = 0.5;    // starting |psi_dot| is log-uniform in [min, max] [rad/s]
  double start_psi_dot_max = 100.0;
  double residual_tolerance = 1e-9;  // max |residual| of (B.16) [N m] and (B.17) [N] to accept a point
  double xtol_rel = 1e-10;           // SLSQP stopping criteria
  double ftol_abs = 1e-12;
  int max_evaluations = 3000;        // per start
  double distinct_tolerance = 1e-5;  // local minima closer than this (in phi, theta [rad], psi_dot
                                     // [rad/s] and J_de [N]) count as one
  /// When a level static hover exists the spinning search is skipped unless this is set; with it
  /// set the best spinning equilibrium is reported (status found) next to the static hover.
  bool search_spinning_when_static = false;
};

/// One distinct local minimum of the multi-start search.
struct LocalMinimum {
  double phi = 0, theta = 0, psi_dot = 0, w3bar = 0, j_de = 0;
  int hits = 0;  // how many starts ended here
};

struct Result {
  Status status = Status::no_equilibrium_within_bounds;
  double phi = 0, theta = 0, psi_dot = 0;  // roll, pitch [rad], yaw rate [rad/s]
  Vec3 body_rates = Vec3::Zero();          // w_de of (B.15) [rad/s]
  double w3bar = 0;                        // body-z rate w_de3, the reference of Eq. (22) [rad/s]
  double tilt = 0;                         // angle of body z from the vertical, acos(cos phi cos theta)
  Thrusts thrusts = Thrusts::Zero();       // u_de, stopped rotors exactly 0 [N]
  double j_de = 0;                         // (B.18) over the working rotors [N]
  double u_mean = 0;                       // (u_min + u_max) / 2 of (B.18) [N]
  Vec3 residual_b16 = Vec3::Zero();        // T u - w x I w + tau_r [N m]
  double residual_b17 = 0;                 // sum(u) cos phi cos theta - m g [N]
  int starts_run = 0;
  int starts_converged = 0;                // starts that reached a feasible local minimum
  std::vector<LocalMinimum> local_minima;  // distinct minima, best J_de first
  bool static_hover_feasible = false;      // a level hover with T u = 0, sum u = m g inside the bounds
  Thrusts static_hover_thrusts = Thrusts::Zero();  // its thrusts minimising (B.18)
  double static_hover_j_de = 0;
  std::string message;
};

/// w_de of (B.15): body rates of constant roll and pitch with yaw rate psi_dot.
Vec3 body_rates(double phi, double theta, double psi_dot);

/// The equality constraints (B.16)-(B.17) in the unknowns z = [phi, theta, psi_dot, u_w...], u_w the
/// thrusts of the working rotors in increasing rotor order. Public so tests can check derivatives.
class EquilibriumConstraints {
 public:
  EquilibriumConstraints(const model::Airframe& airframe, const model::RotorFailure& failure,
                         DragForm drag);
  int unknowns() const { return 3 + static_cast<int>(working_.size()); }
  const std::vector<int>& working_rotors() const { return working_; }
  /// c(z) = [T u - w x I w + tau_r (B.16), sum(u) cos phi cos theta - m g (B.17)].
  Eigen::Vector4d residual(const Eigen::VectorXd& z) const;
  /// dc/dz, 4 x unknowns(), analytic.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& z) const;
  /// All six thrusts of z (stopped rotors 0).
  Thrusts thrusts(const Eigen::VectorXd& z) const;

 private:
  std::vector<int> working_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> T_w_;  // columns of T (Eq. 3) of the working rotors
  Mat3 inertia_;
  double gamma_, weight_;
  DragForm drag_;
};

/// Solves Appendix B: minimise J_de (B.18) subject to (B.16)-(B.17) and u_min <= u_i <= u_max over
/// the working rotors. Throws ParameterError for invalid settings.
Result solve_dynamic_equilibrium(const model::Airframe& airframe, const model::RotorFailure& failure,
                                 const Settings& settings = {});

}  // namespace hexmpc::equilibrium

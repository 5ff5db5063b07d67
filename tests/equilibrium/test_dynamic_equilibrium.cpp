#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include "equilibrium/dynamic_equilibrium.hpp"
#include "model/attitude.hpp"
#include "model/errors.hpp"
#include "model/quaternion_model.hpp"
#include "support/finite_difference.hpp"

namespace hexmpc::equilibrium {
namespace {

model::Airframe airframe_with(double u_max, double u_min = 0.1046) {
  model::AirframeParameters p;
  p.u_max = u_max;
  p.u_min = u_min;
  return model::Airframe(p);
}

Settings with_drag(DragForm d) {
  Settings s;
  s.drag = d;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Derivatives

TEST(EquilibriumConstraints, JacobianMatchesCentralDifferences) {
  const model::Airframe a = airframe_with(12.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), rate(-60.0, 60.0), thrust(0.1, 12.0);
  for (int c : {1, 3, 4, 5, 6, 7}) {
    for (DragForm d : {DragForm::yaw_rate_w3, DragForm::euler_psi_dot}) {
      const EquilibriumConstraints con(a, model::RotorFailure::paper_case(c), d);
      for (int trial = 0; trial < 20; ++trial) {
        Eigen::VectorXd z(con.unknowns());
        z[0] = angle(rng);
        z[1] = angle(rng);
        z[2] = rate(rng);
        for (int i = 3; i < z.size(); ++i) z[i] = thrust(rng);
        const Eigen::MatrixXd J = con.jacobian(z);
        ASSERT_EQ(J.rows(), 4);
        ASSERT_EQ(J.cols(), z.size());
        Eigen::MatrixXd Jfd(4, z.size());
        const double h = 1e-6;
        for (int j = 0; j < z.size(); ++j) {
          Eigen::VectorXd zp = z, zm = z;
          zp[j] += h;
          zm[j] -= h;
          Jfd.col(j) = (con.residual(zp) - con.residual(zm)) / (2 * h);
        }
        // Entries reach ~100 (psi_dot^2 terms); central differences are good to ~1e-8 relative.
        EXPECT_LT(test::relative_error(J, Jfd), 1e-7) << "case " << c << " drag " << to_string(d);
      }
    }
  }
}

TEST(EquilibriumConstraints, BodyRatesAreEquation14WithOnlyYawRate) {
  const Vec3 eta(0.3, -0.7, 1.1);
  const Vec3 w = model::euler_rate_matrix(eta) * Vec3(0.0, 0.0, -12.5);  // (B.14)
  EXPECT_LT((body_rates(eta[0], eta[1], -12.5) - w).cwiseAbs().maxCoeff(), 1e-14);  // (B.15)
}

// ---------------------------------------------------------------------------------------------
// Spinning equilibria of cases 4, 6, 7

void expect_valid_equilibrium(const model::Airframe& a, const model::RotorFailure& f, const Settings& s,
                              const Result& r) {
  ASSERT_EQ(r.status, Status::found) << r.message;
  EXPECT_LT(r.residual_b16.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(std::abs(r.residual_b17), 1e-9);
  // Recompute the residuals here instead of trusting the stored ones.
  const EquilibriumConstraints con(a, f, s.drag);
  Eigen::VectorXd z(con.unknowns());
  z.head<3>() << r.phi, r.theta, r.psi_dot;
  for (std::size_t k = 0; k < con.working_rotors().size(); ++k)
    z[3 + static_cast<Eigen::Index>(k)] = r.thrusts[con.working_rotors()[k] - 1];
  EXPECT_LT(con.residual(z).cwiseAbs().maxCoeff(), 1e-9);
  for (int i = 1; i <= 6; ++i) {
    if (f.is_stopped(i)) {
      EXPECT_EQ(r.thrusts[i - 1], 0.0) << "rotor " << i;
    } else {
      EXPECT_GE(r.thrusts[i - 1], a.u_min()) << "rotor " << i;
      EXPECT_LE(r.thrusts[i - 1], a.u_max()) << "rotor " << i;
    }
  }
  EXPECT_LT((r.body_rates - body_rates(r.phi, r.theta, r.psi_dot)).norm(), 1e-15);
  EXPECT_EQ(r.w3bar, r.body_rates[2]);
  double j = 0;
  for (int rotor : f.working_rotors()) j = std::max(j, std::abs(r.thrusts[rotor - 1] - r.u_mean));
  EXPECT_DOUBLE_EQ(r.j_de, j);  // (B.18)
  EXPECT_DOUBLE_EQ(r.u_mean, 0.5 * (a.u_min() + a.u_max()));
  EXPECT_GT(r.starts_converged, 0);
  EXPECT_LE(r.starts_converged, r.starts_run);
  ASSERT_FALSE(r.local_minima.empty());
  EXPECT_DOUBLE_EQ(r.local_minima.front().j_de, r.j_de);
  EXPECT_GT(std::abs(r.psi_dot), 1.0);
}

class SpinningCases : public ::testing::TestWithParam<std::tuple<int, DragForm>> {};

TEST_P(SpinningCases, DynamicEquilibriumSatisfiesB16B17AndBounds) {
  const auto [c, d] = GetParam();
  const model::Airframe a = airframe_with(12.0);
  const auto f = model::RotorFailure::paper_case(c);
  const Settings s = with_drag(d);
  expect_valid_equilibrium(a, f, s, solve_dynamic_equilibrium(a, f, s));
}

INSTANTIATE_TEST_SUITE_P(DynamicEquilibrium, SpinningCases,
                         ::testing::Combine(::testing::Values(4, 6, 7),
                                            ::testing::Values(DragForm::yaw_rate_w3, DragForm::euler_psi_dot)));

// Integrates Eq. (8) with the equilibrium thrusts from the equilibrium state: body rates, the tilt of
// body z, roll, pitch and the vertical speed must stay put (yaw turns at psi_dot).
class FullModelCases : public ::testing::TestWithParam<int> {};

TEST_P(FullModelCases, DynamicEquilibriumHoldsInTheQuaternionModel) {
  const int c = GetParam();
  const model::Airframe a = airframe_with(12.0);
  const auto f = model::RotorFailure::paper_case(c);
  const Result r = solve_dynamic_equilibrium(a, f);  // default drag -gamma w3, the drag of Eq. (8)
  ASSERT_EQ(r.status, Status::found) << r.message;
  const model::QuaternionModel m(a);
  using State = model::QuaternionModel::State;
  State x = State::Zero();
  x.segment<3>(model::QuaternionModel::kRates) = r.body_rates;
  x.segment<4>(model::QuaternionModel::kAttitude) = model::euler_to_quaternion(Vec3(r.phi, r.theta, 0.0));
  const double tilt0 = model::tilt_angle(x.segment<4>(9));
  EXPECT_NEAR(tilt0, r.tilt, 1e-12);
  const Thrusts u = r.thrusts;
  auto rhs = [&](const State& s) {
    State dx;
    m.f(s, u, dx);
    return dx;
  };
  const double dt = 1e-4;
  const int steps = 20000;  // 2 s
  double max_rate_dev = 0, max_tilt_dev = 0, max_vz = 0, max_roll_dev = 0, max_pitch_dev = 0;
  for (int k = 0; k < steps; ++k) {
    const State k1 = rhs(x);
    const State k2 = rhs(x + 0.5 * dt * k1);
    const State k3 = rhs(x + 0.5 * dt * k2);
    const State k4 = rhs(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    const Vec4 q = x.segment<4>(9);
    const Vec3 eta = model::quaternion_to_euler(q / q.norm());
    max_rate_dev = std::max(max_rate_dev, (x.segment<3>(6) - r.body_rates).cwiseAbs().maxCoeff());
    max_tilt_dev = std::max(max_tilt_dev, std::abs(model::tilt_angle(q) - tilt0));
    max_vz = std::max(max_vz, std::abs(x[5]));
    max_roll_dev = std::max(max_roll_dev, std::abs(eta[0] - r.phi));
    max_pitch_dev = std::max(max_pitch_dev, std::abs(eta[1] - r.theta));
  }
  EXPECT_LT(max_rate_dev, 1e-6);
  EXPECT_LT(max_tilt_dev, 1e-6);
  EXPECT_LT(max_roll_dev, 1e-6);
  EXPECT_LT(max_pitch_dev, 1e-6);
  EXPECT_LT(max_vz, 1e-6);
  // The yaw turned through psi_dot * 2 s (mod 2 pi), as the equilibrium says.
  const double psi = model::quaternion_to_euler(x.segment<4>(9).normalized())[2];
  const double expected = std::remainder(r.psi_dot * dt * steps, 2 * 3.14159265358979323846);
  EXPECT_NEAR(std::remainder(psi - expected, 2 * 3.14159265358979323846), 0.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(DynamicEquilibrium, FullModelCases, ::testing::Values(4, 6, 7));

TEST(DynamicEquilibrium, Case4At12NewtonsIsNearThePapersYawRate) {
  const Result r = solve_dynamic_equilibrium(airframe_with(12.0), model::RotorFailure::paper_case(4));
  ASSERT_EQ(r.status, Status::found) << r.message;
  EXPECT_NEAR(r.w3bar, -11.2, 0.6);  // the paper's w3bar (Sec. 3.3); the optimum is flat
}

TEST(DynamicEquilibrium, IsDeterministic) {
  const model::Airframe a = airframe_with(12.0);
  const auto f = model::RotorFailure::paper_case(7);
  const Result r1 = solve_dynamic_equilibrium(a, f), r2 = solve_dynamic_equilibrium(a, f);
  EXPECT_EQ(r1.w3bar, r2.w3bar);
  EXPECT_EQ(r1.thrusts, r2.thrusts);
  EXPECT_EQ(r1.starts_converged, r2.starts_converged);
}

// ---------------------------------------------------------------------------------------------
// An independent check for three working rotors. For fixed (phi, theta), with a = w / psi_dot (B.15)
// and d = a3 (drag -gamma w3) or 1 (-gamma psi_dot), (B.16)-(B.17) read M u = [psi_dot^2 a x I a +
// gamma psi_dot d e3; m g / a3] with M = [T_w; 1 1 1] (4 x 3, rank 3). They are solvable iff the
// right side is orthogonal to the left null vector nu of M: a quadratic in psi_dot. Then u = M^+ rhs.
// So the equilibria form a 2-D family over (phi, theta), which a dense grid covers. (T_w alone is
// singular in case 6: rotors 2 and 5 are opposite with opposite spins.)
struct ScanResult {
  double best_j_de = std::numeric_limits<double>::infinity();       // inside the bounds
  double best_phi = 0, best_theta = 0;                                // where
  double min_max_thrust = std::numeric_limits<double>::infinity();  // over all with u >= u_min
};

ScanResult scan_three_rotor_family(const model::Airframe& a, const model::RotorFailure& f, DragForm drag,
                                   double phi0, double phi1, double theta0, double theta1, double step) {
  const auto working = f.working_rotors();
  Eigen::Matrix<double, 4, 3> M;
  for (int k = 0; k < 3; ++k) {
    M.block<3, 1>(0, k) = a.thrust_to_torque().col(working[static_cast<std::size_t>(k)] - 1);
    M(3, k) = 1.0;
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, 4, 3>> svd(M, Eigen::ComputeFullU);
  const Eigen::Vector4d nu = svd.matrixU().col(3);  // left null vector
  const Eigen::Matrix<double, 3, 4> M_pinv = (M.transpose() * M).inverse() * M.transpose();
  const double mg = a.mass() * a.gravity(), gamma = a.drag_coefficient(), u_mean = 0.5 * (a.u_min() + a.u_max());
  ScanResult out;
  for (double phi = phi0; phi <= phi1; phi += step) {
    for (double theta = theta0; theta <= theta1; theta += step) {
      const Vec3 av = body_rates(phi, theta, 1.0);
      const Vec3 g = av.cross(a.inertia() * av);
      const double d = drag == DragForm::yaw_rate_w3 ? av[2] : 1.0;
      // nu . rhs = A r^2 + B r + C with r = psi_dot.
      const double A = nu.head<3>().dot(g), B = gamma * d * nu[2], C = nu[3] * mg / av[2];
      double roots[2];
      int count = 0;
      if (std::abs(A) < 1e-300) {
        if (B != 0) roots[count++] = -C / B;
      } else {
        const double disc = B * B - 4 * A * C;
        if (disc < 0) continue;
        roots[count++] = (-B + std::sqrt(disc)) / (2 * A);
        roots[count++] = (-B - std::sqrt(disc)) / (2 * A);
      }
      for (int i = 0; i < count; ++i) {
        const double r = roots[i];
        if (std::abs(r) < 1e-6) continue;  // psi_dot = 0: T u = 0, not a spin
        Eigen::Vector4d rhs;
        rhs.head<3>() = r * r * g + gamma * r * d * Vec3::UnitZ();
        rhs[3] = mg / av[2];
        const Vec3 u = M_pinv * rhs;
        if (u.minCoeff() < a.u_min()) continue;
        out.min_max_thrust = std::min(out.min_max_thrust, u.maxCoeff());
        const double j = (u.array() - u_mean).abs().maxCoeff();
        if (u.maxCoeff() <= a.u_max() && j < out.best_j_de) {
          out.best_j_de = j;
          out.best_phi = phi;
          out.best_theta = theta;
        }
      }
    }
  }
  return out;
}

TEST(DynamicEquilibrium, MultiStartOptimumMatchesAnIndependentScanForThreeRotors) {
  const model::Airframe a = airframe_with(12.0);
  for (int c : {6, 7}) {
    for (DragForm d : {DragForm::yaw_rate_w3, DragForm::euler_psi_dot}) {
      const auto f = model::RotorFailure::paper_case(c);
      const Result r = solve_dynamic_equilibrium(a, f, with_drag(d));
      ASSERT_EQ(r.status, Status::found);
      const ScanResult scan = scan_three_rotor_family(a, f, d, -1.2, 1.2, -1.2, 1.2, 0.002);
      // The solver is at least as good as every grid point (a global check of the multi-start) ...
      EXPECT_LE(r.j_de, scan.best_j_de + 1e-9) << "case " << c << " drag " << to_string(d);
      // ... and a fine grid around the best coarse point lands on it.
      const double w = 0.01, fine = 2e-5;
      const ScanResult zoom = scan_three_rotor_family(a, f, d, scan.best_phi - w, scan.best_phi + w,
                                                      scan.best_theta - w, scan.best_theta + w, fine);
      EXPECT_LE(r.j_de, zoom.best_j_de + 1e-9) << "case " << c << " drag " << to_string(d);
      // The family is steep near case 6's optimum (psi_dot = -61 rad/s): J_de changes by ~1e-3 N
      // between grid points 2e-5 rad apart.
      EXPECT_NEAR(r.j_de, zoom.best_j_de, 5e-3) << "case " << c << " drag " << to_string(d);
      EXPECT_NEAR(r.phi, zoom.best_phi, 1e-3);
      EXPECT_NEAR(r.theta, zoom.best_theta, 1e-3);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// No equilibrium inside the bounds

TEST(DynamicEquilibrium, ReportsNoEquilibriumWhenTheRotorsCannotCarryTheWeight) {
  // Case 7 at u_max = 5 N: three rotors give at most 15 N < m g = 15.77 N, and (B.17) needs
  // sum(u) = m g / (cos phi cos theta) >= m g at any attitude.
  const Result r = solve_dynamic_equilibrium(airframe_with(5.0), model::RotorFailure::paper_case(7));
  EXPECT_EQ(r.status, Status::no_equilibrium_within_bounds);
  EXPECT_NE(r.message.find("m g"), std::string::npos) << r.message;
}

TEST(DynamicEquilibrium, ReportsNoEquilibriumForCase7At5p3Newtons) {
  // Case 7 at u_max = 5.3 N: 3 x 5.3 = 15.9 N > m g = 15.77 N, so lift alone does not rule it out.
  // (B.17) then allows cos phi cos theta >= m g / 15.9 (tilt <= 7.3 deg) and forces each thrust into
  // [5.17, 5.3] N. Rotors 2, 3, 4 all sit on one side, so nearly equal thrusts leave a large roll/pitch
  // torque that only the gyroscopic term psi_dot^2 (a x I a) of (B.16) can carry, and the yaw row
  // ties psi_dot to the thrust differences. Scanning the whole 2-D family of equilibria (above) over
  // every attitude the weight allows shows that each needs a rotor above 5.340 N; the scan converges
  // (5.3433 N at a 2e-3 rad grid, 5.3404 at 5e-4, 5.3402 at 1e-4), far inside the 0.04 N margin.
  const model::Airframe a = airframe_with(5.3);
  const auto f = model::RotorFailure::paper_case(7);
  const double mg = a.mass() * a.gravity();
  ASSERT_GT(3 * a.u_max(), mg);
  for (DragForm d : {DragForm::yaw_rate_w3, DragForm::euler_psi_dot}) {
    const double m = std::acos(mg / (3 * a.u_max())) + 0.01;
    const ScanResult scan = scan_three_rotor_family(a, f, d, -m, m, -m, m, 2.5e-4);
    EXPECT_GT(scan.min_max_thrust, 5.33) << to_string(d);
    EXPECT_EQ(scan.best_j_de, std::numeric_limits<double>::infinity()) << to_string(d);
    const Result r = solve_dynamic_equilibrium(a, f, with_drag(d));
    EXPECT_EQ(r.status, Status::no_equilibrium_within_bounds) << r.message;
    EXPECT_EQ(r.starts_converged, 0);
    EXPECT_NE(r.message.find("no equilibrium"), std::string::npos);
    // Just above the threshold it is found again, with the largest thrust near the scan's bound.
    const Result r2 = solve_dynamic_equilibrium(airframe_with(5.4), f, with_drag(d));
    ASSERT_EQ(r2.status, Status::found) << r2.message;
    EXPECT_NEAR(r2.thrusts.maxCoeff(), scan.min_max_thrust, 2e-3) << to_string(d);
  }
}

// ---------------------------------------------------------------------------------------------
// Failure sets with a static hover, and those that need a spin although they are not cases 4, 6, 7

TEST(DynamicEquilibrium, SixRotorsHaveAStaticHover) {
  const model::Airframe a = airframe_with(12.0);
  const Result r = solve_dynamic_equilibrium(a, model::RotorFailure{});
  ASSERT_EQ(r.status, Status::static_hover_exists) << r.message;
  EXPECT_TRUE(r.static_hover_feasible);
  EXPECT_EQ(r.psi_dot, 0.0);
  EXPECT_EQ(r.w3bar, 0.0);
  EXPECT_EQ(r.body_rates, Vec3::Zero());
  EXPECT_LT(r.residual_b16.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(std::abs(r.residual_b17), 1e-9);
  // Minimising (B.18) over the level hovers gives equal thrusts m g / 6 (u_mean is above them).
  EXPECT_LT((r.thrusts.array() - a.hover_thrust_six()).abs().maxCoeff(), 1e-9);
  EXPECT_EQ(r.static_hover_thrusts, r.thrusts);
}

TEST(DynamicEquilibrium, Case2HasAStaticHover) {
  const model::Airframe a = airframe_with(6.0);
  const Result r = solve_dynamic_equilibrium(a, model::RotorFailure::paper_case(2));
  ASSERT_EQ(r.status, Status::static_hover_exists) << r.message;
  // Rotors 1, 2, 4, 5 form two opposite pairs: each carries m g / 4.
  for (int i : {1, 2, 4, 5}) EXPECT_NEAR(r.thrusts[i - 1], a.mass() * a.gravity() / 4, 1e-9);
  EXPECT_EQ(r.thrusts[2], 0.0);
  EXPECT_EQ(r.thrusts[5], 0.0);
}

TEST(DynamicEquilibrium, SpinningSearchCanBeForcedNextToAStaticHover) {
  Settings s;
  s.search_spinning_when_static = true;
  const model::Airframe a = airframe_with(12.0);
  const auto f = model::RotorFailure::paper_case(2);
  const Result r = solve_dynamic_equilibrium(a, f, s);
  EXPECT_TRUE(r.static_hover_feasible);
  expect_valid_equilibrium(a, f, s, r);
}

TEST(DynamicEquilibrium, Cases1And3NeedASpinBecauseTheirStaticHoverNeedsAStoppedRotor) {
  // Case 1: T u = 0 with rotors 1-5 forces u3 = 0 (the yaw row gives 3 k u3 = 0 once the roll and
  // pitch rows are used); case 3 forces u3 = u5 = 0. Both are below u_min = 0.1046 N, so no level
  // hover exists and a spinning equilibrium is reported; with u_min = 0 the static hover appears.
  for (int c : {1, 3}) {
    const auto f = model::RotorFailure::paper_case(c);
    const model::Airframe a = airframe_with(6.0);
    const Result r = solve_dynamic_equilibrium(a, f);
    EXPECT_FALSE(r.static_hover_feasible) << "case " << c;
    expect_valid_equilibrium(a, f, Settings{}, r);

    // Case 3's static hover has u1 = u4 = m g / 2 = 7.89 N, so it also needs u_max above 6 N.
    const Result r0 = solve_dynamic_equilibrium(airframe_with(c == 1 ? 6.0 : 12.0, 0.0), f);
    ASSERT_EQ(r0.status, Status::static_hover_exists) << "case " << c << ": " << r0.message;
    EXPECT_NEAR(r0.thrusts[2], 0.0, 1e-9) << "case " << c;
    EXPECT_LT(r0.residual_b16.cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(std::abs(r0.residual_b17), 1e-9);
  }
}

TEST(DynamicEquilibrium, Case5MustSpinAgainstTheYawDrag) {
  // Rotors 1, 3, 5 all give +k u of yaw torque: no static hover; the drag takes it.
  const model::Airframe a = airframe_with(12.0);
  const auto f = model::RotorFailure::paper_case(5);
  const Result r = solve_dynamic_equilibrium(a, f);
  EXPECT_FALSE(r.static_hover_feasible);
  expect_valid_equilibrium(a, f, Settings{}, r);
  EXPECT_GT(r.w3bar, 0.0);
}

TEST(DynamicEquilibrium, RejectsInvalidSettings) {
  Settings s;
  s.starts = 0;
  EXPECT_THROW(solve_dynamic_equilibrium(airframe_with(12.0), model::RotorFailure::paper_case(4), s),
               ParameterError);
}

}  // namespace
}  // namespace hexmpc::equilibrium

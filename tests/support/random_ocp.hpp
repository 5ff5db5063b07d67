#pragma once
// Random problems, states, costates and stages for the derivative, stage-Jacobian and sweep tests
// (seeded: every test draws the same samples on every run).
#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "model/euler_model.hpp"
#include "model/quaternion_model.hpp"
#include "model/types.hpp"
#include "ocp/cost_weights.hpp"
#include "ocp/decision_layout.hpp"
#include "ocp/thrust_bounds.hpp"

namespace hexmpc::test {

using model::EulerModel;
using model::QuaternionModel;
using ocp::CostWeights;
using ocp::DecisionLayout;
using ocp::References;
using ocp::StateWeights;
using ocp::ThrustBounds;

inline CostWeights random_weights(std::mt19937& rng) {
  std::uniform_real_distribution<double> w(0.0, 30.0);
  CostWeights c;
  for (int i = 0; i < 13; ++i) c.state[i] = w(rng);
  StateWeights terminal;
  for (int i = 0; i < 13; ++i) terminal[i] = w(rng);
  c.terminal_state = terminal;
  for (int i = 0; i < 6; ++i) c.input[i] = w(rng) / 10;
  for (int i = 0; i < 6; ++i) c.dummy[i] = w(rng) / 1000;
  return c;
}

inline References random_references(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::normal_distribution<double> n(0.0, 1.0);
  References r;
  for (int i = 0; i < 9; ++i) r.x_ref[i] = u(rng);
  r.q_ref = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
  for (int i = 0; i < 6; ++i) r.u_ref[i] = 3.0 + u(rng);
  r.yaw_rate.enabled = true;
  r.yaw_rate.w3bar = -11.2;
  return r;
}

/// A plant state (Eq. 1): position, velocity and body rates uniform in [-3, 3], and an attitude
/// turned from level by at most `max_angle` [rad] about a random axis.
inline PlantState random_plant_state(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-3.0, 3.0), angle(-max_angle, max_angle);
  std::normal_distribution<double> n(0.0, 1.0);
  PlantState x;
  for (int i = 0; i < 9; ++i) x[i] = u(rng);
  const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
  const double half = 0.5 * angle(rng);
  x[9] = std::cos(half);
  x.segment<3>(10) = std::sin(half) * axis;
  return x;
}

/// A state of Model. For a model without a sampler of its own: the model's view of a plant state
/// (Model::from_plant_state) turned at most 1.3 rad (74 degrees) from level, away from the
/// singularities an attitude parametrisation may have at 90 degrees of pitch or at a half turn.
/// The quaternion and Euler models have samplers of their own (below).
template <class Model>
typename Model::State random_state(std::mt19937& rng) {
  return Model::from_plant_state(random_plant_state(rng, 1.3));
}

template <>
inline QuaternionModel::State random_state<QuaternionModel>(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::normal_distribution<double> n(0.0, 1.0);
  QuaternionModel::State x;
  for (int i = 0; i < 9; ++i) x[i] = u(rng);
  x.segment<4>(9) = Vec4(n(rng), n(rng), n(rng), n(rng)).normalized();
  return x;
}

template <>
inline EulerModel::State random_state<EulerModel>(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0), pitch(-1.4, 1.4);
  EulerModel::State x;
  for (int i = 0; i < 12; ++i) x[i] = u(rng);
  x[10] = pitch(rng);
  return x;
}

/// Thrusts of six rotors, each uniform in [0.1, 12] N.
inline Thrusts random_thrusts(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.1, 12.0);
  Thrusts t;
  for (int i = 0; i < 6; ++i) t[i] = u(rng);
  return t;
}

template <class Model>
typename Model::State random_costate(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  typename Model::State l;
  for (int i = 0; i < Model::nx; ++i) l[i] = u(rng);
  return l;
}

/// A stage of the dummy formulation [u, u', mu]: u inside the bounds, u' and mu of both signs.
inline Eigen::VectorXd random_stage(const DecisionLayout& layout, const ThrustBounds& b, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(b.u_min(), b.u_max()), d(-3.0, 3.0), mu(-2.0, 2.0);
  const int nw = layout.working_count();
  Eigen::VectorXd s(3 * nw);
  for (int j = 0; j < nw; ++j) {
    s[j] = u(rng);
    s[nw + j] = d(rng);
    s[2 * nw + j] = mu(rng);
  }
  return s;
}

/// A stage of any bound policy [u, a, b] (ocp/bound_formulations.hpp): u inside and outside the
/// thrust bounds, a and b of both signs; the ranges of random_stage and random_fb_stage together.
inline Eigen::VectorXd random_bound_stage(int nw, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 13.0), a(-3.0, 5.0), b(-2.0, 5.0);
  Eigen::VectorXd s(3 * nw);
  for (int j = 0; j < nw; ++j) {
    s[j] = u(rng);
    s[nw + j] = a(rng);
    s[2 * nw + j] = b(rng);
  }
  return s;
}

/// A stage of the Fischer-Burmeister formulation [u, nu_lo, nu_hi], u also outside the bounds.
inline Eigen::VectorXd random_fb_stage(int nw, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 13.0), nu(-2.0, 5.0);
  Eigen::VectorXd s(3 * nw);
  for (int j = 0; j < nw; ++j) {
    s[j] = u(rng);
    s[nw + j] = nu(rng);
    s[2 * nw + j] = nu(rng);
  }
  return s;
}

}  // namespace hexmpc::test

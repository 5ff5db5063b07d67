#include "io/equilibrium_request.hpp"

#include <cmath>
#include <sstream>

#include "io/errors.hpp"
#include "io/json_reader.hpp"
#include "io/scenario.hpp"
#include "model/errors.hpp"

namespace hexmpc::io {

namespace {

double deg(double rad) { return rad * 180.0 / kPi; }

// Arrays built element by element: GCC 12 warns (-Warray-bounds, a false positive) on nlohmann's
// initializer-list constructors at -O3.
template <class V>
nlohmann::json json_array(const V& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace

std::vector<int> parse_rotor_list(const std::string& text) {
  if (text == "none") return {};
  std::vector<int> rotors;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    int r = 0;
    try {
      r = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size()) {
      throw InputError(
          "", "--stopped",
          "expected a comma-separated list of rotor numbers 1..6 (e.g. 1,6), got '" + text + "'");
    }
    rotors.push_back(r);
  }
  return rotors;
}

EquilibriumReport solve_equilibrium(const EquilibriumRequest& q) {
  if (q.failure_case.has_value() == q.stopped.has_value()) {
    throw InputError("", "", "give exactly one of " + q.names.give_one_of);
  }
  if (q.drag != "omega3" && q.drag != "psidot") {
    throw InputError("", q.names.drag, "expected omega3 or psidot, got '" + q.drag + "'");
  }
  if (q.starts < 1)
    throw InputError("", q.names.starts, "expected a positive number, got " + std::to_string(q.starts));
  EquilibriumReport rep;
  try {
    rep.failure = q.failure_case ? model::RotorFailure::paper_case(*q.failure_case)
                                 : model::RotorFailure::stopped(*q.stopped);
  } catch (const ParameterError& e) {
    throw InputError("", q.failure_case ? q.names.failure_case : q.names.stopped, e.what());
  }
  model::AirframeParameters p;
  // The paper flies cases 1-3 with u_max = 6 N and cases 4-7 with 12 N (Sec. 4.1).
  const int pc = rep.failure.matching_paper_case();
  rep.u_max_source = "paper Sec. 4.1, cases 1-3 and six rotors";
  p.u_max = 6.0;
  if (pc >= 4) {
    p.u_max = 12.0;
    rep.u_max_source = "paper Sec. 4.1, cases 4-7";
  }
  if (!q.airframe_file.empty() || q.airframe) {
    const std::string file = q.airframe_file.empty() ? "<airframe>" : q.airframe_file;
    const nlohmann::json j = q.airframe_file.empty() ? *q.airframe : read_json_file(q.airframe_file);
    const double paper_u_max = p.u_max;
    const bool has_u_max = j.is_object() && j.contains("u_max");
    p = parse_airframe(j, file, "");
    if (has_u_max)
      rep.u_max_source = q.airframe_file.empty() ? "airframe" : "airframe file";
    else
      p.u_max = paper_u_max;
    try {
      model::Airframe check(p);
    } catch (const ParameterError& e) {
      throw InputError(file, e.field().empty() ? "/" : e.field(), e.what());
    }
  }
  if (q.u_max) {
    p.u_max = *q.u_max;
    rep.u_max_source = "--u-max";  // the same report from the CLI and from Python
  }
  try {
    const model::Airframe check(p);
  } catch (const ParameterError& e) {
    throw InputError("", q.names.u_max, e.what());
  }
  rep.airframe = p;
  rep.settings.drag =
      q.drag == "psidot" ? equilibrium::DragForm::euler_psi_dot : equilibrium::DragForm::yaw_rate_w3;
  rep.settings.starts = q.starts;
  rep.result = equilibrium::solve_dynamic_equilibrium(model::Airframe(p), rep.failure, rep.settings);
  return rep;
}

nlohmann::json to_json(const EquilibriumReport& rep) {
  const equilibrium::Result& r = rep.result;
  const model::Airframe a(rep.airframe);
  nlohmann::json j;
  j["status"] = equilibrium::to_string(r.status);
  j["message"] = r.message;
  j["stopped_rotors"] = rep.failure.stopped_rotors();
  j["paper_case"] = rep.failure.matching_paper_case();
  j["drag"] = equilibrium::to_string(rep.settings.drag);
  j["u_min"] = a.u_min();
  j["u_max"] = a.u_max();
  j["u_max_source"] = rep.u_max_source;
  j["u_mean"] = r.u_mean;
  j["phi"] = r.phi;
  j["theta"] = r.theta;
  j["phi_deg"] = deg(r.phi);
  j["theta_deg"] = deg(r.theta);
  j["tilt"] = r.tilt;
  j["psi_dot"] = r.psi_dot;
  j["body_rates"] = json_array(r.body_rates);
  j["w3bar"] = r.w3bar;
  j["thrusts"] = json_array(r.thrusts);
  j["j_de"] = r.j_de;
  j["residual_b16"] = json_array(r.residual_b16);
  j["residual_b17"] = r.residual_b17;
  j["starts_run"] = r.starts_run;
  j["starts_converged"] = r.starts_converged;
  nlohmann::json minima = nlohmann::json::array();
  for (const auto& m : r.local_minima) {
    nlohmann::json mj = nlohmann::json::object();
    mj["phi"] = m.phi;
    mj["theta"] = m.theta;
    mj["psi_dot"] = m.psi_dot;
    mj["w3bar"] = m.w3bar;
    mj["j_de"] = m.j_de;
    mj["hits"] = m.hits;
    minima.push_back(mj);
  }
  j["local_minima"] = minima;
  j["static_hover_feasible"] = r.static_hover_feasible;
  if (r.static_hover_feasible) {
    j["static_hover_thrusts"] = json_array(r.static_hover_thrusts);
    j["static_hover_j_de"] = r.static_hover_j_de;
  }
  return j;
}

}  // namespace hexmpc::io

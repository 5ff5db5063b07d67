// `hexmpc equilibrium`: the dynamic equilibrium of Appendix B (B.15)-(B.18) and the yaw-rate
// reference w3bar of Eq. (22) for a set of stopped rotors.

#include <cmath>
#include <nlohmann/json.hpp>
#include <fstream>
#include <iomanip>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "equilibrium/dynamic_equilibrium.hpp"
#include "io/json_reader.hpp"
#include "io/scenario.hpp"
#include "model/airframe.hpp"
#include "model/errors.hpp"
#include "model/rotors.hpp"

namespace hexmpc::app {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Bad input, already phrased for the user (file, JSON path, what is wrong).
struct InputError {
  std::string message;
};

// An airframe file: the same strict reader as a scenario's /airframe section (io/scenario.hpp).
model::AirframeParameters read_airframe_file(const std::string& file, bool& has_u_max) {
  try {
    const nlohmann::json j = io::read_json_file(file);
    has_u_max = j.is_object() && j.contains("u_max");
    return io::parse_airframe(j, file, "");
  } catch (const io::InputError& e) {
    throw InputError{e.what()};
  }
}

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
      throw InputError{"--stopped: expected a comma-separated list of rotor numbers 1..6 (e.g. 1,6), got '" +
                       text + "'"};
    }
    rotors.push_back(r);
  }
  return rotors;
}

struct Options {
  std::optional<int> failure_case;
  std::string stopped;
  bool stopped_given = false;
  std::string airframe_file;
  std::optional<double> u_max;
  std::string drag = "omega3";
  int starts = equilibrium::Settings{}.starts;
  bool json = false;
};

double deg(double rad) { return rad * 180.0 / kPi; }

// Arrays built element by element: GCC 12 warns (-Warray-bounds, a false positive) on nlohmann's
// initializer-list constructors at -O3.
template <class V>
nlohmann::json json_array(const V& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json to_json(const equilibrium::Result& r, const model::RotorFailure& f, const model::Airframe& a,
                       const equilibrium::Settings& s, const std::string& u_max_source) {
  nlohmann::json j;
  j["status"] = equilibrium::to_string(r.status);
  j["message"] = r.message;
  j["stopped_rotors"] = f.stopped_rotors();
  j["paper_case"] = f.matching_paper_case();
  j["drag"] = equilibrium::to_string(s.drag);
  j["u_min"] = a.u_min();
  j["u_max"] = a.u_max();
  j["u_max_source"] = u_max_source;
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

void print_table(std::ostream& os, const equilibrium::Result& r, const model::RotorFailure& f,
                 const model::Airframe& a, const equilibrium::Settings& s, const std::string& u_max_source) {
  const int pc = f.matching_paper_case();
  os << "Dynamic equilibrium (Appendix B)\n";
  os << "  stopped rotors    " << f.describe();
  if (pc) os << " (paper case " << pc << ")";
  os << "\n  drag              " << (s.drag == equilibrium::DragForm::yaw_rate_w3 ? "-gamma w3 (Eq. 8)"
                                                                                   : "-gamma psi_dot (B.16 as printed)")
     << "\n  thrust bounds     " << a.u_min() << " .. " << a.u_max() << " N (u_max: " << u_max_source
     << "), u_mean " << r.u_mean << " N\n";
  os << "  status            " << equilibrium::to_string(r.status) << "\n";
  if (r.status == equilibrium::Status::no_equilibrium_within_bounds) {
    os << "  starts converged  " << r.starts_converged << " of " << r.starts_run << "\n";
    os << "  " << r.message << "\n";
    return;
  }
  os << std::setprecision(6) << std::fixed;
  os << "  roll phi          " << std::setw(12) << deg(r.phi) << " deg  " << std::setw(12) << r.phi << " rad\n";
  os << "  pitch theta       " << std::setw(12) << deg(r.theta) << " deg  " << std::setw(12) << r.theta << " rad\n";
  os << "  tilt              " << std::setw(12) << deg(r.tilt) << " deg  " << std::setw(12) << r.tilt << " rad\n";
  os << "  psi_dot           " << std::setw(12) << r.psi_dot << " rad/s\n";
  os << "  body rates (B.15) " << std::setw(12) << r.body_rates[0] << " " << std::setw(12) << r.body_rates[1] << " "
     << std::setw(12) << r.body_rates[2] << " rad/s\n";
  os << "  w3bar (Eq. 22)    " << std::setw(12) << r.w3bar << " rad/s\n";
  os << "  thrusts [N]\n";
  for (int i = 1; i <= kRotorCount; ++i) {
    os << "    rotor " << i << "         ";
    if (f.is_stopped(i)) os << std::setw(12) << "stopped" << "\n";
    else os << std::setw(12) << r.thrusts[i - 1] << "\n";
  }
  os << "  J_de (B.18)       " << std::setw(12) << r.j_de << " N\n";
  os << std::scientific << std::setprecision(3);
  os << "  residual (B.16)   " << std::setw(12) << r.residual_b16[0] << " " << std::setw(12) << r.residual_b16[1]
     << " " << std::setw(12) << r.residual_b16[2] << " N m\n";
  os << "  residual (B.17)   " << std::setw(12) << r.residual_b17 << " N\n";
  os << std::defaultfloat << std::setprecision(6);
  if (r.status == equilibrium::Status::found) {
    os << "  starts converged  " << r.starts_converged << " of " << r.starts_run << ", " << r.local_minima.size()
       << " distinct local minima\n";
    os << "  local minima        J_de [N]   phi [deg] theta [deg] psi_dot [rad/s] w3bar [rad/s] starts\n"
       << std::fixed;
    for (const auto& m : r.local_minima) {
      os << "                    " << std::setprecision(6) << std::setw(10) << m.j_de << std::setprecision(3)
         << std::setw(12) << deg(m.phi) << std::setw(12) << deg(m.theta) << std::setw(16) << m.psi_dot
         << std::setw(14) << m.w3bar << std::setw(7) << m.hits << "\n";
    }
    os << std::defaultfloat << std::setprecision(6);
  }
  os << "  " << r.message << "\n";
}

int run_equilibrium(const Options& o, std::ostream& out, std::ostream& err) {
  try {
    if (o.failure_case.has_value() == o.stopped_given) {
      throw InputError{"give exactly one of --case N or --stopped LIST"};
    }
    model::RotorFailure failure;
    try {
      failure = o.failure_case ? model::RotorFailure::paper_case(*o.failure_case)
                               : model::RotorFailure::stopped(parse_rotor_list(o.stopped));
    } catch (const ParameterError& e) {
      throw InputError{std::string(o.failure_case ? "--case" : "--stopped") + ": " + e.what()};
    }
    model::AirframeParameters p;
    // The paper flies cases 1-3 with u_max = 6 N and cases 4-7 with 12 N (Sec. 4.1).
    const int pc = failure.matching_paper_case();
    std::string u_max_source = "paper Sec. 4.1, cases 1-3 and six rotors";
    p.u_max = 6.0;
    if (pc >= 4) {
      p.u_max = 12.0;
      u_max_source = "paper Sec. 4.1, cases 4-7";
    }
    if (!o.airframe_file.empty()) {
      const std::string& file = o.airframe_file;
      const double paper_u_max = p.u_max;
      bool has_u_max = false;
      p = read_airframe_file(file, has_u_max);
      if (has_u_max) u_max_source = "airframe file";
      else p.u_max = paper_u_max;
      try {
        model::Airframe check(p);
      } catch (const ParameterError& e) {
        throw InputError{file + ": " + (e.field().empty() ? "/" : e.field()) + ": " + e.what()};
      }
    }
    if (o.u_max) {
      p.u_max = *o.u_max;
      u_max_source = "--u-max";
    }
    std::unique_ptr<model::Airframe> airframe;
    try {
      airframe = std::make_unique<model::Airframe>(p);
    } catch (const ParameterError& e) {
      throw InputError{"--u-max: " + std::string(e.what())};
    }
    equilibrium::Settings s;
    s.drag = o.drag == "psidot" ? equilibrium::DragForm::euler_psi_dot : equilibrium::DragForm::yaw_rate_w3;
    s.starts = o.starts;
    const equilibrium::Result r = equilibrium::solve_dynamic_equilibrium(*airframe, failure, s);
    if (o.json) {
      out << to_json(r, failure, *airframe, s, u_max_source).dump(2) << "\n";
    } else {
      print_table(out, r, failure, *airframe, s, u_max_source);
    }
    if (r.status == equilibrium::Status::no_equilibrium_within_bounds) {
      err << "hexmpc equilibrium: " << r.message << "\n";
      return kExitNoSolution;
    }
    return kExitOk;
  } catch (const InputError& e) {
    err << "hexmpc equilibrium: " << e.message << "\n";
    return kExitBadInput;
  }
}

}  // namespace

void add_equilibrium_command(CLI::App& app, CommandContext& ctx) {
  auto opts = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "equilibrium",
      "Solve the dynamic equilibrium of Appendix B (B.15)-(B.18) for a set of stopped rotors and print the "
      "yaw-rate reference w3bar of Eq. (22)");
  auto* case_opt = sub->add_option_function<int>(
                          "--case", [opts](const int& c) { opts->failure_case = c; },
                          "Paper failure case 1..7 (Sec. 2.2); 0 = all six rotors work")
                       ->check(CLI::Range(0, 7));
  auto* stopped_opt = sub->add_option("--stopped", opts->stopped, "Stopped rotors, e.g. 1,6 ('none' for six)");
  case_opt->excludes(stopped_opt);
  sub->add_option("--airframe", opts->airframe_file,
                  "JSON object with airframe fields (mass, gravity, arm_length, rotor_coefficient, "
                  "drag_coefficient, u_min, u_max, inertia as a 3x3 array); default Table 4")
      ->check(CLI::ExistingFile);
  sub->add_option_function<double>(
      "--u-max", [opts](const double& v) { opts->u_max = v; },
      "Upper thrust bound [N]; default 12 for cases 4-7, 6 otherwise (Sec. 4.1), or the airframe file's");
  sub->add_option("--drag", opts->drag, "Yaw drag in (B.16): omega3 = -gamma w3 as in Eq. (8), psidot = as printed")
      ->check(CLI::IsMember({"omega3", "psidot"}));
  sub->add_option("--starts", opts->starts, "Number of starting points of the multi-start search")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--json", opts->json, "Print the result as JSON");
  sub->callback([&ctx, opts, sub] {
    opts->stopped_given = sub->count("--stopped") > 0;
    ctx.action = [&ctx, opts] { return run_equilibrium(*opts, ctx.out, ctx.err); };
  });
}

}  // namespace hexmpc::app

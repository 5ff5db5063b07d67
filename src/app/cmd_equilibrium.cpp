// `hexmpc equilibrium`: the dynamic equilibrium of Appendix B (B.15)-(B.18) and the yaw-rate
// reference w3bar of Eq. (22) for a set of stopped rotors.

#include <iomanip>
#include <ostream>
#include <string>

#include "app/commands.hpp"
#include "app/exit_codes.hpp"
#include "equilibrium/dynamic_equilibrium.hpp"
#include "io/equilibrium_request.hpp"
#include "io/errors.hpp"
#include "model/airframe.hpp"
#include "model/rotors.hpp"

namespace hexmpc::app {
namespace {

struct Options {
  io::EquilibriumRequest request;
  std::string stopped;
  bool json = false;
};

double deg(double rad) { return rad * 180.0 / kPi; }

void print_table(std::ostream& os, const equilibrium::Result& r, const model::RotorFailure& f,
                 const model::Airframe& a, const equilibrium::Settings& s, const std::string& u_max_source) {
  const int pc = f.matching_paper_case();
  os << "Dynamic equilibrium (Appendix B)\n";
  os << "  stopped rotors    " << f.describe();
  if (pc) os << " (paper case " << pc << ")";
  os << "\n  drag              "
     << (s.drag == equilibrium::DragForm::yaw_rate_w3 ? "-gamma w3 (Eq. 8)"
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
  os << "  roll phi          " << std::setw(12) << deg(r.phi) << " deg  " << std::setw(12) << r.phi
     << " rad\n";
  os << "  pitch theta       " << std::setw(12) << deg(r.theta) << " deg  " << std::setw(12) << r.theta
     << " rad\n";
  os << "  tilt              " << std::setw(12) << deg(r.tilt) << " deg  " << std::setw(12) << r.tilt
     << " rad\n";
  os << "  psi_dot           " << std::setw(12) << r.psi_dot << " rad/s\n";
  os << "  body rates (B.15) " << std::setw(12) << r.body_rates[0] << " " << std::setw(12) << r.body_rates[1]
     << " " << std::setw(12) << r.body_rates[2] << " rad/s\n";
  os << "  w3bar (Eq. 22)    " << std::setw(12) << r.w3bar << " rad/s\n";
  os << "  thrusts [N]\n";
  for (int i = 1; i <= kRotorCount; ++i) {
    os << "    rotor " << i << "         ";
    if (f.is_stopped(i))
      os << std::setw(12) << "stopped"
         << "\n";
    else
      os << std::setw(12) << r.thrusts[i - 1] << "\n";
  }
  os << "  J_de (B.18)       " << std::setw(12) << r.j_de << " N\n";
  os << std::scientific << std::setprecision(3);
  os << "  residual (B.16)   " << std::setw(12) << r.residual_b16[0] << " " << std::setw(12)
     << r.residual_b16[1] << " " << std::setw(12) << r.residual_b16[2] << " N m\n";
  os << "  residual (B.17)   " << std::setw(12) << r.residual_b17 << " N\n";
  os << std::defaultfloat << std::setprecision(6);
  if (r.status == equilibrium::Status::found) {
    os << "  starts converged  " << r.starts_converged << " of " << r.starts_run << ", "
       << r.local_minima.size() << " distinct local minima\n";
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
    const io::EquilibriumReport rep = io::solve_equilibrium(o.request);
    const model::Airframe airframe(rep.airframe);
    if (o.json) {
      out << io::to_json(rep).dump(2) << "\n";
    } else {
      print_table(out, rep.result, rep.failure, airframe, rep.settings, rep.u_max_source);
    }
    if (rep.result.status == equilibrium::Status::no_equilibrium_within_bounds) {
      err << "hexmpc equilibrium: " << rep.result.message << "\n";
      return kExitNoSolution;
    }
    return kExitOk;
  } catch (const io::InputError& e) {
    err << "hexmpc equilibrium: " << e.what() << "\n";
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
                          "--case", [opts](const int& c) { opts->request.failure_case = c; },
                          "Paper failure case 1..7 (Sec. 2.2); 0 = all six rotors work")
                       ->check(CLI::Range(0, 7));
  auto* stopped_opt =
      sub->add_option("--stopped", opts->stopped, "Stopped rotors, e.g. 1,6 ('none' for six)");
  case_opt->excludes(stopped_opt);
  sub->add_option("--airframe", opts->request.airframe_file,
                  "JSON object with airframe fields (mass, gravity, arm_length, rotor_coefficient, "
                  "drag_coefficient, u_min, u_max, inertia as a 3x3 array); default Table 4")
      ->check(CLI::ExistingFile);
  sub->add_option_function<double>(
      "--u-max", [opts](const double& v) { opts->request.u_max = v; },
      "Upper thrust bound [N]; default 12 for cases 4-7, 6 otherwise (Sec. 4.1), or the airframe file's");
  sub->add_option("--drag", opts->request.drag,
                  "Yaw drag in (B.16): omega3 = -gamma w3 as in Eq. (8), psidot = as printed")
      ->check(CLI::IsMember({"omega3", "psidot"}));
  sub->add_option("--starts", opts->request.starts, "Number of starting points of the multi-start search")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--json", opts->json, "Print the result as JSON");
  sub->callback([&ctx, opts, sub] {
    ctx.action = [&ctx, opts, given = sub->count("--stopped") > 0] {
      try {
        if (given) opts->request.stopped = io::parse_rotor_list(opts->stopped);
      } catch (const io::InputError& e) {
        ctx.err << "hexmpc equilibrium: " << e.what() << "\n";
        return static_cast<int>(kExitBadInput);
      }
      return run_equilibrium(*opts, ctx.out, ctx.err);
    };
  });
}

}  // namespace hexmpc::app
